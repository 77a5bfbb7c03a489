#include "descriptors/normalization.h"

#include <cmath>

#include "core/errors.h"

namespace pr {

FeatureStandardizer FeatureStandardizer::fit(const Mat& X) {
  if (X.rows() == 0) throw InvalidInputError("FeatureStandardizer::fit: no rows to fit");
  const double n = static_cast<double>(X.rows());
  FeatureStandardizer standardizer;
  standardizer.mean = X.colwise().sum().transpose() / n;
  // Population standard deviation (ddof 0, as sklearn's StandardScaler).
  const Mat centered = X.rowwise() - standardizer.mean.transpose();
  standardizer.std = (centered.array().square().colwise().sum() / n).sqrt().matrix().transpose();
  for (Eigen::Index c = 0; c < standardizer.std.size(); ++c) {
    if (standardizer.std(c) < 1e-12) standardizer.std(c) = 1.0;  // constant column: centre only
  }
  return standardizer;
}

Mat FeatureStandardizer::apply(const Mat& X) const {
  if (X.cols() != mean.size()) {
    throw InvalidInputError("FeatureStandardizer::apply: " + std::to_string(X.cols()) +
                            " columns, but fitted on " + std::to_string(mean.size()));
  }
  return (X.rowwise() - mean.transpose()).array().rowwise() / std.transpose().array();
}

Mat signed_log(const Mat& Z) {
  return Z.unaryExpr([](double z) { return std::copysign(std::log1p(std::abs(z)), z); });
}

Mat zscore_signed_log(const Mat& X) { return signed_log(FeatureStandardizer::fit(X).apply(X)); }

}  // namespace pr

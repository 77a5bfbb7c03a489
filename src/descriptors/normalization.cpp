#include "descriptors/normalization.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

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

namespace pr {

PcaWhitener PcaWhitener::fit(const Mat& X, double relative_floor) {
  if (X.rows() == 0) throw InvalidInputError("PcaWhitener::fit: no rows to fit");
  if (!(relative_floor >= 0.0))
    throw InvalidInputError("PcaWhitener::fit: relative_floor must be non-negative");
  const double n = static_cast<double>(X.rows());
  PcaWhitener whitener;
  whitener.mean = X.colwise().sum().transpose() / n;
  const Mat centered = X.rowwise() - whitener.mean.transpose();
  const Mat covariance = (centered.transpose() * centered) / n;  // ddof 0: identity covariance on X
  const Eigen::SelfAdjointEigenSolver<Mat> solver(covariance);
  if (solver.info() != Eigen::Success)
    throw NumericalError("PcaWhitener::fit: covariance eigensolver failed");
  const Eigen::Index d = X.cols();
  whitener.eigenvalues.resize(d);
  whitener.basis.resize(d, d);
  for (Eigen::Index i = 0; i < d; ++i) {  // Eigen sorts ascending: reverse to descending
    whitener.eigenvalues(i) = solver.eigenvalues()(d - 1 - i);
    Vec axis = solver.eigenvectors().col(d - 1 - i);
    Eigen::Index largest = 0;
    for (Eigen::Index r = 1; r < d; ++r) {
      if (std::abs(axis(r)) > std::abs(axis(largest))) largest = r;
    }
    if (axis(largest) < 0.0) axis = -axis;
    whitener.basis.col(i) = axis;
  }
  const double lambda_max = d > 0 ? std::max(0.0, whitener.eigenvalues(0)) : 0.0;
  const double floor = lambda_max > 0.0 ? relative_floor * lambda_max : 1.0;
  whitener.scale = whitener.eigenvalues.unaryExpr([&](double lambda) {
    const double floored = std::max(lambda, floor);
    return floored > 0.0 ? 1.0 / std::sqrt(floored) : 1.0;
  });
  return whitener;
}

PcaWhitener PcaWhitener::fit(const std::vector<Mat>& blocks, double relative_floor) {
  if (blocks.empty()) throw InvalidInputError("PcaWhitener::fit: no blocks to fit");
  Eigen::Index rows = 0;
  for (const Mat& block : blocks) {
    if (block.cols() != blocks.front().cols()) {
      throw InvalidInputError("PcaWhitener::fit: blocks have " + std::to_string(blocks.front().cols()) +
                              " and " + std::to_string(block.cols()) + " columns");
    }
    rows += block.rows();
  }
  Mat pooled(rows, blocks.front().cols());
  Eigen::Index offset = 0;
  for (const Mat& block : blocks) {
    pooled.middleRows(offset, block.rows()) = block;
    offset += block.rows();
  }
  return fit(pooled, relative_floor);
}

Mat PcaWhitener::apply(const Mat& X) const {
  if (X.cols() != mean.size()) {
    throw InvalidInputError("PcaWhitener::apply: " + std::to_string(X.cols()) + " columns, but fitted on " +
                            std::to_string(mean.size()));
  }
  return ((X.rowwise() - mean.transpose()) * basis) * scale.asDiagonal();
}

}  // namespace pr

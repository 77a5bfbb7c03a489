#include "descriptors/moments.h"

#include "core/errors.h"

namespace pr {

std::string to_string(Moment moment) {
  switch (moment) {
    case Moment::mean: return "mean";
    case Moment::variance: return "variance";
    case Moment::skewness: return "skewness";
    case Moment::kurtosis: return "kurtosis";
    case Moment::min: return "min";
    case Moment::max: return "max";
  }
  return "unknown";
}

Moment moment_from_string(const std::string& name) {
  for (const Moment moment : kAllMoments) {
    if (to_string(moment) == name) return moment;
  }
  throw InvalidInputError("moment '" + name + "': expected mean, variance, skewness, kurtosis, min or max");
}

Mat seed_moments(const Mat& fields, const std::vector<Moment>& moments) {
  if (fields.cols() == 0) throw InvalidInputError("seed_moments: no seed fields (0 columns)");
  const double k = static_cast<double>(fields.cols());
  // Population central moments over the seed axis (ddof 0, as scipy.stats).
  const Vec mean = fields.rowwise().sum() / k;
  const Mat centered = fields.colwise() - mean;
  const Eigen::ArrayXXd squared = centered.array().square();
  const Eigen::ArrayXd m2 = squared.rowwise().sum() / k;
  const Eigen::ArrayXd m3 = (squared * centered.array()).rowwise().sum() / k;
  const Eigen::ArrayXd m4 = squared.square().rowwise().sum() / k;
  // Constant samples: skewness and kurtosis are 0 instead of scipy's NaN.
  const Eigen::Array<bool, Eigen::Dynamic, 1> constant = m2 < 1e-24;
  const Eigen::ArrayXd safe_m2 = constant.select(Eigen::ArrayXd::Ones(m2.size()), m2);

  Mat out(fields.rows(), static_cast<Eigen::Index>(moments.size()));
  for (std::size_t j = 0; j < moments.size(); ++j) {
    auto column = out.col(static_cast<Eigen::Index>(j));
    switch (moments[j]) {
      case Moment::mean: column = mean; break;
      case Moment::variance: column = m2.matrix(); break;
      case Moment::skewness:
        column = constant.select(0.0, m3 / safe_m2.pow(1.5)).matrix();
        break;
      case Moment::kurtosis:
        column = constant.select(0.0, m4 / safe_m2.square() - 3.0).matrix();
        break;
      case Moment::min: column = fields.rowwise().minCoeff(); break;
      case Moment::max: column = fields.rowwise().maxCoeff(); break;
    }
  }
  return out;
}

}  // namespace pr

#include "descriptors/moments.h"

#include <algorithm>

#include "core/errors.h"

namespace pr {

std::string to_string(Moment moment) {
  switch (moment) {
    case Moment::mean:
      return "mean";
    case Moment::variance:
      return "variance";
    case Moment::skewness:
      return "skewness";
    case Moment::kurtosis:
      return "kurtosis";
    case Moment::min:
      return "min";
    case Moment::max:
      return "max";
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
  const Eigen::Index n = fields.rows();
  // Population central moments over the seed axis (ddof 0, as scipy.stats), in blocks of rows so the
  // temporaries stay in cache. A block length that is a multiple of every SIMD packet size keeps
  // Eigen's split of each reduction into packet rows and scalar tail rows — and with it every sum's
  // order — exactly as for the whole matrix at once: the results are the same bits.
  constexpr Eigen::Index kBlockRows = 256;
  Vec mean(n), lowest(n), highest(n);
  Eigen::ArrayXd m2(n), m3(n), m4(n);
  Mat centered;
  Eigen::ArrayXXd squared;
  for (Eigen::Index r0 = 0; r0 < n; r0 += kBlockRows) {
    const Eigen::Index rows = std::min(kBlockRows, n - r0);
    const auto block = fields.middleRows(r0, rows);
    mean.segment(r0, rows) = block.rowwise().sum() / k;
    centered = block.colwise() - mean.segment(r0, rows);
    squared = centered.array().square();
    m2.segment(r0, rows) = squared.rowwise().sum() / k;
    m3.segment(r0, rows) = (squared * centered.array()).rowwise().sum() / k;
    m4.segment(r0, rows) = squared.square().rowwise().sum() / k;
    lowest.segment(r0, rows) = block.rowwise().minCoeff();
    highest.segment(r0, rows) = block.rowwise().maxCoeff();
  }
  // Constant samples: skewness and kurtosis are 0 instead of scipy's NaN.
  const Eigen::Array<bool, Eigen::Dynamic, 1> constant = m2 < 1e-24;
  const Eigen::ArrayXd safe_m2 = constant.select(Eigen::ArrayXd::Ones(m2.size()), m2);

  Mat out(fields.rows(), static_cast<Eigen::Index>(moments.size()));
  for (std::size_t j = 0; j < moments.size(); ++j) {
    auto column = out.col(static_cast<Eigen::Index>(j));
    switch (moments[j]) {
      case Moment::mean:
        column = mean;
        break;
      case Moment::variance:
        column = m2.matrix();
        break;
      case Moment::skewness:
        column = constant.select(0.0, m3 / safe_m2.pow(1.5)).matrix();
        break;
      case Moment::kurtosis:
        column = constant.select(0.0, m4 / safe_m2.square() - 3.0).matrix();
        break;
      case Moment::min:
        column = lowest;
        break;
      case Moment::max:
        column = highest;
        break;
    }
  }
  return out;
}

}  // namespace pr

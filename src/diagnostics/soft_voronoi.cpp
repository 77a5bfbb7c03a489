#include "diagnostics/soft_voronoi.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"

namespace pr {

SoftVoronoiStats soft_voronoi_stats(const Mat& fields, double temperature, bool normalized_entropy) {
  const Eigen::Index k = fields.cols();
  if (k < 2) throw InvalidInputError("soft_voronoi_stats: needs at least two seed fields");
  if (!(temperature > 0)) throw InvalidInputError("soft_voronoi_stats: temperature must be positive");
  if (!fields.allFinite()) throw InvalidInputError("soft_voronoi_stats: fields contain NaN or Inf");
  SoftVoronoiStats stats;
  const double log_k = std::log(static_cast<double>(k));
  Vec p(k);
  for (Eigen::Index x = 0; x < fields.rows(); ++x) {
    // exp(−φ/τ) shifted by the row's smallest φ (largest logit), so the top weight is exactly 1.
    const double lowest = fields.row(x).minCoeff();
    for (Eigen::Index s = 0; s < k; ++s) p(s) = std::exp(-(fields(x, s) - lowest) / temperature);
    p /= p.sum();
    double entropy = 0;
    for (Eigen::Index s = 0; s < k; ++s)
      if (p(s) > 0) entropy -= p(s) * std::log(p(s));
    double first = 0, second = 0;
    for (Eigen::Index s = 0; s < k; ++s) {
      if (p(s) > first) {
        second = first;
        first = p(s);
      } else if (p(s) > second) {
        second = p(s);
      }
    }
    stats.mean_entropy += normalized_entropy ? entropy / log_k : entropy;
    stats.mean_margin += first - second;
  }
  stats.mean_entropy /= static_cast<double>(fields.rows());
  stats.mean_margin /= static_cast<double>(fields.rows());
  return stats;
}

}  // namespace pr

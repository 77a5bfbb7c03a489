#include "aggregate/pooling.h"

#include <cmath>
#include <string>

#include "core/errors.h"

namespace pr {

Vec pool_mean_std_max(const Mat& local) {
  if (local.rows() == 0) throw InvalidInputError("pool_mean_std_max: no local descriptors (0 rows)");
  if (!local.allFinite()) throw InvalidInputError("pool_mean_std_max: local descriptors contain NaN or Inf");
  const Eigen::Index d = local.cols();
  const double n = static_cast<double>(local.rows());
  Vec code(3 * d);
  for (Eigen::Index j = 0; j < d; ++j) {
    const double mean = local.col(j).mean();
    // Population std (divide by n), from centred values to avoid E[x²] − E[x]² cancellation.
    const double variance = (local.col(j).array() - mean).square().sum() / n;
    code(j) = mean;
    code(d + j) = std::sqrt(variance);
    code(2 * d + j) = local.col(j).maxCoeff();
  }
  return code;
}

}  // namespace pr

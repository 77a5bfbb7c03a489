#include "aggregate/vlad.h"

#include <cmath>
#include <string>

#include "core/errors.h"

namespace pr {

Vec vlad_encode(const KMeansModel& codebook, const Mat& local, const VladOptions& options) {
  const Eigen::Index k = codebook.centroids.rows(), d = codebook.centroids.cols();
  if (k == 0) throw InvalidInputError("vlad_encode: empty codebook");
  if (local.cols() != d)
    throw InvalidInputError("vlad_encode: local descriptors have " + std::to_string(local.cols()) +
                            " columns, codebook has " + std::to_string(d));
  if (!local.allFinite()) throw InvalidInputError("vlad_encode: local descriptors contain NaN or Inf");

  // v_k = Σ_{i: a(i)=k} (x_i − μ_k), summed in index order (docs/methods.md#vlad, hard assignment).
  Mat residuals = Mat::Zero(k, d);
  if (local.rows() > 0) {
    const Eigen::VectorXi assignment = kmeans_assign(codebook, local);
    for (Eigen::Index i = 0; i < local.rows(); ++i)
      residuals.row(assignment(i)) += local.row(i) - codebook.centroids.row(assignment(i));
  }
  if (options.signed_sqrt) residuals = residuals.array().sign() * residuals.array().abs().sqrt();
  if (options.intra_l2)
    for (Eigen::Index c = 0; c < k; ++c) {
      const double norm = residuals.row(c).norm();
      if (norm > 0) residuals.row(c) /= norm;  // an empty cluster stays 0, never NaN
    }
  Vec code(k * d);
  for (Eigen::Index c = 0; c < k; ++c)
    code.segment(c * d, d) = residuals.row(c).transpose();  // cluster-major
  if (options.global_l2) {
    const double norm = code.norm();
    if (norm > 0) code /= norm;
  }
  return code;
}

}  // namespace pr

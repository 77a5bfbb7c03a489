#include "descriptors/tensor.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "core/errors.h"

namespace pr {

Mat seed_covariance_invariants(const Mat& fields, const Eigen::MatrixX3d& seed_positions,
                               double temperature) {
  if (fields.cols() != seed_positions.rows()) {
    throw InvalidInputError("seed_covariance_invariants: " + std::to_string(fields.cols()) +
                            " field columns but " + std::to_string(seed_positions.rows()) +
                            " seed positions");
  }
  if (fields.cols() == 0) throw InvalidInputError("seed_covariance_invariants: no seeds");
  if (!(temperature > 0.0)) {
    throw InvalidInputError("seed_covariance_invariants: temperature " + std::to_string(temperature) +
                            " must be positive");
  }
  const Eigen::Index k = fields.cols();
  Mat invariants(fields.rows(), kTensorChannels);
  Vec weights(k);
  for (Eigen::Index x = 0; x < fields.rows(); ++x) {
    // Softmax of −φ/τ, shifted by the smallest φ so the largest exponent is exactly 0.
    const double smallest = fields.row(x).minCoeff();
    for (Eigen::Index s = 0; s < k; ++s) weights(s) = std::exp(-(fields(x, s) - smallest) / temperature);
    weights /= weights.sum();
    const Eigen::RowVector3d mean = weights.transpose() * seed_positions;
    const Eigen::MatrixX3d centred = seed_positions.rowwise() - mean;
    const Eigen::Matrix3d covariance = centred.transpose() * weights.asDiagonal() * centred;
    // The iterative solver (not computeDirect) for accuracy on nearly rank-deficient C.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d ascending = solver.eigenvalues();
    for (int c = 0; c < kTensorChannels; ++c)
      invariants(x, c) = std::max(0.0, ascending(2 - c));  // PSD: clip round-off
  }
  return invariants;
}

}  // namespace pr

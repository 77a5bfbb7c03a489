#include "aggregate/pca.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "core/errors.h"
#include "core/log.h"

namespace pr {

namespace {

// Relative eigenvalue floor: below it a direction carries no variance (rank deficiency), its
// Gram-path component would be 0/0 and its whitening factor infinite.
constexpr double kRankTolerance = 1e-12;

}  // namespace

PcaModel pca_fit(const Mat& X, const PcaOptions& options) {
  const Eigen::Index n = X.rows(), d = X.cols();
  if (options.dimensions < 1)
    throw InvalidInputError("pca_fit: dimensions must be ≥ 1, got " + std::to_string(options.dimensions));
  if (n < 2) throw InvalidInputError("pca_fit: need at least 2 samples, got " + std::to_string(n));
  if (d < 1) throw InvalidInputError("pca_fit: samples have 0 columns");
  if (!X.allFinite()) throw InvalidInputError("pca_fit: data contain NaN or Inf");

  PcaModel model;
  model.whiten = options.whiten;
  model.mean = X.colwise().mean().transpose();
  const Mat centred = X.rowwise() - model.mean.transpose();
  const double denominator = static_cast<double>(n - 1);  // unbiased sample covariance
  Eigen::Index r = std::min<Eigen::Index>({options.dimensions, n - 1, d});

  Vec values;      // descending
  Mat components;  // d×r
  const bool use_gram =
      options.method == PcaMethod::gram || (options.method == PcaMethod::automatic && n < d);
  if (use_gram) {
    // Gram trick: XcXcᵀ u = μ u gives the covariance eigenvector Xcᵀu/√μ with variance μ/(n−1).
    const Eigen::SelfAdjointEigenSolver<Mat> solver(centred * centred.transpose());
    if (solver.info() != Eigen::Success) throw NumericalError("pca_fit: Gram eigendecomposition failed");
    const Vec mu = solver.eigenvalues().reverse();
    const Mat u = solver.eigenvectors().rowwise().reverse();
    values = mu / denominator;
    const double floor = kRankTolerance * std::max(mu(0), 0.0);
    Eigen::Index rank = 0;
    while (rank < r && mu(rank) > floor) ++rank;
    if (rank < r) {
      log_warning("pca_fit: data have rank " + std::to_string(rank) + ", keeping " + std::to_string(rank) +
                  " of " + std::to_string(r) + " components");
      r = rank;
    }
    components = centred.transpose() * u.leftCols(r);
    for (Eigen::Index c = 0; c < r; ++c) components.col(c) /= std::sqrt(mu(c));
  } else {
    const Eigen::SelfAdjointEigenSolver<Mat> solver(centred.transpose() * centred / denominator);
    if (solver.info() != Eigen::Success)
      throw NumericalError("pca_fit: covariance eigendecomposition failed");
    values = solver.eigenvalues().reverse();
    const double floor = kRankTolerance * std::max(values(0), 0.0);
    Eigen::Index rank = 0;
    while (rank < r && values(rank) > floor) ++rank;
    if (rank < r) {
      log_warning("pca_fit: data have rank " + std::to_string(rank) + ", keeping " + std::to_string(rank) +
                  " of " + std::to_string(r) + " components");
      r = rank;
    }
    components = solver.eigenvectors().rowwise().reverse().leftCols(r);
  }
  if (r == 0) throw NumericalError("pca_fit: data have zero variance");

  // Deterministic sign: the loading of largest magnitude is positive (lowest index on ties).
  for (Eigen::Index c = 0; c < r; ++c) {
    Eigen::Index largest = 0;
    for (Eigen::Index i = 1; i < d; ++i)
      if (std::abs(components(i, c)) > std::abs(components(largest, c))) largest = i;
    if (components(largest, c) < 0) components.col(c) = -components.col(c);
  }
  model.components = std::move(components);
  model.variances = values.head(r);
  return model;
}

Mat PcaModel::transform(const Mat& X) const {
  if (X.cols() != mean.size())
    throw InvalidInputError("PcaModel::transform: data have " + std::to_string(X.cols()) +
                            " columns, model has " + std::to_string(mean.size()));
  Mat projected = (X.rowwise() - mean.transpose()) * components;
  if (whiten) projected = projected.array().rowwise() / variances.transpose().array().sqrt();
  return projected;
}

}  // namespace pr

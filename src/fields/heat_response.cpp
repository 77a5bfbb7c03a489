#include "fields/heat_response.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/parallel.h"

namespace pr {
namespace {

// Eq. 1 system matrix: M ± t·L + εI (docs/conventions.md#sign-of-l: the sign decides SPD vs indefinite).
SparseMatrix heat_system_matrix(const SparseMatrix& L, const Vec& mass, double t, double epsilon,
                                HeatSystem system) {
  const double sign = system == HeatSystem::as_written ? 1.0 : -1.0;
  SparseMatrix diagonal(L.rows(), L.cols());
  std::vector<Triplet> entries;
  entries.reserve(static_cast<std::size_t>(mass.size()));
  for (Eigen::Index i = 0; i < mass.size(); ++i) entries.emplace_back(i, i, mass(i) + epsilon);
  diagonal.setFromTriplets(entries.begin(), entries.end());
  SparseMatrix A = diagonal + (sign * t) * L;
  A.makeCompressed();
  return A;
}

}  // namespace

std::string to_string(HeatSystem system) {
  switch (system) {
    case HeatSystem::as_written: return "as_written";
    case HeatSystem::paper: return "paper";
  }
  return "unknown";
}

HeatSystem heat_system_from_string(const std::string& name) {
  if (name == "as_written") return HeatSystem::as_written;
  if (name == "paper") return HeatSystem::paper;
  throw InvalidInputError("heat system '" + name + "': expected as_written or paper");
}

HeatResponseSolver::HeatResponseSolver(const SparseMatrix& L, const Vec& mass, HeatResponseOptions options)
    : options_(std::move(options)), mass_(mass) {
  if (L.rows() != L.cols() || L.rows() != mass.size()) {
    throw InvalidInputError("HeatResponseSolver: L is " + std::to_string(L.rows()) + "x" +
                            std::to_string(L.cols()) + " but the mass vector has " +
                            std::to_string(mass.size()) + " entries");
  }
  if (options_.scales.empty()) throw InvalidInputError("HeatResponseSolver: no diffusion scales given");
  for (const double t : options_.scales) {
    if (!(t > 0.0) || !std::isfinite(t)) {
      throw InvalidInputError("HeatResponseSolver: scale " + std::to_string(t) + " is not a positive number");
    }
  }
  if (options_.steps < 1) {
    throw InvalidInputError("HeatResponseSolver: steps = " + std::to_string(options_.steps) + ", expected >= 1");
  }
  const FactorizationKind kind = options_.system == HeatSystem::as_written ? options_.spd_factorization
                                                                           : options_.indefinite_factorization;
  // Each scale factorises into its own slot, so the result does not depend on scheduling.
  std::vector<std::optional<SparseFactorization>> slots(options_.scales.size());
  parallel_for(slots.size(), [&](std::size_t j) {
    const SparseMatrix A = heat_system_matrix(L, mass_, options_.scales[j], options_.epsilon, options_.system);
    slots[j].emplace(A, kind);
  });
  factors_.reserve(slots.size());
  for (auto& slot : slots) factors_.push_back(std::move(*slot));
}

HeatResponseSolver::~HeatResponseSolver() = default;
HeatResponseSolver::HeatResponseSolver(HeatResponseSolver&&) noexcept = default;

Mat HeatResponseSolver::raw_responses(int scale_index, const std::vector<int>& seeds) const {
  if (scale_index < 0 || scale_index >= num_scales()) {
    throw InvalidInputError("HeatResponseSolver: scale index " + std::to_string(scale_index) + " outside [0, " +
                            std::to_string(num_scales()) + ")");
  }
  const Eigen::Index n = mass_.size();
  // Eq. 1 right-hand side: Kronecker unit vectors e_s (not M e_s), one column per seed.
  Mat rhs = Mat::Zero(n, static_cast<Eigen::Index>(seeds.size()));
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    if (seeds[i] < 0 || seeds[i] >= n) {
      throw InvalidInputError("HeatResponseSolver: seed " + std::to_string(seeds[i]) + " outside [0, " +
                              std::to_string(n) + ")");
    }
    rhs(seeds[i], static_cast<Eigen::Index>(i)) = 1.0;
  }
  const SparseFactorization& factor = factors_[static_cast<std::size_t>(scale_index)];
  Mat u = factor.solve(rhs);
  // Multistep diffusion: u_{j+1} = A⁻¹ (M u_j).
  for (int step = 1; step < options_.steps; ++step) u = factor.solve(mass_.asDiagonal() * u);
  return u;
}

double quantile_linear(const Vec& values, double q) {
  if (values.size() == 0) throw InvalidInputError("quantile_linear: empty input");
  if (!(q >= 0.0 && q <= 1.0)) throw InvalidInputError("quantile_linear: q = " + std::to_string(q) + " outside [0, 1]");
  std::vector<double> sorted(values.data(), values.data() + values.size());
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  // Selection instead of a full sort: Eq. 2 takes one percentile per seed and scale.
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(lo), sorted.end());
  const double a = sorted[lo];
  if (lo + 1 >= sorted.size()) return a;
  const double b = *std::min_element(sorted.begin() + static_cast<std::ptrdiff_t>(lo) + 1, sorted.end());
  const double t = h - static_cast<double>(lo);
  // numpy's _lerp, so results agree with np.percentile to the last bit.
  const double diff = b - a;
  return t >= 0.5 ? b - diff * (1.0 - t) : a + diff * t;
}

void varadhan_transform(Mat& responses) {
  for (Eigen::Index c = 0; c < responses.cols(); ++c) {
    auto u = responses.col(c);
    const double denominator = u.maxCoeff() + 1e-12;
    // Eq. 2: ψ = −log([u]₊ / (max u + 1e-12) + 1e-12). An all-nonpositive column has [u]₊ = 0.
    Vec psi(u.size());
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const double positive = std::max(u(i), 0.0);
      const double ratio = positive > 0.0 ? positive / denominator : 0.0;
      psi(i) = -std::log(ratio + 1e-12);
    }
    psi.array() -= psi.minCoeff();
    const double q95 = quantile_linear(psi, 0.95);
    u = psi / (q95 + 1e-12);
  }
}

RawResponseStats raw_response_stats(const Mat& responses) {
  RawResponseStats stats;
  if (responses.size() == 0) return stats;
  const Eigen::Index negatives = (responses.array() < 0.0).count();
  stats.negative_fraction = static_cast<double>(negatives) / static_cast<double>(responses.size());
  stats.min = responses.minCoeff();
  stats.max = responses.maxCoeff();
  return stats;
}

}  // namespace pr

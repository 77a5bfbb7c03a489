#include "descriptors/heat_approximation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/rng.h"
#include "descriptors/spectral.h"
#include "fields/seeds.h"

namespace pr {
namespace {

void check_inputs(const char* who, const SparseMatrix& L, const Vec& mass, const Vec& times) {
  const std::string name(who);
  if (L.rows() != L.cols() || L.rows() != mass.size() || L.rows() == 0) {
    throw InvalidInputError(name + ": Laplacian " + std::to_string(L.rows()) + "×" +
                            std::to_string(L.cols()) + " does not match mass of size " +
                            std::to_string(mass.size()));
  }
  if (!(mass.minCoeff() > 0.0)) throw InvalidInputError(name + ": lumped masses must be strictly positive");
  if (times.size() == 0) throw InvalidInputError(name + ": no times given");
  if (!(times.minCoeff() > 0.0) || !times.allFinite())
    throw InvalidInputError(name + ": times must be positive");
}

// (1/p) Σ_j z_j ⊙ y_j, or the diagonal of Y when the probes are the identity (exact mode).
Vec probe_diagonal(const Mat& probes, const Mat& applied, bool exact) {
  if (exact) return applied.diagonal();
  return (probes.array() * applied.array()).rowwise().sum().matrix() / static_cast<double>(probes.cols());
}

// S X = M^{-1/2} L M^{-1/2} X.
Mat apply_normalized(const SparseMatrix& L, const Vec& inv_sqrt_mass, const Mat& X) {
  const Mat scaled = inv_sqrt_mass.asDiagonal() * X;
  return inv_sqrt_mass.asDiagonal() * (L * scaled);
}

}  // namespace

Mat hutchinson_probes(int n, int probes, std::uint64_t seed) {
  if (n < 1 || probes < 0) throw InvalidInputError("hutchinson_probes: need n ≥ 1 and probes ≥ 0");
  if (probes == 0) return Mat::Identity(n, n);
  Rng rng(seed);
  Mat Z(n, probes);
  for (int j = 0; j < probes; ++j)
    for (int i = 0; i < n; ++i) Z(i, j) = static_cast<double>(rng.rademacher());
  return Z;
}

double estimate_lambda_max(const SparseMatrix& L, const Vec& mass, int steps, std::uint64_t seed) {
  const Eigen::Index n = L.rows();
  if (n != mass.size() || n == 0) throw InvalidInputError("estimate_lambda_max: L and mass sizes differ");
  const int m = static_cast<int>(std::min<Eigen::Index>(std::max(steps, 1), n));
  const Vec inv_sqrt_mass = mass.cwiseSqrt().cwiseInverse();
  Rng rng(seed);
  Mat Q(n, m);
  Vec q(n);
  for (Eigen::Index i = 0; i < n; ++i) q(i) = rng.normal();
  q.normalize();
  Vec alpha = Vec::Zero(m), beta = Vec::Zero(m);
  int built = 0;
  for (int k = 0; k < m; ++k) {
    Q.col(k) = q;
    ++built;
    Vec w = apply_normalized(L, inv_sqrt_mass, q);
    alpha(k) = q.dot(w);
    // Full reorthogonalisation (twice) against the basis: cheap at 30 vectors, and keeps the
    // Ritz values free of spurious copies.
    for (int pass = 0; pass < 2; ++pass) w -= Q.leftCols(k + 1) * (Q.leftCols(k + 1).transpose() * w);
    const double b = w.norm();
    if (k + 1 == m || b < 1e-12 * std::max(1.0, std::abs(alpha(k)))) break;  // invariant subspace
    beta(k) = b;
    q = w / b;
  }
  Mat T = Mat::Zero(built, built);
  for (int k = 0; k < built; ++k) {
    T(k, k) = alpha(k);
    if (k + 1 < built) T(k, k + 1) = T(k + 1, k) = beta(k);
  }
  Eigen::SelfAdjointEigenSolver<Mat> solver(T, Eigen::EigenvaluesOnly);
  return 1.01 * solver.eigenvalues().maxCoeff();
}

Vec chebyshev_heat_coefficients(double t, double lambda_max, int degree) {
  if (degree < 0 || !(t > 0.0) || !(lambda_max > 0.0)) {
    throw InvalidInputError("chebyshev_heat_coefficients: need degree ≥ 0, t > 0, lambda_max > 0");
  }
  const double alpha = 0.5 * t * lambda_max;
  // Start well beyond where e^{−α}I_k(α) ≈ e^{−k²/2α}/√(2πα) is negligible (and beyond the degree).
  const int start = degree + 40 + static_cast<int>(std::ceil(12.0 * std::sqrt(alpha)));
  std::vector<double> f(static_cast<std::size_t>(start) + 2, 0.0);
  f[static_cast<std::size_t>(start)] = 1e-280;
  for (int k = start; k >= 1; --k) {
    // I_{k−1}(α) = (2k/α) I_k(α) + I_{k+1}(α); rescale the tail to stay in range.
    f[static_cast<std::size_t>(k) - 1] =
        (2.0 * k / alpha) * f[static_cast<std::size_t>(k)] + f[static_cast<std::size_t>(k) + 1];
    if (f[static_cast<std::size_t>(k) - 1] > 1e250) {
      for (int j = k - 1; j <= start; ++j) f[static_cast<std::size_t>(j)] *= 1e-250;
    }
  }
  double norm = f[0];
  for (int k = 1; k <= start; ++k) norm += 2.0 * f[static_cast<std::size_t>(k)];
  Vec c(degree + 1);
  for (int k = 0; k <= degree; ++k) {
    const double scaled_bessel = f[static_cast<std::size_t>(k)] / norm;  // e^{−α} I_k(α)
    c(k) = 2.0 * (k % 2 == 0 ? 1.0 : -1.0) * scaled_bessel;
  }
  return c;
}

Mat hks_chebyshev(const SparseMatrix& L, const Vec& mass, const Vec& times,
                  const HksChebyshevOptions& options) {
  check_inputs("hks_chebyshev", L, mass, times);
  if (options.degree < 1) throw InvalidInputError("hks_chebyshev: degree must be ≥ 1");
  const int n = static_cast<int>(L.rows());
  const Eigen::Index num_times = times.size();
  const Vec inv_sqrt_mass = mass.cwiseSqrt().cwiseInverse();
  const double lambda_max = estimate_lambda_max(L, mass, options.lanczos_steps, options.seed);
  const double half = 0.5 * lambda_max;

  std::vector<Vec> coefficients;
  for (Eigen::Index t = 0; t < num_times; ++t) {
    coefficients.push_back(chebyshev_heat_coefficients(times(t), lambda_max, options.degree));
  }

  const bool exact = options.probes == 0;
  const Mat Z = hutchinson_probes(n, options.probes, options.seed);
  // X = (S − a₂)/a₁ maps the spectrum [0, λ_max] to [−1, 1]; T_{k+1} = 2X T_k − T_{k−1}.
  auto apply_shifted = [&](const Mat& T) -> Mat {
    return (apply_normalized(L, inv_sqrt_mass, T) - half * T) / half;
  };
  std::vector<Mat> accumulated(static_cast<std::size_t>(num_times));
  Mat previous = Z;
  Mat current = apply_shifted(Z);
  for (Eigen::Index t = 0; t < num_times; ++t) {
    const Vec& c = coefficients[static_cast<std::size_t>(t)];
    accumulated[static_cast<std::size_t>(t)] = 0.5 * c(0) * previous + c(1) * current;
  }
  for (int k = 2; k <= options.degree; ++k) {
    Mat next = 2.0 * apply_shifted(current) - previous;
    for (Eigen::Index t = 0; t < num_times; ++t) {
      accumulated[static_cast<std::size_t>(t)] += coefficients[static_cast<std::size_t>(t)](k) * next;
    }
    previous = std::move(current);
    current = std::move(next);
  }

  Mat out(n, num_times);
  for (Eigen::Index t = 0; t < num_times; ++t) {
    out.col(t) = probe_diagonal(Z, accumulated[static_cast<std::size_t>(t)], exact).cwiseQuotient(mass);
  }
  return out;
}

Mat hks_pade(const SparseMatrix& L, const Vec& mass, const Vec& times, const HksPadeOptions& options) {
  check_inputs("hks_pade", L, mass, times);
  if (options.steps < 1) throw InvalidInputError("hks_pade: steps must be ≥ 1");
  const int n = static_cast<int>(L.rows());
  const bool exact = options.probes == 0;
  const Mat Z = hutchinson_probes(n, options.probes, options.seed);
  const Vec sqrt_mass = mass.cwiseSqrt();
  SparseMatrix M(n, n);
  M.reserve(Eigen::VectorXi::Constant(n, 1));
  for (int i = 0; i < n; ++i) M.insert(i, i) = mass(i);
  const Mat scaled_probes = sqrt_mass.asDiagonal() * Z;

  Mat out(n, times.size());
  for (Eigen::Index t = 0; t < times.size(); ++t) {
    const double h = times(t) / options.steps;
    const SparseMatrix A = M + h * L;
    const SparseFactorization factor(A, options.factorization);
    // M^{1/2} ((A^{-1}M)^{s−1} A^{-1}) M^{1/2} Z: symmetric, so Hutchinson applies directly.
    Mat W = factor.solve(scaled_probes);
    for (int s = 1; s < options.steps; ++s) W = factor.solve(mass.asDiagonal() * W);
    const Mat applied = sqrt_mass.asDiagonal() * W;
    out.col(t) = probe_diagonal(Z, applied, exact).cwiseQuotient(mass);
  }
  return out;
}

Mat hks_multiresolution(const TriMesh& mesh, const EdgeGraph& graph, const SparseMatrix& L, const Vec& mass,
                        const Vec& times, const HksMultiresolutionOptions& options) {
  check_inputs("hks_multiresolution", L, mass, times);
  const int n = static_cast<int>(L.rows());
  if (mesh.num_vertices() != n || graph.num_vertices() != n) {
    throw InvalidInputError("hks_multiresolution: mesh, graph and Laplacian vertex counts differ");
  }
  if (options.landmarks < 1 || options.interpolation_neighbors < 1) {
    throw InvalidInputError("hks_multiresolution: landmarks and interpolation_neighbors must be ≥ 1");
  }
  const int k = std::min(options.landmarks, n);
  const std::vector<int> landmarks = farthest_point_seeds(mesh, graph, k, SeedMode::geodesic_deterministic);

  // 2. Voronoi cells: labelled multi-source Dijkstra (ties resolved by the queue's (d, v) order).
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> distance(static_cast<std::size_t>(n), kInf);
  std::vector<int> owner(static_cast<std::size_t>(n), -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (int i = 0; i < k; ++i) {
    const auto v = static_cast<std::size_t>(landmarks[static_cast<std::size_t>(i)]);
    distance[v] = 0.0;
    owner[v] = i;
    queue.emplace(0.0, static_cast<int>(v));
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[static_cast<std::size_t>(v)]) continue;
    for (int e = graph.offsets[static_cast<std::size_t>(v)];
         e < graph.offsets[static_cast<std::size_t>(v) + 1]; ++e) {
      const int u = graph.neighbors[static_cast<std::size_t>(e)];
      const double candidate = d + graph.lengths[static_cast<std::size_t>(e)];
      if (candidate < distance[static_cast<std::size_t>(u)]) {
        distance[static_cast<std::size_t>(u)] = candidate;
        owner[static_cast<std::size_t>(u)] = owner[static_cast<std::size_t>(v)];
        queue.emplace(candidate, u);
      }
    }
  }

  // 3. Coarse adjacency, crossing distances and cotangent fluxes, from the stiffness entries.
  Mat flux = Mat::Zero(k, k);
  Mat crossing = Mat::Constant(k, k, kInf);
  Vec coarse_mass = Vec::Zero(k);
  for (int v = 0; v < n; ++v) {
    if (owner[static_cast<std::size_t>(v)] < 0)
      throw InvalidInputError("hks_multiresolution: mesh is disconnected");
    coarse_mass(owner[static_cast<std::size_t>(v)]) += mass(v);
  }
  for (int v = 0; v < n; ++v) {
    const int j = owner[static_cast<std::size_t>(v)];
    for (SparseMatrix::InnerIterator it(L, v); it; ++it) {
      const int u = static_cast<int>(it.row());
      const int i = owner[static_cast<std::size_t>(u)];
      if (u == v || i == j) continue;
      // Entry (u ∈ cell i, v ∈ cell j), visited once per ordered pair: flux from i to j.
      const Eigen::RowVector3d direction = (mesh.V.row(landmarks[static_cast<std::size_t>(j)]) -
                                            mesh.V.row(landmarks[static_cast<std::size_t>(i)]))
                                               .normalized();
      flux(i, j) += -it.value() * (mesh.V.row(v) - mesh.V.row(u)).dot(direction);
      const double length = (mesh.V.row(v) - mesh.V.row(u)).norm();
      crossing(i, j) = std::min(crossing(i, j), distance[static_cast<std::size_t>(u)] + length +
                                                    distance[static_cast<std::size_t>(v)]);
    }
  }
  Mat coarse_laplacian = Mat::Zero(k, k);
  std::vector<std::vector<int>> coarse_neighbors(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) {
    for (int j = i + 1; j < k; ++j) {
      if (crossing(i, j) == kInf) continue;
      coarse_neighbors[static_cast<std::size_t>(i)].push_back(j);
      coarse_neighbors[static_cast<std::size_t>(j)].push_back(i);
      // Flux of i→j and j→i are the same boundary seen from both sides; average them. A
      // non-positive flux (badly shaped boundary) drops the edge from the operator only.
      const double boundary = 0.5 * (flux(i, j) + flux(j, i));
      const double d = std::min(crossing(i, j), crossing(j, i));
      if (!(boundary > 0.0) || !(d > 0.0)) continue;
      const double w = boundary / d;
      coarse_laplacian(i, j) -= w;
      coarse_laplacian(j, i) -= w;
      coarse_laplacian(i, i) += w;
      coarse_laplacian(j, j) += w;
    }
  }

  // Prolongation P (#V×k, rows sum to 1): inverse-square Euclidean distance over the nearest
  // landmarks among the owner and the owner's coarse neighbours (geodesically close by
  // construction, so no shortcuts across thin parts). A landmark vertex maps to itself only.
  std::vector<Triplet> prolongation_entries;
  std::vector<std::pair<double, int>> candidates;
  for (int v = 0; v < n; ++v) {
    const int i = owner[static_cast<std::size_t>(v)];
    candidates.clear();
    auto consider = [&](int landmark) {
      const double d = (mesh.V.row(v) - mesh.V.row(landmarks[static_cast<std::size_t>(landmark)])).norm();
      candidates.emplace_back(d, landmark);
    };
    consider(i);
    for (const int j : coarse_neighbors[static_cast<std::size_t>(i)]) consider(j);
    const auto count =
        std::min<std::size_t>(candidates.size(), static_cast<std::size_t>(options.interpolation_neighbors));
    std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(count),
                      candidates.end());
    if (candidates.front().first == 0.0) {
      prolongation_entries.emplace_back(v, candidates.front().second, 1.0);
      continue;
    }
    double total = 0.0;
    for (std::size_t c = 0; c < count; ++c) total += 1.0 / (candidates[c].first * candidates[c].first);
    for (std::size_t c = 0; c < count; ++c) {
      prolongation_entries.emplace_back(v, candidates[c].second,
                                        1.0 / (candidates[c].first * candidates[c].first) / total);
    }
  }
  SparseMatrix P(n, k);
  P.setFromTriplets(prolongation_entries.begin(), prolongation_entries.end());

  Mat out(n, times.size());
  if (options.coarse_operator == HksCoarseOperator::galerkin) {
    // 4a. Rayleigh–Ritz in span(P): L_c = PᵀLP, M_c = PᵀMP; k_t(x,x) ≈ Σ_k e^{−μ_k t} (Pψ_k)(x)².
    const Mat LP = Mat(L * P);
    Mat coarse_stiffness = Mat(P.transpose() * LP);
    coarse_stiffness = 0.5 * (coarse_stiffness + coarse_stiffness.transpose()).eval();
    const Mat coarse_gram = Mat(P.transpose() * (mass.asDiagonal() * P));
    Eigen::GeneralizedSelfAdjointEigenSolver<Mat> solver(coarse_stiffness, coarse_gram);
    if (solver.info() != Eigen::Success)
      throw NumericalError("hks_multiresolution: coarse eigensolver failed");
    const Vec mu = solver.eigenvalues().cwiseMax(0.0);  // round-off negatives of the zero mode
    const Mat prolonged_squared = Mat(P * solver.eigenvectors()).array().square().matrix();
    for (Eigen::Index t = 0; t < times.size(); ++t) {
      out.col(t) =
          prolonged_squared * (-times(t) * mu.array()).exp().unaryExpr(&drop_negligible_heat_weight).matrix();
    }
    return out;
  }

  // 4b. Finite-volume graph Laplacian on the landmark graph; its heat diagonal per landmark,
  // interpolated to the vertices with the same prolongation weights.
  const Vec inv_sqrt_coarse = coarse_mass.cwiseSqrt().cwiseInverse();
  const Mat normalized = inv_sqrt_coarse.asDiagonal() * coarse_laplacian * inv_sqrt_coarse.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Mat> solver(normalized);
  if (solver.info() != Eigen::Success) throw NumericalError("hks_multiresolution: coarse eigensolver failed");
  const Vec mu = solver.eigenvalues().cwiseMax(0.0);
  const Mat psi_squared = solver.eigenvectors().array().square().matrix();
  Mat coarse_hks(k, times.size());
  for (Eigen::Index t = 0; t < times.size(); ++t) {
    const Vec decay = (-times(t) * mu.array()).exp().unaryExpr(&drop_negligible_heat_weight).matrix();
    coarse_hks.col(t) = (psi_squared * decay).cwiseQuotient(coarse_mass);
  }
  out = P * coarse_hks;
  return out;
}

}  // namespace pr

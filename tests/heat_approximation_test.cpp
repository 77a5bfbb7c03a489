#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "descriptors/heat_approximation.h"
#include "descriptors/spectral.h"
#include "fields/seeds.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "operators/factorization.h"
#include "operators/laplacian.h"
#include "operators/spectrum.h"
#include "test_meshes.h"

namespace {

// An icosphere stretched to an ellipsoid with a bump, so the HKS varies across vertices; unit area.
pr::TriMesh lumpy_mesh(int levels) {
  pr::TriMesh mesh = pr::test::icosphere(levels);
  const Eigen::RowVector3d bump_center(0.6, 0.8, 0.0);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    const Eigen::RowVector3d p = mesh.V.row(v);
    const double radius = 1.0 + 0.5 * std::exp(-(p - bump_center).squaredNorm() / 0.08);
    mesh.V.row(v) = radius * p;
  }
  mesh.V.col(0) *= 1.7;
  mesh.V.col(2) *= 0.6;
  pr::center_and_normalize_area(mesh);
  return mesh;
}

struct Reference {
  pr::TriMesh mesh;
  pr::SparseMatrix L;
  pr::Vec mass;
  pr::Vec times;
  pr::Mat exact;  // #V×T exact HKS from the full spectrum
  double lambda_max = 0;
};

// Exact HKS from all eigenpairs (dense generalised solver; small meshes only).
Reference make_reference(int levels) {
  Reference r;
  r.mesh = lumpy_mesh(levels);
  r.L = pr::cotan_stiffness(r.mesh);
  r.mass = pr::lumped_mass(r.mesh);
  const pr::Mat dense_L = pr::Mat(r.L);
  const pr::Mat dense_M = r.mass.asDiagonal();
  Eigen::GeneralizedSelfAdjointEigenSolver<pr::Mat> solver(dense_L, dense_M);
  pr::Spectrum spectrum{solver.eigenvalues().cwiseMax(0.0), solver.eigenvectors()};  // M-orthonormal
  r.lambda_max = spectrum.values.maxCoeff();
  pr::HksOptions options;
  options.scaled = false;
  options.keep_zero_mode = true;
  options.grid = pr::HksTimeGrid::fixed;
  options.fixed_t0 = 2e-4;  // 2e-4 … 0.1: from a few mesh edges' diffusion to global smoothing
  options.fixed_base = 1.31;
  r.times = pr::hks_times(spectrum.values, options);
  r.exact = pr::hks(spectrum, options);
  return r;
}

// Level 2 (162 vertices) for the error-convergence tests, whose exact-diagonal modes cost O(n²)
// per time; level 3 (642 vertices) for the landmark proxy, which needs room for its landmarks.
const Reference& reference(int levels = 2) {
  static const Reference small = [] {
    pr::limit_blas_threads();  // CHOLMOD's BLAS on one thread (the machine is shared)
    return make_reference(2);
  }();
  static const Reference large = make_reference(3);
  return levels == 2 ? small : large;
}

// Every third time (8 of 24): the exact-diagonal modes cost O(n²) per time.
pr::Vec time_subset(const pr::Vec& times) {
  pr::Vec subset(8);
  for (int i = 0; i < 8; ++i) subset(i) = times(3 * i + 2);
  return subset;
}
pr::Mat column_subset(const pr::Mat& values) {
  pr::Mat subset(values.rows(), 8);
  for (int i = 0; i < 8; ++i) subset.col(i) = values.col(3 * i + 2);
  return subset;
}

double relative_error(const pr::Mat& approx, const pr::Mat& exact) {
  return (approx - exact).norm() / exact.norm();
}

double correlation(const pr::Vec& a, const pr::Vec& b) {
  const pr::Vec x = a.array() - a.mean(), y = b.array() - b.mean();
  return x.dot(y) / (x.norm() * y.norm());
}

}  // namespace

TEST_CASE("scaled Bessel Chebyshev coefficients match std::cyl_bessel_i and reproduce e^{-tλ}") {
  for (const double alpha : {0.3, 4.0, 60.0}) {
    const double lambda_max = 10.0, t = 2.0 * alpha / lambda_max;
    const pr::Vec c = pr::chebyshev_heat_coefficients(t, lambda_max, 20);
    for (int k = 0; k <= 20; ++k) {
      const double expected =
          2.0 * (k % 2 == 0 ? 1 : -1) * std::exp(-alpha) * std::cyl_bessel_i(static_cast<double>(k), alpha);
      CHECK(c(k) == doctest::Approx(expected).epsilon(1e-10).scale(1e-300));
    }
  }
  // High degree: the series reproduces the exponential on [0, λ_max].
  const double lambda_max = 50.0, t = 0.4;
  const pr::Vec c = pr::chebyshev_heat_coefficients(t, lambda_max, 60);
  for (const double lambda : {0.0, 3.0, 17.0, 50.0}) {
    const double x = 2.0 * lambda / lambda_max - 1.0;
    double value = 0.5 * c(0);
    for (int k = 1; k <= 60; ++k) value += c(k) * std::cos(k * std::acos(x));
    CHECK(std::abs(value - std::exp(-t * lambda)) < 1e-12);
  }
  // Very large α (beyond std::cyl_bessel_i's range) stays finite and sums to e^{0} at λ = 0 less the tail.
  const pr::Vec big = pr::chebyshev_heat_coefficients(1e3, 1e3, 24);
  CHECK(big.allFinite());
  CHECK(std::abs(big(0)) < 1e-2);
}

TEST_CASE("Lanczos λ_max estimate bounds the true largest eigenvalue from above, tightly") {
  const Reference& r = reference();
  const double estimate = pr::estimate_lambda_max(r.L, r.mass);
  CHECK(estimate >= r.lambda_max);
  CHECK(estimate <= 1.03 * r.lambda_max);
}

TEST_CASE("HKS-Cheb error falls with the degree (exact diagonal) and with the probe count") {
  const Reference& r = reference();
  double previous = 1e300;
  for (const int degree : {8, 16, 32, 96}) {
    pr::HksChebyshevOptions options;
    options.degree = degree;
    options.probes = 0;
    const double error =
        relative_error(pr::hks_chebyshev(r.L, r.mass, time_subset(r.times), options), column_subset(r.exact));
    MESSAGE("cheb degree " << degree << ": relative error " << error);
    CHECK(error < 0.8 * previous);
    previous = error;
  }
  CHECK(previous < 1e-3);  // degree 96 covers tλ_max up to the chosen times
  previous = 1e300;
  for (const int probes : {4, 16, 64}) {
    pr::HksChebyshevOptions options;
    options.degree = 96;
    options.probes = probes;
    const double error = relative_error(pr::hks_chebyshev(r.L, r.mass, r.times, options), r.exact);
    MESSAGE("cheb probes " << probes << ": relative error " << error);
    CHECK(error < 0.8 * previous);
    previous = error;
  }
  // Deterministic for a seed, different for another.
  pr::HksChebyshevOptions options;
  const pr::Mat a = pr::hks_chebyshev(r.L, r.mass, r.times, options);
  CHECK((a - pr::hks_chebyshev(r.L, r.mass, r.times, options)).norm() == 0.0);
  options.seed = 14;
  CHECK((a - pr::hks_chebyshev(r.L, r.mass, r.times, options)).norm() > 0.0);
}

TEST_CASE("HKS-Padé error falls with the number of backward-Euler steps and with the probes") {
  const Reference& r = reference();
  double previous = 1e300;
  for (const int steps : {1, 4, 16}) {
    pr::HksPadeOptions options;
    options.steps = steps;
    options.probes = 0;
    const double error =
        relative_error(pr::hks_pade(r.L, r.mass, time_subset(r.times), options), column_subset(r.exact));
    MESSAGE("pade steps " << steps << ": relative error " << error);
    CHECK(error < 0.6 * previous);
    previous = error;
  }
  // The probed estimate converges to the exact-diagonal one.
  pr::HksPadeOptions options;
  options.probes = 0;
  const pr::Vec times = time_subset(r.times);
  const pr::Mat exact_diagonal = pr::hks_pade(r.L, r.mass, times, options);
  previous = 1e300;
  for (const int probes : {4, 16, 64}) {
    options.probes = probes;
    const double error = relative_error(pr::hks_pade(r.L, r.mass, times, options), exact_diagonal);
    CHECK(error < 0.8 * previous);
    previous = error;
  }
}

TEST_CASE("HKS-MR proxy correlates with the exact HKS and is deterministic") {
  const Reference& r = reference(3);
  const pr::EdgeGraph graph = pr::edge_graph(r.mesh);
  pr::HksMultiresolutionOptions options;
  options.landmarks = 160;
  const pr::Mat proxy = pr::hks_multiresolution(r.mesh, graph, r.L, r.mass, r.times, options);
  REQUIRE(proxy.rows() == r.mesh.num_vertices());
  REQUIRE(proxy.cols() == r.times.size());
  for (const Eigen::Index t : {Eigen::Index{8}, Eigen::Index{12}, Eigen::Index{16}, Eigen::Index{20}}) {
    const double rho = correlation(proxy.col(t), r.exact.col(t));
    MESSAGE("mr proxy t=" << r.times(t) << ": correlation " << rho << ", mean ratio "
                          << proxy.col(t).mean() / r.exact.col(t).mean());
    // Mid times (diffusion length √(4t) ≈ 0.25, a few landmark spacings √(1/160) ≈ 0.08):
    // below that the coarse space cannot resolve the kernel's peak.
    if (t >= 16) CHECK(rho > 0.8);
  }
  // At large t both tend to 1/area = 1 (zero mode kept).
  CHECK(proxy.col(r.times.size() - 1).mean() ==
        doctest::Approx(r.exact.col(r.times.size() - 1).mean()).epsilon(0.2));
  CHECK((proxy - pr::hks_multiresolution(r.mesh, graph, r.L, r.mass, r.times, options)).norm() == 0.0);

  // The finite-volume coarse operator is on the mesh Laplacian's scale: at large t its heat
  // diagonal also approaches 1/area, and it follows the exact HKS at the largest times.
  options.coarse_operator = pr::HksCoarseOperator::finite_volume;
  const pr::Mat fv = pr::hks_multiresolution(r.mesh, graph, r.L, r.mass, r.times, options);
  const Eigen::Index last = r.times.size() - 1;
  MESSAGE("finite-volume proxy: last-time correlation " << correlation(fv.col(last), r.exact.col(last))
                                                        << ", mean " << fv.col(last).mean() << " vs "
                                                        << r.exact.col(last).mean());
  CHECK(fv.allFinite());
  CHECK(fv.col(last).mean() == doctest::Approx(r.exact.col(last).mean()).epsilon(0.25));
}

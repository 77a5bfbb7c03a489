// Local descriptors: DGM (Algorithm 1), seed moments, normalisation; spectral descriptors at the end.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "descriptors/dgm.h"
#include "descriptors/moments.h"
#include "descriptors/normalization.h"
#include "descriptors/tensor.h"
#include "fields/geodesic_fields.h"
#include "fields/heat_method.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "operators/factorization.h"
#include "operators/laplacian.h"
#include "test_meshes.h"

namespace {

using namespace pr;

DgmResult dgm_of(const TriMesh& mesh, const DgmOptions& options) {
  return compute_dgm(mesh, cotan_stiffness(mesh), lumped_mass(mesh), edge_graph(mesh), options);
}

struct PermutationCheck {
  double relative_error;  // ‖D(perm) mapped back − D‖ / ‖D‖
  bool same_seeds;        // the relabelled seeds are the original seeds, in order
};

PermutationCheck permutation_check(const TriMesh& mesh, const DgmOptions& options, std::uint64_t seed) {
  Rng rng(seed);
  const std::vector<int> perm = random_permutation(mesh.num_vertices(), rng);
  const DgmResult original = dgm_of(mesh, options);
  const DgmResult relabelled = dgm_of(test::permuted_mesh(mesh, perm), options);
  Mat mapped_back(original.moments.rows(), original.moments.cols());
  for (std::size_t i = 0; i < perm.size(); ++i)
    mapped_back.row(perm[i]) = relabelled.moments.row(static_cast<Eigen::Index>(i));
  bool same_seeds = original.seeds.size() == relabelled.seeds.size();
  for (std::size_t i = 0; same_seeds && i < original.seeds.size(); ++i)
    same_seeds = perm[static_cast<std::size_t>(relabelled.seeds[i])] == original.seeds[i];
  return {(mapped_back - original.moments).norm() / original.moments.norm(), same_seeds};
}

}  // namespace

TEST_CASE("seed_moments against hand-computed population moments") {
  // Row 0: [1, 2, 3, 6]: mean 3, deviations (−2, −1, 0, 3): m2 = 14/4, m3 = 18/4, m4 = 98/4.
  // Row 1: constant → skewness and kurtosis defined as 0. Row 2: symmetric → skewness 0.
  const Mat fields{{1.0, 2.0, 3.0, 6.0}, {2.0, 2.0, 2.0, 2.0}, {-1.0, 1.0, -1.0, 1.0}};
  const Mat m = seed_moments(fields);
  REQUIRE(m.rows() == 3);
  REQUIRE(m.cols() == 6);
  CHECK(m(0, 0) == doctest::Approx(3.0));
  CHECK(m(0, 1) == doctest::Approx(3.5));
  CHECK(m(0, 2) == doctest::Approx(4.5 / std::pow(3.5, 1.5)));
  CHECK(m(0, 3) == doctest::Approx(24.5 / (3.5 * 3.5) - 3.0));
  CHECK(m(0, 4) == 1.0);
  CHECK(m(0, 5) == 6.0);
  const std::vector<double> constant_row = {2.0, 0.0, 0.0, 0.0, 2.0, 2.0};
  for (int c = 0; c < 6; ++c) CHECK(m(1, c) == constant_row[static_cast<std::size_t>(c)]);
  CHECK(m(2, 1) == doctest::Approx(1.0));
  CHECK(m(2, 2) == doctest::Approx(0.0));
  CHECK(m(2, 3) == doctest::Approx(-2.0));  // two-point distribution: excess kurtosis 1 − 3

  // A subset keeps the requested order.
  const Mat subset = seed_moments(fields, {Moment::max, Moment::mean});
  REQUIRE(subset.cols() == 2);
  CHECK(subset.col(0) == m.col(5));
  CHECK(subset.col(1) == m.col(0));
  CHECK_THROWS_AS(seed_moments(Mat(3, 0)), InvalidInputError);

  for (const Moment moment : kAllMoments) CHECK(moment_from_string(to_string(moment)) == moment);
  CHECK_THROWS_AS(moment_from_string("std"), InvalidInputError);
}

TEST_CASE("z-score + signed log normalisation") {
  Rng rng(11);
  Mat X(50, 3);
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    X.row(i) << 100.0 + 5.0 * rng.normal(), std::exp(3.0 * rng.normal()), 7.0;
  const FeatureStandardizer standardizer = FeatureStandardizer::fit(X);
  const Mat Z = standardizer.apply(X);
  for (int c = 0; c < 2; ++c) {
    CHECK(Z.col(c).mean() == doctest::Approx(0.0).epsilon(1e-12).scale(1.0));
    CHECK(std::sqrt(Z.col(c).squaredNorm() / 50.0) == doctest::Approx(1.0).epsilon(1e-12));
  }
  CHECK(standardizer.std(2) == 1.0);  // constant column: centred only
  CHECK(Z.col(2).cwiseAbs().maxCoeff() == 0.0);

  // signed_log is odd and equals log(1 + z) on z ≥ 0.
  const Mat S = signed_log(Z);
  CHECK((signed_log(-Z) + S).cwiseAbs().maxCoeff() == 0.0);
  CHECK(signed_log(Mat::Constant(1, 1, std::exp(1.0) - 1.0))(0, 0) == doctest::Approx(1.0));
  CHECK((zscore_signed_log(X) - S).cwiseAbs().maxCoeff() == 0.0);
  // Fitted statistics are reused on other data (dataset-scope z-score).
  const Mat shifted = standardizer.apply(X.array() + 1.0);
  CHECK(shifted(0, 0) == doctest::Approx(Z(0, 0) + 1.0 / standardizer.std(0)));
  CHECK_THROWS_AS(standardizer.apply(Mat(2, 4)), InvalidInputError);
  CHECK_THROWS_AS(FeatureStandardizer::fit(Mat(0, 3)), InvalidInputError);
}

TEST_CASE("compute_dgm assembles Algorithm 1 scale-major from its parts") {
  const TriMesh mesh = test::icosphere(2);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  const EdgeGraph graph = edge_graph(mesh);
  DgmOptions options;
  options.seed_count = 10;
  options.moments = {Moment::mean, Moment::variance, Moment::min};
  const DgmResult dgm = compute_dgm(mesh, L, mass, graph, options);
  REQUIRE(dgm.moments.rows() == mesh.num_vertices());
  REQUIRE(dgm.moments.cols() == 3 * 4);
  REQUIRE(dgm.raw_stats.size() == 4);
  CHECK(dgm.seeds == farthest_point_seeds(mesh, graph, 10, SeedMode::euclidean_deterministic));
  const HeatResponseSolver solver(L, mass, options.heat);
  for (int j = 0; j < 4; ++j) {
    CAPTURE(j);
    Mat fields = solver.raw_responses(j, dgm.seeds);
    CHECK(dgm.raw_stats[static_cast<std::size_t>(j)].max == raw_response_stats(fields).max);
    varadhan_transform(fields);
    CHECK((dgm.moments.middleCols(3 * j, 3) - seed_moments(fields, options.moments)).norm() == 0.0);
  }
  // Nearest-seed response is 0 at every seed (Eq. 2 maps the maximum, at the source, to 0).
  for (const int s : dgm.seeds) CHECK(dgm.moments(s, 2) == 0.0);
  // Larger scales diffuse further: the mean distance-like field changes with t.
  CHECK((dgm.moments.col(0) - dgm.moments.col(9)).norm() > 1e-3);
}

TEST_CASE("multistep DGM: split step time solves each step at t/steps, full step time at t") {
  const TriMesh mesh = test::icosphere(2);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  const EdgeGraph graph = edge_graph(mesh);
  DgmOptions split;
  split.seed_count = 8;
  split.heat.steps = 2;
  split.heat.scales = {0.02, 0.06};
  split.split_step_time = true;
  DgmOptions full = split;
  full.split_step_time = false;
  full.heat.scales = {0.01, 0.03};  // t/steps
  const DgmResult a = compute_dgm(mesh, L, mass, graph, split), b = compute_dgm(mesh, L, mass, graph, full);
  CHECK((a.moments - b.moments).norm() == 0.0);
  CHECK(a.scales == split.heat.scales);  // the scales a table reports stay t
  full.heat.scales = split.heat.scales;
  CHECK((compute_dgm(mesh, L, mass, graph, full).moments - a.moments).norm() > 1e-6);
  // One step: both readings are the same solve.
  split.heat.steps = full.heat.steps = 1;
  CHECK((compute_dgm(mesh, L, mass, graph, split).moments - compute_dgm(mesh, L, mass, graph, full).moments)
            .norm() == 0.0);
}

TEST_CASE("DGM on the paper system: the checked LDLT path equals the UMFPACK path to 1e-9") {
  std::vector<std::pair<std::string, TriMesh>> meshes = {{"icosphere(3)", test::icosphere(3)},
                                                         {"grid 30x20", test::grid(30, 20)}};
  for (const char* file : {"bull.off", "cow.off", "elk.off"})
    meshes.emplace_back(file, read_mesh(test::cgal_mesh(file)));
  for (auto& [name, mesh] : meshes) {
    CAPTURE(name);
    center_and_normalize_area(mesh);
    DgmOptions ldlt;
    ldlt.heat.system = HeatSystem::paper;
    REQUIRE(ldlt.heat.indefinite_factorization == FactorizationKind::cholmod_ldlt);  // the default
    DgmOptions lu = ldlt;
    lu.heat.indefinite_factorization = FactorizationKind::umfpack_lu;
    const DgmResult a = dgm_of(mesh, ldlt), b = dgm_of(mesh, lu);
    REQUIRE(a.heat_solves.size() == 4);
    for (const HeatSolveReport& solve : a.heat_solves) {
      CHECK(solve.factorization == FactorizationKind::cholmod_ldlt);
      CHECK_FALSE(solve.lu_fallback);
    }
    CHECK(a.seeds == b.seeds);
    for (Eigen::Index c = 0; c < a.moments.cols(); ++c) {
      CAPTURE(c);
      CHECK((a.moments.col(c) - b.moments.col(c)).cwiseAbs().maxCoeff() <=
            1e-9 * b.moments.col(c).cwiseAbs().maxCoeff());
    }
  }
}

TEST_CASE(
    "DGM on the paper system: the mumps_ldlt path equals the cholmod_ldlt one to 1e-9, any thread count") {
  std::vector<std::pair<std::string, TriMesh>> meshes = {{"icosphere(3)", test::icosphere(3)}};
  for (const char* file : {"cow.off", "elk.off"}) meshes.emplace_back(file, read_mesh(test::cgal_mesh(file)));
  const int threads = thread_count();
  for (auto& [name, mesh] : meshes) {
    CAPTURE(name);
    center_and_normalize_area(mesh);
    DgmOptions ldlt;
    ldlt.heat.system = HeatSystem::paper;
    ldlt.heat.indefinite_factorization = FactorizationKind::cholmod_ldlt;
    DgmOptions mumps = ldlt;
    mumps.heat.indefinite_factorization = FactorizationKind::mumps_ldlt;
    set_thread_count(1);
    const DgmResult one = dgm_of(mesh, mumps);
    set_thread_count(2);
    const DgmResult two = dgm_of(mesh, mumps);
    set_thread_count(threads);
    const DgmResult reference = dgm_of(mesh, ldlt);
    REQUIRE(one.heat_solves.size() == 4);
    for (const HeatSolveReport& solve : one.heat_solves) {
      CHECK(solve.factorization == FactorizationKind::mumps_ldlt);
      CHECK_FALSE(solve.lu_fallback);
    }
    CHECK((one.moments - two.moments).cwiseAbs().maxCoeff() == 0.0);  // bit for bit at 1 and 2 threads
    for (Eigen::Index c = 0; c < one.moments.cols(); ++c) {
      CAPTURE(c);
      CHECK((one.moments.col(c) - reference.moments.col(c)).cwiseAbs().maxCoeff() <=
            1e-9 * reference.moments.col(c).cwiseAbs().maxCoeff());
    }
  }
}

TEST_CASE("DGM size rule: mumps_ldlt at and above the threshold (1e-9 of cholmod_ldlt), bitwise LDLT below") {
  TriMesh mesh = read_mesh(test::cgal_mesh("cow.off"));
  center_and_normalize_area(mesh);
  const int n = mesh.num_vertices();
  DgmOptions ldlt;
  ldlt.heat.system = HeatSystem::paper;
  ldlt.heat.mumps_min_vertices = 0;  // cholmod_ldlt at every size
  const DgmResult reference = dgm_of(mesh, ldlt);
  DgmOptions rule = ldlt;
  rule.heat.mumps_min_vertices = n + 1;
  const DgmResult below = dgm_of(mesh, rule);
  rule.heat.mumps_min_vertices = n;
  const DgmResult at = dgm_of(mesh, rule);
  REQUIRE(below.heat_solves.size() == 4);
  REQUIRE(at.heat_solves.size() == 4);
  for (std::size_t j = 0; j < 4; ++j) {
    CHECK(below.heat_solves[j].factorization == FactorizationKind::cholmod_ldlt);
    CHECK(at.heat_solves[j].factorization == FactorizationKind::mumps_ldlt);
    CHECK_FALSE(at.heat_solves[j].lu_fallback);
  }
  CHECK((below.moments - reference.moments).cwiseAbs().maxCoeff() == 0.0);
  CHECK((at.moments - reference.moments).cwiseAbs().maxCoeff() > 0.0);  // really another factorisation
  for (Eigen::Index c = 0; c < at.moments.cols(); ++c) {
    CAPTURE(c);
    CHECK((at.moments.col(c) - reference.moments.col(c)).cwiseAbs().maxCoeff() <=
          1e-9 * reference.moments.col(c).cwiseAbs().maxCoeff());
  }
}

TEST_CASE("DGM at a near-resonant scale: that scale falls back to LU and its report says so") {
  TriMesh mesh = test::icosphere(2);
  center_and_normalize_area(mesh);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  DgmOptions options;
  options.heat.system = HeatSystem::paper;
  options.seed_count = 8;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Mat> pencil(
      Mat(L), Mat((mass.array() + options.heat.epsilon).matrix().asDiagonal()));
  options.heat.scales = {0.03, (1.0 + 1e-13) / pencil.eigenvalues()(12), 0.15};
  DgmOptions lu = options;
  lu.heat.indefinite_factorization = FactorizationKind::umfpack_lu;
  const EdgeGraph graph = edge_graph(mesh);
  const DgmResult dgm = compute_dgm(mesh, L, mass, graph, options);
  const DgmFields fields = compute_dgm_fields(mesh, L, mass, graph, options);
  const DgmResult reference = compute_dgm(mesh, L, mass, graph, lu);
  REQUIRE(dgm.heat_solves.size() == 3);
  REQUIRE(fields.heat_solves.size() == 3);
  for (const std::size_t j : {0, 2}) {
    CHECK_FALSE(dgm.heat_solves[j].lu_fallback);
    CHECK(dgm.heat_solves[j].factorization == FactorizationKind::cholmod_ldlt);
  }
  CHECK(dgm.heat_solves[1].lu_fallback);
  CHECK(fields.heat_solves[1].lu_fallback);
  CHECK(dgm.heat_solves[1].factorization == FactorizationKind::umfpack_lu);
  CHECK(dgm.heat_solves[1].fallback_reason.find("near-zero pivot") != std::string::npos);
  // The resonant scale's channels are UMFPACK's, bit for bit.
  const Eigen::Index channels = static_cast<Eigen::Index>(options.moments.size());
  CHECK((dgm.moments.middleCols(channels, channels) - reference.moments.middleCols(channels, channels))
            .cwiseAbs()
            .maxCoeff() == 0.0);
  // Distance fields solve no heat system and report none.
  DgmOptions geodesic = options;
  geodesic.field = DgmField::graph_geodesic;
  CHECK(compute_dgm(mesh, L, mass, graph, geodesic).heat_solves.empty());
}

TEST_CASE("compute_dgm does not depend on the thread count") {
  const TriMesh mesh = test::icosphere(3);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  const EdgeGraph graph = edge_graph(mesh);
  const int previous_threads = thread_count();
  for (const HeatSystem system : {HeatSystem::as_written, HeatSystem::paper}) {
    CAPTURE(to_string(system));
    DgmOptions options;
    options.heat.system = system;
    set_thread_count(1);
    const DgmResult serial = compute_dgm(mesh, L, mass, graph, options);
    set_thread_count(4);
    const DgmResult parallel = compute_dgm(mesh, L, mass, graph, options);
    CHECK(serial.seeds == parallel.seeds);
    CHECK((serial.moments - parallel.moments).cwiseAbs().maxCoeff() == 0.0);
    for (std::size_t j = 0; j < serial.raw_stats.size(); ++j)
      CHECK(serial.raw_stats[j].negative_fraction == parallel.raw_stats[j].negative_fraction);
  }
  set_thread_count(previous_threads);
}

TEST_CASE("DGM is invariant to vertex numbering for the deterministic seed modes") {
  // Radial noise removes the sphere's symmetries so the test exercises the solve, not ties.
  TriMesh mesh = test::icosphere(3);
  Rng noise(21);
  for (int v = 0; v < mesh.num_vertices(); ++v) mesh.V.row(v) *= 1.0 + 0.05 * noise.uniform(-1.0, 1.0);
  for (const HeatSystem system : {HeatSystem::as_written, HeatSystem::paper}) {
    for (const SeedMode mode : {SeedMode::euclidean_deterministic, SeedMode::geodesic_deterministic}) {
      CAPTURE(to_string(system));
      CAPTURE(to_string(mode));
      DgmOptions options;
      options.heat.system = system;
      options.seed_mode = mode;
      const PermutationCheck check = permutation_check(mesh, options, 99);
      CHECK(check.same_seeds);
      CHECK(check.relative_error <= 1e-9);
    }
  }
  // A grid is full of exact distance ties: only the coordinate-lexicographic tie-break keeps the
  // seeds, hence the descriptor, independent of the numbering.
  const TriMesh grid = test::grid(12, 10);
  for (const SeedMode mode : {SeedMode::euclidean_deterministic, SeedMode::geodesic_deterministic}) {
    CAPTURE(to_string(mode));
    DgmOptions options;
    options.seed_mode = mode;
    const PermutationCheck check = permutation_check(grid, options, 4);
    CHECK(check.same_seeds);
    CHECK(check.relative_error <= 1e-9);
  }
  // The random first seed is a vertex index, so relabelling changes the seeds and the descriptor.
  DgmOptions random;
  random.seed_mode = SeedMode::euclidean_random;
  const PermutationCheck check = permutation_check(mesh, random, 99);
  CHECK_FALSE(check.same_seeds);
  CHECK(check.relative_error > 1e-3);
}

TEST_CASE("DGM on a real scanned mesh is invariant to vertex numbering") {
  TriMesh mesh = load_mesh(test::cgal_mesh("elk.off"));
  center_and_normalize_area(mesh);
  DgmOptions options;
  options.seed_mode = SeedMode::geodesic_deterministic;
  const PermutationCheck check = permutation_check(mesh, options, 5);
  CHECK(check.same_seeds);
  CHECK(check.relative_error <= 1e-9);
}

// --- DGM field modes, adaptive scales, tensor branch, PCA whitening (field ablations) ---

namespace {

TriMesh noisy_sphere(int levels, std::uint64_t seed) {
  TriMesh mesh = test::icosphere(levels);
  Rng noise(seed);
  for (int v = 0; v < mesh.num_vertices(); ++v) mesh.V.row(v) *= 1.0 + 0.05 * noise.uniform(-1.0, 1.0);
  return mesh;
}

}  // namespace

TEST_CASE("DGM distance fields: moments of log(1 + d/t) per scale, from one distance matrix") {
  const TriMesh mesh = noisy_sphere(3, 21);
  const EdgeGraph graph = edge_graph(mesh);
  for (const DgmField field : {DgmField::graph_geodesic, DgmField::heat_method_geodesic}) {
    CAPTURE(to_string(field));
    DgmOptions options;
    options.field = field;
    options.seed_mode = SeedMode::geodesic_deterministic;
    const DgmResult dgm = dgm_of(mesh, options);
    REQUIRE(dgm.moments.cols() == dgm_channel_count(options));
    REQUIRE(dgm.moments.cols() == 24);
    CHECK(dgm.scales == options.heat.scales);
    const Mat distances = field == DgmField::graph_geodesic ? graph_geodesic_distances(graph, dgm.seeds)
                                                            : HeatMethodSolver(mesh).distances(dgm.seeds);
    for (std::size_t j = 0; j < options.heat.scales.size(); ++j) {
      const Mat expected = seed_moments(log_distance_field(distances, options.heat.scales[j]));
      CHECK((dgm.moments.middleCols(static_cast<Eigen::Index>(6 * j), 6) - expected).cwiseAbs().maxCoeff() ==
            0.0);
      CHECK(dgm.raw_stats[j].negative_fraction == 0.0);
      CHECK(dgm.raw_stats[j].max == doctest::Approx(distances.maxCoeff()));
    }
    // A distance field is not the implicit response: the modes really differ.
    DgmOptions implicit = options;
    implicit.field = DgmField::implicit_heat;
    CHECK((dgm_of(mesh, implicit).moments - dgm.moments).norm() > 0.1 * dgm.moments.norm());
  }
  CHECK(dgm_field_from_string("heat_method_geodesic") == DgmField::heat_method_geodesic);
  CHECK_THROWS_AS(dgm_field_from_string("heat"), InvalidInputError);
}

TEST_CASE("DGM distance fields are invariant to vertex numbering for deterministic seeds") {
  const TriMesh mesh = noisy_sphere(3, 21);
  for (const SeedMode mode : {SeedMode::euclidean_deterministic, SeedMode::geodesic_deterministic}) {
    CAPTURE(to_string(mode));
    DgmOptions options;
    options.seed_mode = mode;
    options.field = DgmField::graph_geodesic;
    const PermutationCheck graph_check = permutation_check(mesh, options, 99);
    CHECK(graph_check.same_seeds);
    CHECK(graph_check.relative_error <= 1e-12);
    options.field = DgmField::heat_method_geodesic;
    const PermutationCheck heat_check = permutation_check(mesh, options, 99);
    MESSAGE(to_string(mode) << ": heat-method DGM permutation rel. error " << heat_check.relative_error);
    CHECK(heat_check.same_seeds);
    CHECK(heat_check.relative_error <= 1e-9);  // CGAL's SimplicialLDLT ordering follows the numbering
  }
}

TEST_CASE("adaptive_scales: pyFM's log-spaced HKS grid between 4ln10/λ_max and 4ln10/λ_1") {
  Vec eigenvalues(5);
  eigenvalues << 1e-13, 2.0, 5.0, 9.0, 40.0;  // the constant mode is skipped
  const std::vector<double> scales = adaptive_scales(eigenvalues, 4);
  REQUIRE(scales.size() == 4);
  const double c = 4.0 * std::log(10.0);
  CHECK(scales.front() == doctest::Approx(c / 40.0).epsilon(1e-12));
  CHECK(scales.back() == doctest::Approx(c / 2.0).epsilon(1e-12));
  for (std::size_t i = 1; i < scales.size(); ++i) {
    CHECK(scales[i] > scales[i - 1]);
    CHECK(scales[i] / scales[i - 1] ==
          doctest::Approx(std::pow(20.0, 1.0 / 3.0)).epsilon(1e-12));  // log-spaced
  }
  CHECK(adaptive_scales(eigenvalues, 1) == std::vector<double>{c / 2.0});
  Vec one_positive(2);
  one_positive << 0.0, 3.0;
  CHECK_THROWS_AS(adaptive_scales(one_positive, 4), InvalidInputError);
  CHECK_THROWS_AS(adaptive_scales(eigenvalues, 0), InvalidInputError);

  // Wired into compute_dgm: the adaptive scales replace the fixed ones, same channel count.
  const TriMesh mesh = noisy_sphere(2, 3);
  DgmOptions options;
  options.scales_from_spectrum = true;
  CHECK_THROWS_AS(dgm_of(mesh, options), InvalidInputError);
  const DgmResult adaptive =
      compute_dgm(mesh, cotan_stiffness(mesh), lumped_mass(mesh), edge_graph(mesh), options, eigenvalues);
  CHECK(adaptive.scales == scales);
  CHECK(adaptive.moments.cols() == dgm_channel_count(options));
  DgmOptions fixed;
  fixed.heat.scales = scales;
  CHECK((dgm_of(mesh, fixed).moments - adaptive.moments).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("seed covariance invariants by hand") {
  // Two seeds at (±1, 0, 0) seen with equal fields: weights ½ each, C = e_x e_xᵀ.
  Eigen::MatrixX3d seeds(2, 3);
  seeds << 1, 0, 0, -1, 0, 0;
  Mat fields(2, 2);
  fields << 0.5, 0.5,  // equidistant vertex
      0.0, 5.0;        // vertex at seed 0: weight of seed 1 is e^{−50}
  const Mat inv = seed_covariance_invariants(fields, seeds, 0.1);
  REQUIRE(inv.cols() == kTensorChannels);
  CHECK(inv(0, 0) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(std::abs(inv(0, 1)) <= 1e-12);
  CHECK(std::abs(inv(0, 2)) <= 1e-12);
  CHECK(inv(1, 0) == doctest::Approx(4.0 * std::exp(-50.0)).epsilon(1e-6));  // 4 w₀w₁ ≈ 4e^{−50}
  // Three seeds of an equilateral triangle at equal weights: a rank-two C with λ1 = λ2.
  Eigen::MatrixX3d triangle(3, 3);
  triangle << 1, 0, 0, -0.5, std::sqrt(3.0) / 2, 0, -0.5, -std::sqrt(3.0) / 2, 0;
  const Mat equal = seed_covariance_invariants(Mat::Constant(1, 3, 0.3), triangle, 0.1);
  CHECK(equal(0, 0) == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(equal(0, 1) == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(std::abs(equal(0, 2)) <= 1e-12);
  CHECK_THROWS_AS(seed_covariance_invariants(fields, triangle, 0.1), InvalidInputError);
  CHECK_THROWS_AS(seed_covariance_invariants(fields, seeds, 0.0), InvalidInputError);
}

TEST_CASE("DGM tensor branch: appends 3 channels per scale, invariant to rotating the mesh") {
  const TriMesh mesh = noisy_sphere(3, 21);
  const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
                                    Eigen::AngleAxisd(1.9, Eigen::Vector3d::UnitZ()))
                                       .toRotationMatrix();
  TriMesh rotated = mesh;
  rotated.V = (mesh.V * rotation.transpose()).eval();
  for (const DgmField field : {DgmField::implicit_heat, DgmField::graph_geodesic}) {
    CAPTURE(to_string(field));
    DgmOptions options;
    options.field = field;
    const DgmResult plain = dgm_of(mesh, options);
    options.tensor_branch = true;
    const DgmResult with_tensor = dgm_of(mesh, options);
    REQUIRE(with_tensor.moments.cols() == dgm_channel_count(options));
    REQUIRE(with_tensor.moments.cols() == 24 + 3 * 4);
    CHECK((with_tensor.moments.leftCols(24) - plain.moments).cwiseAbs().maxCoeff() == 0.0);
    const Mat tensor = with_tensor.moments.rightCols(12);
    CHECK(tensor.minCoeff() >= 0.0);
    for (int j = 0; j < 4; ++j) {  // λ1 ≥ λ2 ≥ λ3 within every scale block
      CHECK((tensor.col(3 * j).array() >= tensor.col(3 * j + 1).array()).all());
      CHECK((tensor.col(3 * j + 1).array() >= tensor.col(3 * j + 2).array()).all());
    }
    CHECK(tensor.col(0).maxCoeff() > 1e-3);  // not a degenerate all-zero channel
    const DgmResult turned = dgm_of(rotated, options);
    CHECK(turned.seeds == with_tensor.seeds);
    const double relative = (turned.moments - with_tensor.moments).norm() / with_tensor.moments.norm();
    CHECK(relative <= 1e-9);
  }
}

TEST_CASE("PcaWhitener: identity covariance on its fitting data, deterministic, floored") {
  Rng rng(8);
  const Eigen::Index n = 500, d = 5;
  Mat latent(n, d);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < d; ++j) latent(i, j) = rng.normal();
  Mat mixing(d, d);
  for (Eigen::Index i = 0; i < d; ++i)
    for (Eigen::Index j = 0; j < d; ++j) mixing(i, j) = rng.uniform(-2.0, 2.0);
  Mat X = latent * mixing;
  X.col(2).array() += 7.0;
  const PcaWhitener whitener = PcaWhitener::fit(X);
  const Mat Y = whitener.apply(X);
  REQUIRE(Y.cols() == d);
  const Vec mean = Y.colwise().mean().transpose();
  const Mat covariance =
      (Y.rowwise() - mean.transpose()).transpose() * (Y.rowwise() - mean.transpose()) / double(n);
  CHECK(mean.cwiseAbs().maxCoeff() <= 1e-10);
  CHECK((covariance - Mat::Identity(d, d)).cwiseAbs().maxCoeff() <= 1e-9);
  for (Eigen::Index i = 1; i < d; ++i) CHECK(whitener.eigenvalues(i) <= whitener.eigenvalues(i - 1));
  // Pooled fit over per-shape blocks is the fit over the stacked rows.
  const PcaWhitener pooled = PcaWhitener::fit(std::vector<Mat>{X.topRows(200), X.bottomRows(300)});
  CHECK((pooled.apply(X) - Y).cwiseAbs().maxCoeff() <= 1e-9);
  // A constant column gets eigenvalue ~0: floored, so it is not amplified into noise.
  Mat with_constant(n, d + 1);
  with_constant << X, Vec::Constant(n, 3.0);
  const Mat Z = PcaWhitener::fit(with_constant).apply(with_constant);
  CHECK(Z.allFinite());
  CHECK(Z.col(d).cwiseAbs().maxCoeff() <= 1e-3);
  CHECK_THROWS_AS(whitener.apply(with_constant), InvalidInputError);
  CHECK_THROWS_AS(PcaWhitener::fit(Mat(0, 3)), InvalidInputError);
}

// --- spectral descriptors (HKS/WKS/SI-HKS) ---

TEST_CASE("compute_dgm_fields: the per-seed fields whose moments are compute_dgm's columns") {
  const TriMesh mesh = test::icosphere(2);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  const EdgeGraph graph = edge_graph(mesh);
  for (const DgmField field : {DgmField::implicit_heat, DgmField::graph_geodesic}) {
    for (const HeatSystem system : {HeatSystem::as_written, HeatSystem::paper}) {
      CAPTURE(to_string(field));
      CAPTURE(to_string(system));
      DgmOptions options;
      options.seed_count = 12;
      options.field = field;
      options.heat.system = system;
      options.tensor_branch = true;  // the moment columns still come first
      const DgmResult dgm = compute_dgm(mesh, L, mass, graph, options);
      const DgmFields fields = compute_dgm_fields(mesh, L, mass, graph, options);
      CHECK(fields.seeds == dgm.seeds);
      CHECK(fields.scales == dgm.scales);
      REQUIRE(fields.fields.size() == options.heat.scales.size());
      REQUIRE(fields.raw_stats.size() == options.heat.scales.size());
      const Eigen::Index channels = static_cast<Eigen::Index>(options.moments.size());
      for (std::size_t j = 0; j < fields.fields.size(); ++j) {
        CAPTURE(j);
        const Mat& phi = fields.fields[j];
        REQUIRE(phi.rows() == mesh.num_vertices());
        REQUIRE(phi.cols() == 12);
        // Bit for bit: the moments of the returned fields are the descriptor's columns.
        CHECK((seed_moments(phi, options.moments) -
               dgm.moments.middleCols(static_cast<Eigen::Index>(j) * channels, channels))
                  .cwiseAbs()
                  .maxCoeff() == 0.0);
        CHECK(fields.raw_stats[j].min == dgm.raw_stats[j].min);
        CHECK(fields.raw_stats[j].negative_fraction == dgm.raw_stats[j].negative_fraction);
        // Eq. 2 / log-distance normalisation: every seed's field starts at 0.
        for (Eigen::Index s = 0; s < phi.cols(); ++s) CHECK(phi.col(s).minCoeff() == 0.0);
      }
      // The fields depend on the seed: two seeds' fields differ (not one diagonal signature).
      CHECK((fields.fields[0].col(0) - fields.fields[0].col(1)).norm() > 1e-3);
    }
  }
  DgmOptions bad;
  bad.heat.scales.clear();
  CHECK_THROWS_AS(compute_dgm_fields(mesh, L, mass, graph, bad), InvalidInputError);
  bad = DgmOptions{};
  bad.scales_from_spectrum = true;
  CHECK_THROWS_AS(compute_dgm_fields(mesh, L, mass, graph, bad), InvalidInputError);
}

TEST_CASE(
    "DGM explicit seeds replace sampling, and probe noise is seeded, per-shape and thread-independent") {
  const TriMesh mesh = test::icosphere(2);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  const EdgeGraph graph = edge_graph(mesh);
  DgmOptions options;
  options.seed_count = 6;
  const DgmResult sampled = compute_dgm(mesh, L, mass, graph, options);
  // The sampled seeds given explicitly reproduce the descriptor bit for bit; other seeds do not.
  DgmOptions given = options;
  given.explicit_seeds = sampled.seeds;
  const DgmResult same = compute_dgm(mesh, L, mass, graph, given);
  CHECK(same.seeds == sampled.seeds);
  CHECK((same.moments - sampled.moments).cwiseAbs().maxCoeff() == 0.0);
  given.explicit_seeds = {0, 5, 9};
  const DgmResult other = compute_dgm(mesh, L, mass, graph, given);
  CHECK(other.seeds == std::vector<int>{0, 5, 9});
  CHECK((other.moments - sampled.moments).norm() > 1e-3);
  given.explicit_seeds = {mesh.num_vertices()};
  CHECK_THROWS_AS(compute_dgm(mesh, L, mass, graph, given), InvalidInputError);

  for (const DgmField field : {DgmField::implicit_heat, DgmField::graph_geodesic}) {
    CAPTURE(to_string(field));
    DgmOptions noisy = options;
    noisy.field = field;
    const DgmResult clean = compute_dgm(mesh, L, mass, graph, noisy);
    noisy.noise_sigma = 0.05;
    const int previous_threads = thread_count();
    set_thread_count(1);
    const DgmResult a = compute_dgm(mesh, L, mass, graph, noisy);
    set_thread_count(4);
    const DgmResult b = compute_dgm(mesh, L, mass, graph, noisy);
    set_thread_count(previous_threads);
    CHECK((a.moments - b.moments).cwiseAbs().maxCoeff() == 0.0);
    const double change = (a.moments - clean.moments).norm() / clean.moments.norm();
    CHECK(change > 1e-4);  // the noise reaches the descriptor
    // Distances take the noise additively; the log of a noisy tiny heat response amplifies it.
    if (field == DgmField::graph_geodesic) CHECK(change < 0.5);
    noisy.noise_seed = 14;
    CHECK((compute_dgm(mesh, L, mass, graph, noisy).moments - a.moments).norm() > 0.0);
    // A translated copy (different coordinates) draws different noise, not the same pattern.
    TriMesh moved = mesh;
    moved.V.col(0).array() += 0.5;
    noisy.noise_seed = 13;
    const DgmResult moved_noisy = compute_dgm(moved, L, mass, graph, noisy);
    const DgmResult moved_clean = compute_dgm(moved, L, mass, graph, [&] {
      DgmOptions c = noisy;
      c.noise_sigma = 0;
      return c;
    }());
    CHECK(((moved_noisy.moments - moved_clean.moments) - (a.moments - clean.moments)).norm() > 1e-6);
  }
}

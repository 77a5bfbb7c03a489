// Seeds (paper, "Seed Selection"), implicit heat responses (Eq. 1) and the Varadhan transform (Eq. 2).
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/rng.h"
#include "fields/heat_response.h"
#include "fields/seeds.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "operators/laplacian.h"
#include "test_meshes.h"

namespace {

using namespace pr;

// CSR graph from an undirected weighted edge list.
EdgeGraph graph_from_edges(int n, const std::vector<std::tuple<int, int, double>>& edges) {
  std::vector<std::vector<std::pair<int, double>>> adjacency(static_cast<std::size_t>(n));
  for (const auto& [a, b, w] : edges) {
    adjacency[static_cast<std::size_t>(a)].emplace_back(b, w);
    adjacency[static_cast<std::size_t>(b)].emplace_back(a, w);
  }
  EdgeGraph graph;
  graph.offsets.push_back(0);
  for (const auto& list : adjacency) {
    for (const auto& [v, w] : list) {
      graph.neighbors.push_back(v);
      graph.lengths.push_back(w);
    }
    graph.offsets.push_back(static_cast<int>(graph.neighbors.size()));
  }
  return graph;
}

// An icosphere with radial noise: no exact symmetries, so distances have no ties.
TriMesh bumpy_sphere(int levels, std::uint64_t seed) {
  TriMesh mesh = test::icosphere(levels);
  Rng rng(seed);
  for (int v = 0; v < mesh.num_vertices(); ++v) mesh.V.row(v) *= 1.0 + 0.1 * rng.uniform(-1.0, 1.0);
  return mesh;
}

Vec euclidean_nearest_seed_distance(const TriMesh& mesh, const std::vector<int>& seeds) {
  Vec d = Vec::Constant(mesh.num_vertices(), std::numeric_limits<double>::infinity());
  for (const int s : seeds)
    for (int v = 0; v < mesh.num_vertices(); ++v)
      d(v) = std::min(d(v), (mesh.V.row(v) - mesh.V.row(s)).norm());
  return d;
}

SparseMatrix system_matrix(const SparseMatrix& L, const Vec& mass, double t, double epsilon, double sign) {
  SparseMatrix A = sign * t * L;
  for (Eigen::Index i = 0; i < mass.size(); ++i) A.coeffRef(i, i) += mass(i) + epsilon;
  return A;
}

}  // namespace

TEST_CASE("dijkstra_distances equals hand-computed distances on a small graph") {
  // 0 -1.0- 1 -2.0- 2 -1.0- 3, shortcut 0 -4.0- 2 (longer than the path through 1), 4 isolated.
  const EdgeGraph graph = graph_from_edges(5, {{0, 1, 1.0}, {1, 2, 2.0}, {0, 2, 4.0}, {2, 3, 1.0}});
  const Vec from0 = dijkstra_distances(graph, {0});
  CHECK(from0(0) == 0.0);
  CHECK(from0(1) == 1.0);
  CHECK(from0(2) == 3.0);
  CHECK(from0(3) == 4.0);
  CHECK(std::isinf(from0(4)));
  const Vec from03 = dijkstra_distances(graph, {0, 3});
  CHECK(from03(1) == 1.0);
  CHECK(from03(2) == 1.0);
  CHECK(from03(3) == 0.0);
  CHECK_THROWS_AS(dijkstra_distances(graph, {5}), InvalidInputError);
}

TEST_CASE("dijkstra on the edge graph of a grid follows axis and diagonal edges") {
  // grid() splits each square by the diagonal (i,j)-(i+1,j+1): the graph distance from the origin
  // is |i−j| + √2·min(i,j).
  const TriMesh mesh = test::grid(5, 4);
  const Vec d = dijkstra_distances(edge_graph(mesh), {0});
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 5; ++i)
      CHECK(d(j * 6 + i) ==
            doctest::Approx(std::abs(i - j) + std::sqrt(2.0) * std::min(i, j)).epsilon(1e-14));
}

TEST_CASE("farthest point seeds: distinct, farthest-first, max-min at every step") {
  const TriMesh mesh = bumpy_sphere(3, 5);
  const EdgeGraph graph = edge_graph(mesh);
  const int k = 24;
  for (const SeedMode mode :
       {SeedMode::euclidean_deterministic, SeedMode::geodesic_deterministic, SeedMode::euclidean_random}) {
    CAPTURE(to_string(mode));
    const std::vector<int> seeds = farthest_point_seeds(mesh, graph, k, mode);
    REQUIRE(seeds.size() == static_cast<std::size_t>(k));
    CHECK(std::set<int>(seeds.begin(), seeds.end()).size() == static_cast<std::size_t>(k));
    for (int i = 1; i < k; ++i) {
      const std::vector<int> earlier(seeds.begin(), seeds.begin() + i);
      const Vec nearest = mode == SeedMode::geodesic_deterministic
                              ? dijkstra_distances(graph, earlier)
                              : euclidean_nearest_seed_distance(mesh, earlier);
      CHECK(nearest(seeds[static_cast<std::size_t>(i)]) >= nearest.maxCoeff() - 1e-12);
    }
  }

  // First seeds: farthest from the vertex centroid; double-sweep endpoint; Rng draw.
  const std::vector<int> euclidean = farthest_point_seeds(mesh, graph, k, SeedMode::euclidean_deterministic);
  const Vec to_centroid = (mesh.V.rowwise() - mesh.V.colwise().mean()).rowwise().norm();
  CHECK(to_centroid(euclidean[0]) >= to_centroid.maxCoeff() - 1e-12);

  const std::vector<int> geodesic = farthest_point_seeds(mesh, graph, k, SeedMode::geodesic_deterministic);
  int lexicographic_smallest = 0;
  for (int v = 1; v < mesh.num_vertices(); ++v) {
    const auto a = mesh.V.row(v), b = mesh.V.row(lexicographic_smallest);
    if (std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end())) lexicographic_smallest = v;
  }
  Eigen::Index sweep_end = 0, diameter_end = 0;
  dijkstra_distances(graph, {lexicographic_smallest}).maxCoeff(&sweep_end);
  const Vec from_sweep_end = dijkstra_distances(graph, {static_cast<int>(sweep_end)});
  from_sweep_end.maxCoeff(&diameter_end);
  CHECK(geodesic[0] == diameter_end);

  const std::vector<int> random13 = farthest_point_seeds(mesh, graph, k, SeedMode::euclidean_random, 13);
  CHECK(random13[0] == static_cast<int>(Rng(13).below(static_cast<std::uint64_t>(mesh.num_vertices()))));
  CHECK(random13 != farthest_point_seeds(mesh, graph, k, SeedMode::euclidean_random, 14));

  CHECK_THROWS_AS(farthest_point_seeds(mesh, graph, 0, SeedMode::euclidean_deterministic), InvalidInputError);
  CHECK_THROWS_AS(
      farthest_point_seeds(mesh, graph, mesh.num_vertices() + 1, SeedMode::euclidean_deterministic),
      InvalidInputError);
}

TEST_CASE("deterministic seeds break exact ties lexicographically and ignore vertex numbering") {
  // A grid is full of exact ties: four corners are equally far from the centroid (2.5, 2.5).
  const TriMesh mesh = test::grid(5, 5);
  const EdgeGraph graph = edge_graph(mesh);
  const auto euclidean = farthest_point_seeds(mesh, graph, 12, SeedMode::euclidean_deterministic);
  CHECK(euclidean[0] == 0);  // corner (0, 0) is lexicographically smallest
  CHECK(mesh.V.row(euclidean[1]) == Eigen::RowVector3d(5, 5, 0));  // the opposite corner

  Rng rng(7);
  const std::vector<int> perm = random_permutation(mesh.num_vertices(), rng);
  const TriMesh shuffled = test::permuted_mesh(mesh, perm);
  const EdgeGraph shuffled_graph = edge_graph(shuffled);
  for (const SeedMode mode : {SeedMode::euclidean_deterministic, SeedMode::geodesic_deterministic}) {
    CAPTURE(to_string(mode));
    const auto original = farthest_point_seeds(mesh, graph, 12, mode);
    const auto relabelled = farthest_point_seeds(shuffled, shuffled_graph, 12, mode);
    for (std::size_t i = 0; i < original.size(); ++i)
      CHECK(perm[static_cast<std::size_t>(relabelled[i])] == original[i]);
  }
}

TEST_CASE("seeds on a real scanned mesh") {
  const TriMesh mesh = load_mesh(test::cgal_mesh("pig.off"));
  const EdgeGraph graph = edge_graph(mesh);
  const auto seeds = farthest_point_seeds(mesh, graph, 24, SeedMode::geodesic_deterministic);
  CHECK(std::set<int>(seeds.begin(), seeds.end()).size() == 24);
  // Geodesic FPS covers the surface: every vertex is within the 24th seed's max-min distance.
  const Vec nearest = dijkstra_distances(graph, seeds);
  const Vec before_last = dijkstra_distances(graph, std::vector<int>(seeds.begin(), seeds.end() - 1));
  CHECK(nearest.maxCoeff() <= before_last(seeds.back()) + 1e-12);
}

TEST_CASE("as_written heat system: small residual, nonnegative responses") {
  const TriMesh mesh = test::icosphere(3);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  HeatResponseOptions options;
  const HeatResponseSolver solver(L, mass, options);
  REQUIRE(solver.num_scales() == 4);
  const std::vector<int> seeds = {0, 17, 300, 641};
  for (int j = 0; j < solver.num_scales(); ++j) {
    CAPTURE(j);
    const Mat u = solver.raw_responses(j, seeds);
    REQUIRE(u.rows() == mesh.num_vertices());
    REQUIRE(u.cols() == 4);
    const SparseMatrix A =
        system_matrix(L, mass, options.scales[static_cast<std::size_t>(j)], options.epsilon, 1.0);
    Mat rhs = Mat::Zero(mesh.num_vertices(), 4);
    for (int i = 0; i < 4; ++i) rhs(seeds[static_cast<std::size_t>(i)], i) = 1.0;
    CHECK((A * u - rhs).norm() <= 1e-10 * rhs.norm());
    CHECK(raw_response_stats(u).negative_fraction < 0.01);
    // The response peaks at its seed (a point source of an M-matrix-like system).
    for (int i = 0; i < 4; ++i) {
      Eigen::Index peak = 0;
      u.col(i).maxCoeff(&peak);
      CHECK(peak == seeds[static_cast<std::size_t>(i)]);
    }
  }
  CHECK_THROWS_AS(solver.raw_responses(4, seeds), InvalidInputError);
  CHECK_THROWS_AS(solver.raw_responses(0, {mesh.num_vertices()}), InvalidInputError);
}

TEST_CASE("paper heat system on a unit-area sphere: indefinite, many negative responses") {
  // docs/conventions.md#sign-of-l: M − tL is indefinite once 1/t falls inside the spectrum of (L, M).
  TriMesh mesh = test::icosphere(3);
  center_and_normalize_area(mesh);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  HeatResponseOptions options;
  options.system = HeatSystem::paper;
  const HeatResponseSolver solver(L, mass, options);
  const std::vector<int> seeds =
      farthest_point_seeds(mesh, edge_graph(mesh), 8, SeedMode::euclidean_deterministic);
  double negative_fraction = 0;
  for (int j = 0; j < solver.num_scales(); ++j) {
    const Mat u = solver.raw_responses(j, seeds);
    const SparseMatrix A =
        system_matrix(L, mass, options.scales[static_cast<std::size_t>(j)], options.epsilon, -1.0);
    Mat rhs = Mat::Zero(mesh.num_vertices(), static_cast<Eigen::Index>(seeds.size()));
    for (std::size_t i = 0; i < seeds.size(); ++i) rhs(seeds[i], static_cast<Eigen::Index>(i)) = 1.0;
    CHECK((A * u - rhs).norm() <= 1e-8 * u.norm());
    negative_fraction += raw_response_stats(u).negative_fraction / solver.num_scales();
  }
  CHECK(negative_fraction > 0.1);
}

TEST_CASE("multistep responses: steps = 1 is Eq. 1, steps = 2 applies A⁻¹M once more") {
  const TriMesh mesh = test::icosphere(2);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  HeatResponseOptions one_step;
  one_step.scales = {0.05};
  HeatResponseOptions explicit_one = one_step;
  explicit_one.steps = 1;
  HeatResponseOptions two_steps = one_step;
  two_steps.steps = 2;
  const std::vector<int> seeds = {3, 50, 99};
  const Mat u1 = HeatResponseSolver(L, mass, one_step).raw_responses(0, seeds);
  CHECK((HeatResponseSolver(L, mass, explicit_one).raw_responses(0, seeds) - u1).norm() == 0.0);
  const Mat u2 = HeatResponseSolver(L, mass, two_steps).raw_responses(0, seeds);
  const SparseMatrix A = system_matrix(L, mass, 0.05, one_step.epsilon, 1.0);
  CHECK((A * u2 - mass.asDiagonal() * u1).norm() <= 1e-10 * (mass.asDiagonal() * u1).norm());
  CHECK((u2 - u1).norm() > 1e-3 * u1.norm());  // the second step does diffuse further

  HeatResponseOptions bad = one_step;
  bad.steps = 0;
  CHECK_THROWS_AS(HeatResponseSolver(L, mass, bad), InvalidInputError);
  bad = one_step;
  bad.scales = {-0.1};
  CHECK_THROWS_AS(HeatResponseSolver(L, mass, bad), InvalidInputError);
  CHECK_THROWS_AS(HeatResponseSolver(L, Vec::Ones(3), one_step), InvalidInputError);
}

// A CGAL demo mesh at unit area with its operators and 24 deterministic seeds: the set-up of the
// factorisation agreement tests.
struct ScannedHeatCase {
  SparseMatrix L;
  Vec mass;
  std::vector<int> seeds;
};
ScannedHeatCase scanned_heat_case(const char* file) {
  TriMesh mesh = read_mesh(test::cgal_mesh(file));
  center_and_normalize_area(mesh);
  return {cotan_stiffness(mesh), lumped_mass(mesh),
          farthest_point_seeds(mesh, edge_graph(mesh), 24, SeedMode::euclidean_deterministic)};
}

TEST_CASE("paper system: checked LDLT gives UMFPACK's responses to 1e-9 without a fallback") {
  for (const char* file : {"elephant.off", "homer.off"}) {
    CAPTURE(file);
    const auto [L, mass, seeds] = scanned_heat_case(file);
    HeatResponseOptions ldlt;
    ldlt.system = HeatSystem::paper;
    HeatResponseOptions lu = ldlt;
    lu.indefinite_factorization = FactorizationKind::umfpack_lu;
    const HeatSystems ldlt_systems(L, mass, ldlt);
    const HeatResponseSolver ldlt_solver(L, mass, ldlt), lu_solver(L, mass, lu);
    for (int j = 0; j < ldlt_systems.num_scales(); ++j) {
      CAPTURE(j);
      HeatSolveReport report, kept_report, lu_report;
      const Mat u = ldlt_systems.raw_responses(j, seeds, &report);
      const Mat kept = ldlt_solver.raw_responses(j, seeds, &kept_report);
      const Mat reference = lu_solver.raw_responses(j, seeds, &lu_report);
      CHECK(report.factorization == FactorizationKind::cholmod_ldlt);
      CHECK_FALSE(report.lu_fallback);
      CHECK(report.fallback_reason.empty());
      CHECK(report.backward_error < 1e-14);
      CHECK(report.smallest_pivot > ldlt.pivot_tolerance);
      CHECK(lu_report.factorization == FactorizationKind::umfpack_lu);
      CHECK(lu_report.smallest_pivot == -1.0);
      CHECK((kept - u).cwiseAbs().maxCoeff() == 0.0);  // kept factors = factor-per-call, bit for bit
      for (Eigen::Index c = 0; c < u.cols(); ++c)
        CHECK((u.col(c) - reference.col(c)).cwiseAbs().maxCoeff() <=
              1e-9 * reference.col(c).cwiseAbs().maxCoeff());
    }
  }
}

TEST_CASE("near-resonant paper system: the LDLT pivot check falls back to UMFPACK LU") {
  // t = 1/μ_k (1 + 1e-13) for an eigenvalue μ_k of L φ = μ (M + εI) φ: M + εI − tL is nearly
  // singular, so LDLᵀ's last pivot is near zero and the scale must be solved by LU.
  TriMesh mesh = test::icosphere(2);
  center_and_normalize_area(mesh);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  HeatResponseOptions options;
  options.system = HeatSystem::paper;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Mat> pencil(
      Mat(L), Mat((mass.array() + options.epsilon).matrix().asDiagonal()));
  const double mu = pencil.eigenvalues()(12);  // inside the spectrum the DGM scales reach
  options.scales = {0.05, (1.0 + 1e-13) / mu};
  HeatResponseOptions lu = options;
  lu.indefinite_factorization = FactorizationKind::umfpack_lu;
  const std::vector<int> seeds = {0, 40, 99, 150};
  const HeatSystems systems(L, mass, options), lu_systems(L, mass, lu);
  HeatSolveReport safe, resonant;
  systems.raw_responses(0, seeds, &safe);
  const Mat u = systems.raw_responses(1, seeds, &resonant);
  CHECK_FALSE(safe.lu_fallback);
  CHECK(safe.factorization == FactorizationKind::cholmod_ldlt);
  CHECK(resonant.lu_fallback);
  CHECK(resonant.factorization == FactorizationKind::umfpack_lu);
  CHECK(resonant.smallest_pivot <= options.pivot_tolerance);
  CHECK(resonant.fallback_reason.find("near-zero pivot") != std::string::npos);
  CHECK((u - lu_systems.raw_responses(1, seeds)).cwiseAbs().maxCoeff() == 0.0);  // LU's answer, bit for bit
  // The kept-factor solver takes the same decision.
  HeatSolveReport kept;
  HeatResponseSolver(L, mass, options).raw_responses(1, seeds, &kept);
  CHECK(kept.lu_fallback);
}

TEST_CASE("paper system with mumps_ldlt: UMFPACK's responses to 1e-9, a near-resonant scale falls back") {
  const auto [L, mass, seeds] = scanned_heat_case("elephant.off");
  HeatResponseOptions mumps;
  mumps.system = HeatSystem::paper;
  mumps.indefinite_factorization = FactorizationKind::mumps_ldlt;
  HeatResponseOptions lu = mumps;
  lu.indefinite_factorization = FactorizationKind::umfpack_lu;
  const HeatSystems systems(L, mass, mumps), lu_systems(L, mass, lu);
  const HeatResponseSolver kept_solver(L, mass, mumps);
  for (int j = 0; j < systems.num_scales(); ++j) {
    CAPTURE(j);
    HeatSolveReport report, kept_report;
    const Mat u = systems.raw_responses(j, seeds, &report);
    const Mat kept = kept_solver.raw_responses(j, seeds, &kept_report);
    const Mat reference = lu_systems.raw_responses(j, seeds);
    CHECK(report.factorization == FactorizationKind::mumps_ldlt);
    CHECK_FALSE(report.lu_fallback);
    CHECK(report.backward_error < 1e-14);
    CHECK(report.smallest_pivot == -1.0);  // MUMPS's 1x1/2x2 pivots are not exposed
    CHECK((kept - u).cwiseAbs().maxCoeff() == 0.0);
    for (Eigen::Index c = 0; c < u.cols(); ++c)
      CHECK((u.col(c) - reference.col(c)).cwiseAbs().maxCoeff() <=
            1e-9 * reference.col(c).cwiseAbs().maxCoeff());
  }
  // Near resonance (as the LDLT test above): MUMPS's null-pivot detection sends the scale to LU.
  TriMesh sphere = test::icosphere(2);
  center_and_normalize_area(sphere);
  const SparseMatrix Ls = cotan_stiffness(sphere);
  const Vec ms = lumped_mass(sphere);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Mat> pencil(
      Mat(Ls), Mat((ms.array() + mumps.epsilon).matrix().asDiagonal()));
  mumps.scales = {0.05, (1.0 + 1e-13) / pencil.eigenvalues()(12)};
  lu.scales = mumps.scales;
  const std::vector<int> sphere_seeds = {0, 40, 99, 150};
  HeatSolveReport safe, resonant;
  const HeatSystems sphere_systems(Ls, ms, mumps);
  sphere_systems.raw_responses(0, sphere_seeds, &safe);
  const Mat resonant_u = sphere_systems.raw_responses(1, sphere_seeds, &resonant);
  CHECK_FALSE(safe.lu_fallback);
  CHECK(safe.factorization == FactorizationKind::mumps_ldlt);
  CHECK(resonant.lu_fallback);
  CHECK(resonant.factorization == FactorizationKind::umfpack_lu);
  CHECK(resonant.fallback_reason.find("mumps_ldlt: ") == 0);
  CHECK(resonant.fallback_reason.find("near-zero pivot") != std::string::npos);
  CHECK((resonant_u - HeatSystems(Ls, ms, lu).raw_responses(1, sphere_seeds)).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("paper system size rule: mumps_ldlt from mumps_min_vertices vertices on, cholmod_ldlt below") {
  const auto [L, mass, seeds] = scanned_heat_case("elephant.off");
  const auto n = static_cast<int>(L.rows());
  HeatResponseOptions options;
  options.system = HeatSystem::paper;
  REQUIRE(options.mumps_min_vertices == kDefaultMumpsMinVertices);  // on by default, far above the mesh
  CHECK(heat_factorization(options, n) == FactorizationKind::cholmod_ldlt);
  CHECK(heat_factorization(options, kDefaultMumpsMinVertices - 1) == FactorizationKind::cholmod_ldlt);
  CHECK(heat_factorization(options, kDefaultMumpsMinVertices) == FactorizationKind::mumps_ldlt);
  const auto kind_used = [&](int threshold) {
    HeatResponseOptions o = options;
    o.mumps_min_vertices = threshold;
    HeatSolveReport report;
    HeatSystems(L, mass, o).raw_responses(0, seeds, &report);
    return report.factorization;
  };
  CHECK(kind_used(n) == FactorizationKind::mumps_ldlt);  // at the threshold
  CHECK(kind_used(n - 1) == FactorizationKind::mumps_ldlt);
  CHECK(kind_used(n + 1) == FactorizationKind::cholmod_ldlt);
  CHECK(kind_used(0) == FactorizationKind::cholmod_ldlt);  // the rule off
  // Only cholmod_ldlt is switched; the SPD system ignores the rule.
  HeatResponseOptions lu = options;
  lu.indefinite_factorization = FactorizationKind::umfpack_lu;
  lu.mumps_min_vertices = 1;
  CHECK(heat_factorization(lu, n) == FactorizationKind::umfpack_lu);
  HeatResponseOptions spd = options;
  spd.system = HeatSystem::as_written;
  spd.mumps_min_vertices = 1;
  CHECK(heat_factorization(spd, n) == FactorizationKind::cholmod_supernodal);
}

TEST_CASE("paper system: a block solve over the backward-error tolerance falls back to LU") {
  TriMesh mesh = test::icosphere(2);
  center_and_normalize_area(mesh);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  HeatResponseOptions strict;
  strict.system = HeatSystem::paper;
  strict.scales = {0.03};
  strict.steps = 2;
  strict.backward_error_tolerance = 1e-300;  // every LDLᵀ solve with any round-off fails the check
  HeatResponseOptions lu = strict;
  lu.indefinite_factorization = FactorizationKind::umfpack_lu;
  const std::vector<int> seeds = {3, 77};
  HeatSolveReport report;
  const Mat u = HeatSystems(L, mass, strict).raw_responses(0, seeds, &report);
  CHECK(report.lu_fallback);
  CHECK(report.factorization == FactorizationKind::umfpack_lu);
  CHECK(report.smallest_pivot > strict.pivot_tolerance);  // the pivots were fine: the solve check fired
  CHECK(report.fallback_reason.find("backward error") != std::string::npos);
  CHECK((u - HeatSystems(L, mass, lu).raw_responses(0, seeds)).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("HeatSystems assembles M ± tL + εI on one pattern, the same arithmetic as the sum") {
  const TriMesh mesh = test::icosphere(2);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  for (const HeatSystem system : {HeatSystem::as_written, HeatSystem::paper}) {
    HeatResponseOptions options;
    options.system = system;
    const HeatSystems systems(L, mass, options);
    const double sign = system == HeatSystem::as_written ? 1.0 : -1.0;
    for (int j = 0; j < systems.num_scales(); ++j) {
      const SparseMatrix A = systems.matrix(j);
      const SparseMatrix expected =
          system_matrix(L, mass, options.scales[static_cast<std::size_t>(j)], options.epsilon, sign);
      CHECK(A.nonZeros() == systems.matrix(0).nonZeros());
      CHECK(SparseMatrix(A - expected).cwiseAbs().sum() == 0.0);
    }
    CHECK_THROWS_AS(systems.matrix(4), InvalidInputError);
  }
}

TEST_CASE("quantile_linear matches numpy's default percentile") {
  CHECK(quantile_linear(Vec{{1.0, 2.0, 3.0, 4.0}}, 0.95) == doctest::Approx(3.85).epsilon(1e-15));
  CHECK(quantile_linear(Vec{{4.0, 1.0, 3.0, 2.0}}, 0.95) == doctest::Approx(3.85).epsilon(1e-15));
  CHECK(quantile_linear(Vec{{1.0, 2.0, 3.0, 4.0}}, 0.5) == 2.5);
  // np.percentile([3, 1, 4, 1, 5, 9, 2, 6], 95) = 7.95
  CHECK(quantile_linear(Vec{{3.0, 1.0, 4.0, 1.0, 5.0, 9.0, 2.0, 6.0}}, 0.95) ==
        doctest::Approx(7.95).epsilon(1e-15));
  CHECK(quantile_linear(Vec{{3.0, 1.0, 4.0}}, 0.0) == 1.0);
  CHECK(quantile_linear(Vec{{3.0, 1.0, 4.0}}, 1.0) == 4.0);
  CHECK(quantile_linear(Vec{{5.0}}, 0.95) == 5.0);
  CHECK_THROWS_AS(quantile_linear(Vec(), 0.5), InvalidInputError);
  CHECK_THROWS_AS(quantile_linear(Vec{{1.0}}, 1.5), InvalidInputError);
}

TEST_CASE("varadhan transform (Eq. 2): min 0, q95 1, decreasing in the response") {
  Rng rng(3);
  Mat u(200, 3);
  for (Eigen::Index i = 0; i < u.size(); ++i) u.data()[i] = std::exp(rng.uniform(-20.0, 0.0));
  for (int i = 0; i < 20; ++i) u(i, 1) = -rng.uniform();  // clipped negative entries
  const Mat original = u;
  varadhan_transform(u);
  for (Eigen::Index c = 0; c < u.cols(); ++c) {
    CAPTURE(c);
    CHECK(u.col(c).minCoeff() == 0.0);
    CHECK(quantile_linear(u.col(c), 0.95) == doctest::Approx(1.0).epsilon(1e-9));
    // Sorted by decreasing response, the transformed values never decrease.
    std::vector<Eigen::Index> order(static_cast<std::size_t>(u.rows()));
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](Eigen::Index a, Eigen::Index b) { return original(a, c) > original(b, c); });
    bool monotone = true;
    for (std::size_t i = 1; i < order.size(); ++i)
      monotone = monotone && u(order[i - 1], c) <= u(order[i], c);
    CHECK(monotone);
  }
  // The maximum response maps to 0 and every clipped (negative) entry to the same largest value.
  Eigen::Index peak = 0;
  original.col(1).maxCoeff(&peak);
  CHECK(u(peak, 1) == 0.0);
  CHECK(u(0, 1) == u.col(1).maxCoeff());
  CHECK(u(19, 1) == u(0, 1));
  // Hand value: u = [1, e^-1, e^-2, 0] → ψ − min ψ ≈ [0, 1, 2, 27.63], q95 by interpolation.
  Mat small{{1.0}, {std::exp(-1.0)}, {std::exp(-2.0)}, {0.0}};
  varadhan_transform(small);
  const double psi_clipped = -std::log(1e-12) + std::log(1.0 / (1.0 + 1e-12) + 1e-12);
  const double q95 = 2.0 + 0.85 * (psi_clipped - 2.0);
  CHECK(small(1, 0) == doctest::Approx(1.0 / q95).epsilon(1e-9));
  CHECK(small(2, 0) == doctest::Approx(2.0 / q95).epsilon(1e-9));
}

TEST_CASE(
    "varadhan transform: q95 on long columns (histogram selection) is the full selection's, bit for bit") {
  // Columns long enough for the binned selection, with ties at the 95th percentile and clipped entries
  // that do not fill the top 5 %; the reference is Eq. 2 written out with quantile_linear.
  Rng rng(11);
  const Eigen::Index n = 5001;
  Mat u(n, 4);
  for (Eigen::Index i = 0; i < u.size(); ++i) u.data()[i] = std::exp(rng.uniform(-25.0, 0.0));
  for (Eigen::Index i = 0; i < n; i += 3) u(i, 1) = 0.25;           // a third of the column tied
  for (Eigen::Index i = 0; i < 150; ++i) u(i, 2) = -rng.uniform();  // 3 % clipped
  for (Eigen::Index i = 0; i < n; ++i)
    u(i, 3) = 1.0 + 1e-9 * static_cast<double>(i % 7);  // 7 distinct values
  Mat expected = u;
  for (Eigen::Index c = 0; c < u.cols(); ++c) {
    const double denominator = u.col(c).maxCoeff() + 1e-12;
    for (Eigen::Index i = 0; i < n; ++i)
      expected(i, c) = u(i, c) > 0.0 ? -std::log(u(i, c) / denominator + 1e-12) : -std::log(0.0 + 1e-12);
    expected.col(c).array() -= expected.col(c).minCoeff();
    expected.col(c) /= quantile_linear(expected.col(c), 0.95) + 1e-12;
  }
  varadhan_transform(u);
  for (Eigen::Index c = 0; c < u.cols(); ++c) {
    CAPTURE(c);
    CHECK((u.col(c) - expected.col(c)).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("raw_response_stats and name conversions") {
  const Mat u{{1.0, -2.0}, {0.5, 3.0}, {-0.1, 0.0}};
  const RawResponseStats stats = raw_response_stats(u);
  CHECK(stats.negative_fraction == doctest::Approx(2.0 / 6.0));
  CHECK(stats.min == -2.0);
  CHECK(stats.max == 3.0);
  for (const HeatSystem s : {HeatSystem::as_written, HeatSystem::paper})
    CHECK(heat_system_from_string(to_string(s)) == s);
  for (const SeedMode m :
       {SeedMode::euclidean_deterministic, SeedMode::geodesic_deterministic, SeedMode::euclidean_random})
    CHECK(seed_mode_from_string(to_string(m)) == m);
  CHECK_THROWS_AS(heat_system_from_string("psd"), InvalidInputError);
  CHECK_THROWS_AS(seed_mode_from_string("random"), InvalidInputError);
}

// Distance-based seed fields: graph-geodesic (Dijkstra), heat-method (CGAL), and the log(1 + d/t)
// transform of the paper's "Seed-Conditioned Fields".
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "core/errors.h"
#include "fields/geodesic_fields.h"
#include "fields/heat_method.h"
#include "fields/heat_response.h"
#include "fields/seeds.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "operators/laplacian.h"
#include "test_meshes.h"

using namespace pr;

TEST_CASE("graph_geodesic_distances: one Dijkstra column per seed, exact on a grid") {
  const TriMesh mesh = test::grid(6, 5);
  const EdgeGraph graph = edge_graph(mesh);
  const std::vector<int> seeds = {0, 17, 41};
  const Mat D = graph_geodesic_distances(graph, seeds);
  REQUIRE(D.rows() == mesh.num_vertices());
  REQUIRE(D.cols() == 3);
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const Vec expected = dijkstra_distances(graph, {seeds[i]});
    CHECK((D.col(static_cast<Eigen::Index>(i)) - expected).cwiseAbs().maxCoeff() == 0.0);
  }
  // The grid's diagonals run (i, j)→(i+1, j+1), so from the corner (0, 0) the shortest path to
  // (i, j) is min(i, j) diagonals (√2) plus |i − j| unit edges.
  for (int j = 0; j <= 5; ++j) {
    for (int i = 0; i <= 6; ++i) {
      const double expected = std::sqrt(2.0) * std::min(i, j) + std::abs(i - j);
      CHECK(D(j * 7 + i, 0) == doctest::Approx(expected).epsilon(1e-12));
    }
  }
  CHECK_THROWS_AS(graph_geodesic_distances(graph, {mesh.num_vertices()}), InvalidInputError);
}

TEST_CASE("log_distance_field: min 0, q95 = 1, monotone in d, unreachable treated as farthest") {
  const TriMesh mesh = test::grid(9, 7);
  const EdgeGraph graph = edge_graph(mesh);
  Mat D = graph_geodesic_distances(graph, {0, 33});
  for (const double t : {0.01, 0.15, 3.0}) {
    CAPTURE(t);
    const Mat phi = log_distance_field(D, t);
    for (Eigen::Index c = 0; c < phi.cols(); ++c) {
      CHECK(phi.col(c).minCoeff() == 0.0);
      CHECK(quantile_linear(phi.col(c), 0.95) == doctest::Approx(1.0).epsilon(1e-9));
      // φ is a strictly increasing function of d within a column.
      std::vector<int> order(static_cast<std::size_t>(D.rows()));
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](int a, int b) { return D(a, c) < D(b, c); });
      for (std::size_t r = 1; r < order.size(); ++r) {
        const int lo = order[r - 1], hi = order[r];
        if (D(hi, c) > D(lo, c) + 1e-12) CHECK(phi(hi, c) > phi(lo, c));
      }
      // Before normalisation the field is log(1 + d/t) − log(1 + d_min/t): check one entry by hand.
      const Eigen::Index far = order.back();
      const Vec psi = (D.col(c).array() / t).log1p().matrix();
      CHECK(phi(far, c) * quantile_linear(psi.array() - psi.minCoeff(), 0.95) ==
            doctest::Approx(psi(far) - psi.minCoeff()).epsilon(1e-9));
    }
  }
  // An unreachable vertex takes the column's largest finite distance.
  Mat with_inf = D;
  const Eigen::Index far = [&] {
    Eigen::Index r = 0;
    D.col(0).maxCoeff(&r);
    return r;
  }();
  const Eigen::Index victim = far == 5 ? 6 : 5;
  with_inf(victim, 0) = std::numeric_limits<double>::infinity();
  Mat replaced = D;
  replaced(victim, 0) = D(far, 0);
  CHECK((log_distance_field(with_inf, 0.07) - log_distance_field(replaced, 0.07)).cwiseAbs().maxCoeff() ==
        0.0);
  CHECK_THROWS_AS(log_distance_field(D, 0.0), InvalidInputError);
  CHECK_THROWS_AS(log_distance_field(D, -1.0), InvalidInputError);
}

TEST_CASE("heat-method distances on the unit sphere match great-circle distances") {
  const TriMesh mesh = test::icosphere(4);  // 2562 vertices
  const EdgeGraph graph = edge_graph(mesh);
  const std::vector<int> sources = {0, 100, 2000};
  for (const HeatMethodMode mode : {HeatMethodMode::intrinsic_delaunay, HeatMethodMode::direct}) {
    CAPTURE(to_string(mode));
    HeatMethodSolver solver(mesh, mode);
    CHECK(solver.num_vertices() == mesh.num_vertices());
    const Mat D = solver.distances(sources);
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const int s = sources[i];
      CAPTURE(s);
      std::vector<bool> near(static_cast<std::size_t>(mesh.num_vertices()), false);
      near[static_cast<std::size_t>(s)] = true;
      for (int e = graph.offsets[static_cast<std::size_t>(s)];
           e < graph.offsets[static_cast<std::size_t>(s) + 1]; ++e)
        near[static_cast<std::size_t>(graph.neighbors[static_cast<std::size_t>(e)])] = true;
      double sum_relative = 0, max_relative = 0;
      int counted = 0;
      for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (near[static_cast<std::size_t>(v)]) continue;
        const double exact = std::acos(std::clamp(mesh.V.row(v).dot(mesh.V.row(s)), -1.0, 1.0));
        const double relative = std::abs(D(v, static_cast<Eigen::Index>(i)) - exact) / exact;
        sum_relative += relative;
        max_relative = std::max(max_relative, relative);
        ++counted;
      }
      const double mean_relative = sum_relative / counted;
      MESSAGE(to_string(mode) << " source " << s << ": mean rel. err. " << mean_relative << ", max "
                              << max_relative);
      CHECK(D(s, static_cast<Eigen::Index>(i)) == 0.0);
      CHECK(mean_relative < 0.02);  // measured ≈ 1.0%
      CHECK(max_relative < 0.15);   // measured ≤ 9.8%
    }
    // The solver is reused across sources: asking again for the first source gives the same column.
    CHECK((solver.distances(sources[0]) - D.col(0)).cwiseAbs().maxCoeff() <= 1e-12);
  }
}

TEST_CASE("HeatMethodSolver rejects unusable meshes") {
  TriMesh mesh = test::icosphere(1);
  TriMesh with_isolated = mesh;
  with_isolated.V.conservativeResize(mesh.V.rows() + 1, 3);
  with_isolated.V.row(mesh.V.rows()) << 5, 5, 5;
  CHECK_THROWS_AS(HeatMethodSolver{with_isolated}, InvalidInputError);
  TriMesh bad_index = mesh;
  bad_index.F(0, 0) = mesh.num_vertices();
  CHECK_THROWS_AS(HeatMethodSolver{bad_index}, InvalidInputError);
  HeatMethodSolver solver(mesh);
  CHECK_THROWS_AS(solver.distances(-1), InvalidInputError);
  CHECK(to_string(heat_method_mode_from_string("direct")) == "direct");
  CHECK_THROWS_AS(heat_method_mode_from_string("exact"), InvalidInputError);
}

TEST_CASE("heat-method distances on a real scanned mesh sit just below the edge-graph distances") {
  // Edge paths zig-zag, so the graph distance over-estimates the geodesic by a few percent on an
  // irregular mesh; the heat method should be close to, and on average below, it.
  TriMesh mesh = load_mesh(test::cgal_mesh("elk.off"));
  center_and_normalize_area(mesh);
  const EdgeGraph graph = edge_graph(mesh);
  const std::vector<int> sources = {0, 800};
  const Mat graph_d = graph_geodesic_distances(graph, sources);
  for (const HeatMethodMode mode : {HeatMethodMode::intrinsic_delaunay, HeatMethodMode::direct}) {
    CAPTURE(to_string(mode));
    HeatMethodSolver solver(mesh, mode);
    const Mat heat_d = solver.distances(sources);
    REQUIRE(heat_d.allFinite());
    for (Eigen::Index c = 0; c < heat_d.cols(); ++c) {
      const double ratio = heat_d.col(c).sum() / graph_d.col(c).sum();
      MESSAGE(to_string(mode) << " source " << sources[static_cast<std::size_t>(c)]
                              << ": sum(heat)/sum(graph) = " << ratio);
      CHECK(ratio > 0.85);
      CHECK(ratio < 1.0);
    }
  }
}

TEST_CASE("heat-method distances on a flat grid with a boundary approach Euclidean distances") {
  // A convex flat domain: the geodesic is the straight segment.
  const TriMesh mesh = test::grid(16, 12);
  const int source = 6 * 17 + 8;  // interior vertex (8, 6)
  HeatMethodSolver solver(mesh);
  const Vec d = solver.distances(source);
  double sum_relative = 0;
  int counted = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double exact = (mesh.V.row(v) - mesh.V.row(source)).norm();
    if (exact < 1.5) continue;  // the source's one-ring
    sum_relative += std::abs(d(v) - exact) / exact;
    ++counted;
  }
  MESSAGE("flat grid: mean rel. err. " << sum_relative / counted);
  CHECK(sum_relative / counted < 0.05);  // measured 3.3% (the grid's diagonals make it anisotropic)
}

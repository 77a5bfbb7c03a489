#include <doctest/doctest.h>

#include <cmath>

#include "core/errors.h"
#include "core/rng.h"
#include "descriptors/gmsd.h"
#include "operators/laplacian.h"
#include "test_meshes.h"

namespace {

// Path graph 0 — 1 — 2 with unit edge lengths.
pr::EdgeGraph path_graph() {
  pr::EdgeGraph g;
  g.offsets = {0, 1, 3, 4};
  g.neighbors = {1, 0, 2, 1};
  g.lengths = {1, 1, 1, 1};
  return g;
}

}  // namespace

TEST_CASE("gmsd of a constant signature: (c, 0, 0) temporally and no ring variation") {
  const pr::TriMesh mesh = pr::test::icosphere(1);
  const pr::EdgeGraph graph = pr::edge_graph(mesh);
  const pr::Vec mass = pr::lumped_mass(mesh);
  const pr::Mat signature = pr::Mat::Constant(mesh.num_vertices(), 24, 2.5);
  for (const bool use_log : {true, false}) {
    for (const auto weighting : {pr::GmsdRingWeighting::uniform, pr::GmsdRingWeighting::area}) {
      pr::GmsdOptions options;
      options.log_signature = use_log;
      options.ring_weighting = weighting;
      const pr::Mat g = pr::gmsd(signature, graph, mass, options);
      REQUIRE(g.cols() == 6);
      const double c = use_log ? std::log(2.5) : 2.5;
      CHECK((g.col(0).array() - c).abs().maxCoeff() < 1e-12);
      CHECK(g.col(1).cwiseAbs().maxCoeff() < 1e-24);
      CHECK(g.col(2).cwiseAbs().maxCoeff() == 0.0);
      CHECK((g.col(3).array() - c).abs().maxCoeff() < 1e-12);
      CHECK(g.col(4).cwiseAbs().maxCoeff() < 1e-24);
      CHECK(g.col(5).cwiseAbs().maxCoeff() < 1e-24);
    }
  }
}

TEST_CASE("gmsd matches hand-computed values on a 3-vertex path graph") {
  const pr::EdgeGraph graph = path_graph();
  pr::Mat s(3, 3);
  s << 1, 2, 3,  //
      0, 0, 3,   //
      2, 2, 2;
  const pr::Vec mass = (pr::Vec(3) << 1, 2, 1).finished();
  pr::GmsdOptions options;
  options.log_signature = false;
  const pr::Mat g = pr::gmsd(s, graph, mass, options);
  // μ = (2, 1, 2), σ² = (2/3, 2, 0); skewness of (0,0,3): m3 = 2, σ³ = 2^{3/2}.
  CHECK(g(0, 0) == doctest::Approx(2.0));
  CHECK(g(1, 0) == doctest::Approx(1.0));
  CHECK(g(0, 1) == doctest::Approx(2.0 / 3.0));
  CHECK(g(1, 1) == doctest::Approx(2.0));
  CHECK(g(2, 1) == doctest::Approx(0.0));
  CHECK(g(0, 2) == doctest::Approx(0.0));
  CHECK(g(1, 2) == doctest::Approx(2.0 / std::pow(2.0, 1.5)));
  CHECK(g(2, 2) == 0.0);
  // Closed stars, uniform: N(0) = {0,1}, N(1) = {1,0,2}.
  CHECK(g(0, 3) == doctest::Approx(1.5));
  CHECK(g(0, 4) == doctest::Approx(0.25));
  CHECK(g(0, 5) == doctest::Approx(4.0 / 3.0));
  CHECK(g(1, 3) == doctest::Approx(5.0 / 3.0));
  CHECK(g(1, 4) == doctest::Approx(2.0 / 9.0));
  CHECK(g(1, 5) == doctest::Approx(8.0 / 9.0));

  // Open rings, area weighted: N(1) = {0, 2} with masses 1, 1; N(0) = {1}.
  options.include_center = false;
  options.ring_weighting = pr::GmsdRingWeighting::area;
  const pr::Mat open = pr::gmsd(s, graph, mass, options);
  CHECK(open(1, 3) == doctest::Approx(2.0));
  CHECK(open(1, 4) == doctest::Approx(0.0));
  CHECK(open(1, 5) == doctest::Approx(1.0 / 3.0));
  CHECK(open(0, 3) == doctest::Approx(1.0));
  CHECK(open(0, 5) == doctest::Approx(2.0));
  // Area weights matter when the ring masses differ: closed star of 0 = {0 (m=1), 1 (m=2)}.
  options.include_center = true;
  const pr::Mat closed_area = pr::gmsd(s, graph, mass, options);
  CHECK(closed_area(0, 3) == doctest::Approx((2.0 * 1 + 1.0 * 2) / 3.0));

  // Trapezoidal weights in t = (1, 2, 4): w ∝ (0.5, 1.5, 1).
  options = {};
  options.log_signature = false;
  options.uniform_in_log_scale = false;
  options.scales = (pr::Vec(3) << 1, 2, 4).finished();
  const pr::Mat trapezoid = pr::gmsd(s, graph, mass, options);
  CHECK(trapezoid(0, 0) == doctest::Approx((0.5 * 1 + 1.5 * 2 + 1.0 * 3) / 3.0));
  options.scales = (pr::Vec(3) << 1, 4, 2).finished();
  CHECK_THROWS_AS(pr::gmsd(s, graph, mass, options), pr::InvalidInputError);
}

TEST_CASE("gmsd log mode: a global factor shifts only the means") {
  const pr::TriMesh mesh = pr::test::icosphere(1);
  const pr::EdgeGraph graph = pr::edge_graph(mesh);
  const pr::Vec mass = pr::lumped_mass(mesh);
  pr::Rng rng(5);
  pr::Mat s(mesh.num_vertices(), 10);
  for (Eigen::Index i = 0; i < s.size(); ++i) s.data()[i] = std::exp(rng.normal());
  const pr::Mat a = pr::gmsd(s, graph, mass);
  const pr::Mat b = pr::gmsd(7.0 * s, graph, mass);
  CHECK(((b.col(0) - a.col(0)).array() - std::log(7.0)).abs().maxCoeff() < 1e-12);
  CHECK(((b.col(3) - a.col(3)).array() - std::log(7.0)).abs().maxCoeff() < 1e-12);
  for (const int c : {1, 2, 4, 5}) CHECK((b.col(c) - a.col(c)).cwiseAbs().maxCoeff() < 1e-10);
  // Law of total variance: the pooled ring variance of vertex 0 equals column 4 + column 5.
  const pr::Mat logs = s.array().log().matrix();
  std::vector<int> ring = {0};
  for (int e = graph.offsets[0]; e < graph.offsets[1]; ++e)
    ring.push_back(graph.neighbors[static_cast<std::size_t>(e)]);
  double sum = 0, sum2 = 0;
  for (const int y : ring) {
    sum += logs.row(y).sum();
    sum2 += logs.row(y).squaredNorm();
  }
  const double count = static_cast<double>(ring.size() * 10);
  const double pooled_variance = sum2 / count - (sum / count) * (sum / count);
  CHECK(a(0, 4) + a(0, 5) == doctest::Approx(pooled_variance).epsilon(1e-9));
}

TEST_CASE("gmsd is equivariant under vertex permutation") {
  const pr::TriMesh mesh = pr::test::icosphere(2);
  const int n = mesh.num_vertices();
  pr::Rng rng(11);
  const std::vector<int> perm = pr::random_permutation(n, rng);  // new index of old vertex v is perm[v]
  pr::TriMesh permuted = mesh;
  for (int v = 0; v < n; ++v) permuted.V.row(perm[static_cast<std::size_t>(v)]) = mesh.V.row(v);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) permuted.F(f, c) = perm[static_cast<std::size_t>(mesh.F(f, c))];
  pr::Mat s(n, 8);
  for (Eigen::Index i = 0; i < s.size(); ++i) s.data()[i] = rng.uniform(0.1, 3.0);
  pr::Mat s_permuted(n, 8);
  for (int v = 0; v < n; ++v) s_permuted.row(perm[static_cast<std::size_t>(v)]) = s.row(v);
  pr::GmsdOptions options;
  options.ring_weighting = pr::GmsdRingWeighting::area;
  const pr::Mat a = pr::gmsd(s, pr::edge_graph(mesh), pr::lumped_mass(mesh), options);
  const pr::Mat b = pr::gmsd(s_permuted, pr::edge_graph(permuted), pr::lumped_mass(permuted), options);
  double worst = 0;
  for (int v = 0; v < n; ++v)
    worst = std::max(worst, (a.row(v) - b.row(perm[static_cast<std::size_t>(v)])).cwiseAbs().maxCoeff());
  CHECK(worst < 1e-12);
  // And the ring terms really use the neighbours: they differ from the centre's own values.
  CHECK((a.col(3) - a.col(0)).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("gmsd rejects mismatched inputs") {
  const pr::EdgeGraph graph = path_graph();
  const pr::Vec mass = pr::Vec::Ones(3);
  CHECK_THROWS_AS(pr::gmsd(pr::Mat::Ones(4, 3), graph, mass), pr::InvalidInputError);
  CHECK_THROWS_AS(pr::gmsd(pr::Mat::Ones(3, 0), graph, mass), pr::InvalidInputError);
  pr::Mat bad = pr::Mat::Ones(3, 3);
  bad(1, 1) = std::nan("");
  CHECK_THROWS_AS(pr::gmsd(bad, graph, mass), pr::NumericalError);
}

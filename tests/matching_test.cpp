// Functional maps, ZoomOut and correspondence evaluation (paper "Descriptor–Solver Compatibility",
// tab:pyfm-correspondence / tab:pyfm-bandwidth; docs/methods.md#functional-maps).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/log.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "descriptors/spectral.h"
#include "matching/evaluation.h"
#include "matching/functional_map.h"
#include "matching/zoomout.h"
#include "operators/laplacian.h"
#include "operators/spectrum.h"
#include "retrieval/nearest.h"
#include "test_meshes.h"

namespace {

using namespace pr;

// Icosphere with two smooth bumps in unrelated directions and an anisotropic stretch: no isometric
// self-symmetry, so a descriptor-driven functional map has a unique answer.
TriMesh asymmetric_blob(int levels) {
  TriMesh mesh = test::icosphere(levels);
  const Eigen::RowVector3d a = Eigen::RowVector3d(0.6, 0.7, 0.3).normalized();
  const Eigen::RowVector3d b = Eigen::RowVector3d(-0.5, 0.2, -0.8).normalized();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::RowVector3d p = mesh.V.row(v);
    const double bump =
        1.0 + 0.35 * std::exp(-(p - a).squaredNorm() / 0.25) + 0.2 * std::exp(-(p - b).squaredNorm() / 0.15);
    mesh.V.row(v) = (p * bump).cwiseProduct(Eigen::RowVector3d(1.0, 1.3, 0.8));
  }
  return mesh;
}

struct Shape {
  TriMesh mesh;
  Vec mass;
  Spectrum spectrum;
};

Shape make_shape(TriMesh mesh, int k) {
  Shape shape;
  shape.mass = lumped_mass(mesh);
  SpectrumOptions options;
  options.count = k;
  shape.spectrum = compute_spectrum(cotan_stiffness(mesh), shape.mass, options);
  shape.mesh = std::move(mesh);
  return shape;
}

std::vector<int> shuffled(int n, std::uint64_t seed) {
  Rng rng(seed);
  return random_permutation(n, rng);
}

double fraction_equal(const std::vector<int>& a, const std::vector<int>& b) {
  REQUIRE(a.size() == b.size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a[i] == b[i] ? 1 : 0;
  return static_cast<double>(same) / static_cast<double>(a.size());
}

// Linear 1-to-4 subdivision (same surface, more vertices): old vertices keep their indices, each
// edge midpoint is appended; `parent` gives, for every new vertex, an endpoint of its edge (itself
// for old vertices) — the ground truth of a map from the fine mesh back to the coarse one.
TriMesh subdivide_linear(const TriMesh& mesh, std::vector<int>& parent) {
  std::vector<Eigen::RowVector3d> verts;
  for (int v = 0; v < mesh.num_vertices(); ++v) verts.push_back(mesh.V.row(v));
  parent.resize(static_cast<std::size_t>(mesh.num_vertices()));
  std::iota(parent.begin(), parent.end(), 0);
  std::map<std::pair<int, int>, int> midpoint;
  auto mid = [&](int a, int b) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    auto it = midpoint.find(key);
    if (it != midpoint.end()) return it->second;
    verts.push_back(0.5 * (mesh.V.row(a) + mesh.V.row(b)));
    parent.push_back(key.first);
    const int id = static_cast<int>(verts.size()) - 1;
    midpoint.emplace(key, id);
    return id;
  };
  TriMesh out;
  out.F.resize(4 * mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int i = mesh.F(f, 0), j = mesh.F(f, 1), k = mesh.F(f, 2);
    const int a = mid(i, j), b = mid(j, k), c = mid(k, i);
    out.F.row(4 * f) << i, a, c;
    out.F.row(4 * f + 1) << j, b, a;
    out.F.row(4 * f + 2) << k, c, b;
    out.F.row(4 * f + 3) << a, b, c;
  }
  out.V.resize(static_cast<Eigen::Index>(verts.size()), 3);
  for (std::size_t v = 0; v < verts.size(); ++v) out.V.row(static_cast<Eigen::Index>(v)) = verts[v];
  return out;
}

Mat naive_nearest_check(const Mat& queries, const Mat& points, std::vector<int>& nearest) {
  nearest.assign(static_cast<std::size_t>(queries.rows()), 0);
  Mat best(queries.rows(), 1);
  for (Eigen::Index q = 0; q < queries.rows(); ++q) {
    double d_best = std::numeric_limits<double>::infinity();
    for (Eigen::Index p = 0; p < points.rows(); ++p) {
      const double d = (queries.row(q) - points.row(p)).squaredNorm();
      if (d < d_best) {
        d_best = d;
        nearest[static_cast<std::size_t>(q)] = static_cast<int>(p);
      }
    }
    best(q, 0) = d_best;
  }
  return best;
}

}  // namespace

TEST_CASE("functional map energy: analytic gradient matches central finite differences") {
  const Shape source = make_shape(asymmetric_blob(2), 12);
  TriMesh stretched = asymmetric_blob(2);
  stretched.V.col(0) *= 1.15;
  const Shape target = make_shape(test::permuted_mesh(stretched, shuffled(stretched.num_vertices(), 3)), 12);
  HksOptions hks_options;
  hks_options.num_times = 6;
  const Mat desc_s = hks(source.spectrum, hks_options), desc_t = hks(target.spectrum, hks_options);

  FunctionalMapOptions options;
  options.k_source = 9;  // rectangular C (k_t × k_s = 7 × 9): a transposed gradient fails on shape
  options.k_target = 7;
  options.w_descriptor = 0.7;
  options.w_laplacian = 0.3;  // large enough that the term matters in the comparison
  options.w_dcomm = 1.3;
  const FunctionalMapEnergy energy(source.spectrum, source.mass, desc_s, target.spectrum, target.mass, desc_t,
                                   options);
  REQUIRE(energy.k_target() == 7);
  REQUIRE(energy.k_source() == 9);
  REQUIRE(energy.num_descriptors() == 6);

  Rng rng(11);
  Mat C(7, 9);
  for (Eigen::Index i = 0; i < C.size(); ++i) C.data()[i] = rng.uniform(-1.0, 1.0);
  Mat gradient;
  const double e0 = energy.evaluate(C, &gradient);
  CHECK(e0 > 0.0);
  CHECK(energy.evaluate(C) == doctest::Approx(e0));
  REQUIRE(gradient.rows() == 7);
  REQUIRE(gradient.cols() == 9);
  const double h = 1e-6;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < C.size(); ++i) {
    Mat plus = C, minus = C;
    plus.data()[i] += h;
    minus.data()[i] -= h;
    const double numeric = (energy.evaluate(plus) - energy.evaluate(minus)) / (2.0 * h);
    worst = std::max(worst, std::abs(numeric - gradient.data()[i]));
  }
  CHECK(worst < 1e-6 * std::max(1.0, gradient.cwiseAbs().maxCoeff()));

  // Each term on its own too (a wrong term could be hidden by a dominant one).
  for (int term = 0; term < 3; ++term) {
    FunctionalMapOptions single = options;
    single.w_descriptor = term == 0 ? 1.0 : 0.0;
    single.w_laplacian = term == 1 ? 1.0 : 0.0;
    single.w_dcomm = term == 2 ? 1.0 : 0.0;
    const FunctionalMapEnergy e(source.spectrum, source.mass, desc_s, target.spectrum, target.mass, desc_t,
                                single);
    Mat g;
    e.evaluate(C, &g);
    REQUIRE(g.norm() > 0.0);
    double err = 0.0;
    for (Eigen::Index i = 0; i < C.size(); ++i) {
      Mat plus = C, minus = C;
      plus.data()[i] += h;
      minus.data()[i] -= h;
      err = std::max(err, std::abs((e.evaluate(plus) - e.evaluate(minus)) / (2.0 * h) - g.data()[i]));
    }
    CHECK_MESSAGE(err < 1e-6 * std::max(1.0, g.cwiseAbs().maxCoeff()), "term ", term);
  }

  // The Laplacian term uses pyFM's normalisation: Σ_ij W_ij = 1, so E_lap(all-ones C) = ½.
  FunctionalMapOptions lap_only = options;
  lap_only.w_descriptor = 0.0;
  lap_only.w_dcomm = 0.0;
  lap_only.w_laplacian = 1.0;
  const FunctionalMapEnergy lap(source.spectrum, source.mass, desc_s, target.spectrum, target.mass, desc_t,
                                lap_only);
  CHECK(lap.evaluate(Mat::Ones(7, 9)) == doctest::Approx(0.5));

  FunctionalMapOptions orient = options;
  orient.w_orient = 1.0;
  CHECK_THROWS_AS(
      FunctionalMapEnergy(source.spectrum, source.mass, desc_s, target.spectrum, target.mass, desc_t, orient),
      InvalidInputError);
  CHECK_THROWS_AS(FunctionalMapEnergy(source.spectrum, source.mass, desc_s, target.spectrum, target.mass,
                                      desc_t.leftCols(5), options),
                  InvalidInputError);
}

TEST_CASE("fmap_from_point_map: identity and permutation maps give the identity functional map") {
  const Shape shape = make_shape(asymmetric_blob(3), 20);
  const int n = shape.mesh.num_vertices();
  std::vector<int> identity(static_cast<std::size_t>(n));
  std::iota(identity.begin(), identity.end(), 0);
  const Mat C = fmap_from_point_map(identity, shape.spectrum, shape.spectrum, shape.mass, 20, 20);
  CHECK((C - Mat::Identity(20, 20)).cwiseAbs().maxCoeff() < 1e-8);
  const Mat R = fmap_from_point_map(identity, shape.spectrum, shape.spectrum, shape.mass, 12, 8);
  REQUIRE(R.rows() == 8);  // k_target × k_source
  REQUIRE(R.cols() == 12);
  CHECK((R - Mat::Identity(8, 12)).cwiseAbs().maxCoeff() < 1e-8);
  // And the point map of the identity functional map is the identity point map.
  CHECK(point_map_from_fmap(Mat::Identity(20, 20), shape.spectrum, shape.spectrum) == identity);

  // A permuted copy: ground truth p2p[t] = perm[t] (new vertex t is old vertex perm[t]).
  const std::vector<int> perm = shuffled(n, 5);
  const Shape permuted = make_shape(test::permuted_mesh(shape.mesh, perm), 20);
  const Mat P = fmap_from_point_map(perm, shape.spectrum, permuted.spectrum, permuted.mass, 20, 20);
  CHECK((P - Mat::Identity(20, 20)).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(point_map_from_fmap(P, shape.spectrum, permuted.spectrum) == perm);

  CHECK_THROWS_AS(fmap_from_point_map(identity, shape.spectrum, shape.spectrum, shape.mass, 21, 20),
                  InvalidInputError);
  std::vector<int> bad = identity;
  bad[3] = n;
  CHECK_THROWS_AS(fmap_from_point_map(bad, shape.spectrum, shape.spectrum, shape.mass, 10, 10),
                  InvalidInputError);
}

TEST_CASE("direction conventions on shapes with different vertex counts") {
  // Source: 642 vertices. Target: the same surface subdivided (2562 vertices) and renumbered.
  const Shape source = make_shape(asymmetric_blob(3), 30);
  std::vector<int> parent;
  const TriMesh fine = subdivide_linear(source.mesh, parent);
  const std::vector<int> perm = shuffled(fine.num_vertices(), 7);
  const Shape target = make_shape(test::permuted_mesh(fine, perm), 30);
  const int ns = source.mesh.num_vertices(), nt = target.mesh.num_vertices();
  REQUIRE(ns == 642);
  REQUIRE(nt == 2562);
  std::vector<int> ground_truth(static_cast<std::size_t>(nt));  // target vertex → source vertex
  for (int t = 0; t < nt; ++t)
    ground_truth[static_cast<std::size_t>(t)] =
        parent[static_cast<std::size_t>(perm[static_cast<std::size_t>(t)])];

  // C maps source coefficients to target coefficients: C·(Φ_sᵀ M_s f) ≈ Φ_tᵀ M_t (f ∘ p2p) for a
  // smooth source function f (the y coordinate).
  const Mat C = fmap_from_point_map(ground_truth, source.spectrum, target.spectrum, target.mass, 20, 15);
  REQUIRE(C.rows() == 15);
  REQUIRE(C.cols() == 20);
  const Vec f = source.mesh.V.col(1);
  Vec f_on_target(nt);
  for (int t = 0; t < nt; ++t) f_on_target(t) = f(ground_truth[static_cast<std::size_t>(t)]);
  const Vec transferred =
      C * (source.spectrum.vectors.leftCols(20).transpose() * source.mass.cwiseProduct(f));
  const Vec expected =
      target.spectrum.vectors.leftCols(15).transpose() * target.mass.cwiseProduct(f_on_target);
  CHECK((transferred - expected).norm() < 0.05 * expected.norm());

  // Point maps are indexed by target vertex and hold source vertices.
  const std::vector<int> recovered = point_map_from_fmap(C, source.spectrum, target.spectrum);
  REQUIRE(static_cast<int>(recovered.size()) == nt);
  CHECK(*std::max_element(recovered.begin(), recovered.end()) < ns);
  CHECK(*std::min_element(recovered.begin(), recovered.end()) >= 0);
  const GeodesicErrorEvaluator evaluator(source.mesh, ground_truth);
  const GeodesicErrorResult gt_error = evaluator.evaluate(recovered);
  CHECK(gt_error.mean_error < 0.05);
  CHECK(gt_error.hit_rate > 0.95);

  // The fitted map with descriptors on both shapes: same direction and sizes.
  const Mat desc_s = hks(source.spectrum), desc_t = hks(target.spectrum);
  FunctionalMapOptions options;
  options.k_source = 20;
  options.k_target = 15;
  const Mat fitted =
      fit_functional_map(source.spectrum, source.mass, desc_s, target.spectrum, target.mass, desc_t, options);
  REQUIRE(fitted.rows() == 15);
  REQUIRE(fitted.cols() == 20);
  const std::vector<int> fitted_map = point_map_from_fmap(fitted, source.spectrum, target.spectrum);
  REQUIRE(static_cast<int>(fitted_map.size()) == nt);
  CHECK(*std::max_element(fitted_map.begin(), fitted_map.end()) < ns);
  // Accuracy on a square basis (a rectangular fit is harder: B's extra modes have no source
  // counterpart); HKS on a subdivided copy still determines the map.
  options.k_target = 20;
  const Mat square =
      fit_functional_map(source.spectrum, source.mass, desc_s, target.spectrum, target.mass, desc_t, options);
  const GeodesicErrorResult fitted_error =
      evaluator.evaluate(point_map_from_fmap(square, source.spectrum, target.spectrum));
  CHECK(fitted_error.mean_error < 0.05);
  CHECK(fitted_error.hit_rate > 0.9);

  // Source-indexed maps are rejected rather than silently misread.
  std::vector<int> wrong_direction(static_cast<std::size_t>(ns), 0);
  CHECK_THROWS_AS(fmap_from_point_map(wrong_direction, source.spectrum, target.spectrum, target.mass, 10, 10),
                  InvalidInputError);
  CHECK_THROWS_AS(evaluator.evaluate(wrong_direction), InvalidInputError);
  CHECK_THROWS_AS(point_map_from_fmap(Mat::Identity(31, 20), source.spectrum, target.spectrum),
                  InvalidInputError);
}

TEST_CASE("fit_functional_map + point map recovers a permutation of an asymmetric shape") {
  const Shape source = make_shape(asymmetric_blob(3), 30);
  const std::vector<int> perm = shuffled(source.mesh.num_vertices(), 17);
  const Shape target = make_shape(test::permuted_mesh(source.mesh, perm), 30);
  const Mat desc_s = hks(source.spectrum), desc_t = hks(target.spectrum);

  FunctionalMapOptions options;
  options.k_source = 20;
  options.k_target = 20;
  FunctionalMapFitSummary summary;
  const Mat C = fit_functional_map(source.spectrum, source.mass, desc_s, target.spectrum, target.mass, desc_t,
                                   options, &summary);
  MESSAGE("fit: ", summary.iterations, " iterations, energy ", summary.initial_energy, " → ",
          summary.final_energy, ": ", summary.message);
  CHECK(summary.converged);
  CHECK(summary.iterations > 0);
  CHECK(summary.final_energy < summary.initial_energy);
  // At the optimum the free columns' gradient vanishes (to the pgtol-like tolerance).
  Mat gradient;
  FunctionalMapEnergy(source.spectrum, source.mass, desc_s, target.spectrum, target.mass, desc_t, options)
      .evaluate(C, &gradient);
  CHECK(gradient.rightCols(19).cwiseAbs().maxCoeff() < 1e-4);
  REQUIRE(C.rows() == 20);
  REQUIRE(C.cols() == 20);
  CHECK(C(0, 0) == doctest::Approx(1.0));  // equal areas, same sign of φ₀: the fixed first column
  CHECK(C.col(0).tail(19).cwiseAbs().maxCoeff() == 0.0);
  // The ground truth is C = I here (identical spectra): the fit should land close to it.
  CHECK((C - Mat::Identity(20, 20)).norm() < 0.5 * std::sqrt(20.0));
  const std::vector<int> p2p = point_map_from_fmap(C, source.spectrum, target.spectrum);
  CHECK(fraction_equal(p2p, perm) > 0.8);

  // Identity initialisation reaches the same answer on this easy problem.
  FunctionalMapOptions identity_init = options;
  identity_init.init = FunctionalMapInit::identity;
  const Mat C_id = fit_functional_map(source.spectrum, source.mass, desc_s, target.spectrum, target.mass,
                                      desc_t, identity_init);
  CHECK(fraction_equal(point_map_from_fmap(C_id, source.spectrum, target.spectrum), perm) > 0.8);

  // Deterministic: same inputs, same bits, whatever the thread count.
  set_thread_count(1);
  const Mat C_serial =
      fit_functional_map(source.spectrum, source.mass, desc_s, target.spectrum, target.mass, desc_t, options);
  set_thread_count(0);
  CHECK((C_serial - C).cwiseAbs().maxCoeff() == 0.0);

  // Descriptor subsampling keeps columns 0, 3, 6, ... (24 HKS times → 8 descriptors).
  FunctionalMapOptions sub = options;
  sub.descriptor_subsample = 3;
  const FunctionalMapEnergy e(source.spectrum, source.mass, desc_s, target.spectrum, target.mass, desc_t,
                              sub);
  CHECK(e.num_descriptors() == 8);
}

TEST_CASE("ZoomOut reaches k_final and does not increase the geodesic error of its initial map") {
  const Shape source = make_shape(asymmetric_blob(3), 45);
  TriMesh deformed = asymmetric_blob(3);
  deformed.V.col(0) *= 1.1;  // mildly non-isometric
  deformed.V.col(2) *= 0.95;
  const std::vector<int> perm = shuffled(deformed.num_vertices(), 23);
  const Shape target = make_shape(test::permuted_mesh(deformed, perm), 45);
  const Mat desc_s = hks(source.spectrum), desc_t = hks(target.spectrum);

  FunctionalMapOptions options;
  options.k_source = 10;
  options.k_target = 10;
  const Mat C =
      fit_functional_map(source.spectrum, source.mass, desc_s, target.spectrum, target.mass, desc_t, options);
  const std::vector<int> initial = point_map_from_fmap(C, source.spectrum, target.spectrum);

  ZoomOutOptions zo;
  zo.k_final = 40;
  const ZoomOutResult refined = zoomout(C, source.spectrum, target.spectrum, target.mass, zo);
  CHECK(refined.C.rows() == 40);
  CHECK(refined.C.cols() == 40);
  CHECK(refined.iterations == 30);
  CHECK(refined.point_map == point_map_from_fmap(refined.C, source.spectrum, target.spectrum));

  const GeodesicErrorEvaluator evaluator(source.mesh, perm);
  const GeodesicErrorResult before = evaluator.evaluate(initial);
  const GeodesicErrorResult after = evaluator.evaluate(refined.point_map);
  MESSAGE("fit k=10: err ", before.mean_error, " hit ", before.hit_rate, "; ZoomOut 10→40: err ",
          after.mean_error, " hit ", after.hit_rate);
  CHECK(after.mean_error <= before.mean_error);
  CHECK(after.hit_rate >= before.hit_rate);
  CHECK(after.mean_error < 0.05);

  // Steps larger than the remaining range are clamped: 10 → 15 → 20 → 23.
  ZoomOutOptions coarse;
  coarse.k_final = 23;
  coarse.step = 5;
  std::vector<std::pair<int, int>> reported;  // the progress callback: (done, total) per iteration
  coarse.on_iteration = [&](int done, int total) { reported.emplace_back(done, total); };
  const ZoomOutResult clamped = zoomout(C, source.spectrum, target.spectrum, target.mass, coarse);
  CHECK(clamped.iterations == 3);
  CHECK(reported == std::vector<std::pair<int, int>>{{1, 3}, {2, 3}, {3, 3}});
  CHECK(clamped.C.rows() == 23);
  // k_init takes the top-left block of a larger initial map.
  ZoomOutOptions from_block;
  from_block.k_init = 6;
  from_block.k_final = 8;
  CHECK(zoomout(C, source.spectrum, target.spectrum, target.mass, from_block).iterations == 2);

  ZoomOutOptions too_far;
  too_far.k_final = 46;
  CHECK_THROWS_AS(zoomout(C, source.spectrum, target.spectrum, target.mass, too_far), InvalidInputError);
  ZoomOutOptions too_small;
  too_small.k_final = 9;
  CHECK_THROWS_AS(zoomout(C, source.spectrum, target.spectrum, target.mass, too_small), InvalidInputError);
}

TEST_CASE("geodesic_error: zero for the exact map, positive for a shifted one, √area normalisation") {
  const TriMesh sphere = test::icosphere(3);  // unit sphere: area ≈ 4π, diameter ≈ π
  const int n = sphere.num_vertices();
  std::vector<int> identity(static_cast<std::size_t>(n));
  std::iota(identity.begin(), identity.end(), 0);
  GeodesicErrorOptions options;
  options.max_samples = 100;
  const GeodesicErrorEvaluator evaluator(sphere, identity, options);
  const GeodesicErrorResult exact = evaluator.evaluate(identity);
  CHECK(exact.mean_error == 0.0);
  CHECK(exact.hit_rate == 1.0);
  CHECK(exact.evaluated_targets.size() == 100);
  CHECK(std::is_sorted(exact.evaluated_targets.begin(), exact.evaluated_targets.end()));
  CHECK(exact.diameter == doctest::Approx(M_PI).epsilon(0.05));
  CHECK(exact.sqrt_area == doctest::Approx(std::sqrt(4.0 * M_PI)).epsilon(0.02));

  // Antipodal map: every error ≈ π, so the mean is π/√(4π) and no point is within 10% of the diameter.
  std::vector<int> antipode(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) {
    Eigen::Index best = 0;
    (sphere.V.rowwise() + sphere.V.row(v)).rowwise().squaredNorm().minCoeff(&best);
    antipode[static_cast<std::size_t>(v)] = static_cast<int>(best);
  }
  const GeodesicErrorResult flipped = evaluator.evaluate(antipode);
  CHECK(flipped.mean_error == doctest::Approx(M_PI / std::sqrt(4.0 * M_PI)).epsilon(0.05));
  CHECK(flipped.hit_rate == 0.0);

  // A one-vertex shift: positive but small error, still within 10% of the diameter.
  const EdgeGraph graph = edge_graph(sphere);
  std::vector<int> shifted(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v)
    shifted[static_cast<std::size_t>(v)] =
        graph.neighbors[static_cast<std::size_t>(graph.offsets[static_cast<std::size_t>(v)])];
  const GeodesicErrorResult near = geodesic_error(sphere, shifted, identity, options);
  CHECK(near.mean_error > 0.0);
  CHECK(near.mean_error < 0.1);
  CHECK(near.hit_rate == 1.0);
  for (const double e : near.errors) CHECK(e > 0.0);

  // max_samples = 0 evaluates every target vertex; the sample is deterministic.
  GeodesicErrorOptions all = options;
  all.max_samples = 0;
  CHECK(geodesic_error(sphere, identity, identity, all).evaluated_targets.size() ==
        static_cast<std::size_t>(n));
  CHECK(GeodesicErrorEvaluator(sphere, identity, options).evaluate(shifted).errors == near.errors);

  std::vector<int> short_map(identity.begin(), identity.end() - 1);
  CHECK_THROWS_AS(evaluator.evaluate(short_map), InvalidInputError);
}

TEST_CASE("nn_descriptor_map and exact_nearest_rows (small inputs: brute-force path)") {
  // Random data across several query blocks: agrees with a naive loop.
  Rng rng(29);
  Mat points(700, 5), queries(600, 5);
  for (Eigen::Index i = 0; i < points.size(); ++i) points.data()[i] = rng.normal();
  for (Eigen::Index i = 0; i < queries.size(); ++i) queries.data()[i] = rng.normal();
  std::vector<int> naive;
  naive_nearest_check(queries, points, naive);
  CHECK(exact_nearest_rows(queries, points) == naive);
  set_thread_count(1);
  const std::vector<int> serial = exact_nearest_rows(queries, points);
  set_thread_count(0);
  CHECK(serial == naive);

  // Ties go to the lowest index.
  Mat dup(3, 2);
  dup << 1, 1, 0, 0, 0, 0;
  Mat q(1, 2);
  q << 0.1, 0.0;
  CHECK(exact_nearest_rows(q, dup) == std::vector<int>{1});

  // Descriptor NN: target rows are permuted source rows, so the map recovers the permutation,
  // indexed by target vertex, even when the target has fewer vertices than the source.
  const std::vector<int> perm = shuffled(700, 31);
  Mat target(400, 5);
  std::vector<int> truth(400);
  for (int t = 0; t < 400; ++t) {
    target.row(t) = points.row(perm[static_cast<std::size_t>(t)]);
    truth[static_cast<std::size_t>(t)] = perm[static_cast<std::size_t>(t)];
  }
  CHECK(nn_descriptor_map(points, target) == truth);
  CHECK_THROWS_AS(nn_descriptor_map(points, target.leftCols(4)), InvalidInputError);
}

TEST_CASE("exact_nearest_rows: the pruned ball-tree path equals the brute-force scan") {
  // A spectral embedding (a 2-manifold in R^k, as in ZoomOut) queried by a noisy rotated copy of
  // itself: large enough for the clustered path, and the pruning must actually skip work.
  const Shape shape = make_shape(asymmetric_blob(4), 30);  // 2562 vertices
  const Mat points = shape.spectrum.vectors.rightCols(24);
  Rng rng(43);
  Mat queries = points.topRows(1500);
  for (Eigen::Index i = 0; i < queries.size(); ++i) queries.data()[i] += 0.05 * rng.normal();
  NearestRowsStats stats;
  const std::vector<int> pruned = exact_nearest_rows(queries, points, &stats);
  CHECK(stats.clusters > 0);
  CHECK(stats.evaluated_pairs < stats.brute_force_pairs / 2);
  CHECK(pruned == brute_force_nearest_rows(queries, points));
  set_thread_count(1);
  CHECK(exact_nearest_rows(queries, points) == pruned);
  set_thread_count(0);

  // Unstructured data and duplicates: tests/retrieval_test.cpp.
}

TEST_CASE("spectral_lowpass is the M-orthogonal projection onto the first k eigenfunctions") {
  const Shape shape = make_shape(asymmetric_blob(2), 20);
  const Mat desc = hks(shape.spectrum);
  const Mat low = spectral_lowpass(shape.spectrum, shape.mass, desc, 8);
  REQUIRE(low.rows() == desc.rows());
  REQUIRE(low.cols() == desc.cols());
  const Mat basis = shape.spectrum.vectors.leftCols(8);
  // Residual is M-orthogonal to the kept eigenfunctions; projecting again changes nothing.
  CHECK((basis.transpose() * shape.mass.asDiagonal() * (desc - low)).cwiseAbs().maxCoeff() < 1e-10);
  CHECK((spectral_lowpass(shape.spectrum, shape.mass, low, 8) - low).cwiseAbs().maxCoeff() < 1e-10);
  CHECK((low - desc).norm() > 1e-6 * desc.norm());  // HKS is not band-limited to 8 modes
  CHECK_THROWS_AS(spectral_lowpass(shape.spectrum, shape.mass, desc, 21), InvalidInputError);
}

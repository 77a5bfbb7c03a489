#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "core/errors.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "mesh/validate.h"
#include "perturb/perturb.h"
#include "test_meshes.h"

using pr::Perturbation;
using pr::PerturbationKind;
using pr::TriMesh;

namespace {

constexpr std::array kKinds = {PerturbationKind::partial, PerturbationKind::decimation,
                               PerturbationKind::remeshing, PerturbationKind::noise};

// A real scanned mesh, closed and manifold (6200 vertices, genus 0), loaded once.
const TriMesh& bull() {
  static const TriMesh mesh = pr::load_mesh(pr::test::cgal_mesh("bull.off"));
  return mesh;
}

// The result must pass validation strictly: one component, nothing left to clean up.
void require_clean(const TriMesh& mesh) {
  TriMesh copy = mesh;
  pr::ValidationOptions strict;
  strict.components = pr::ComponentPolicy::refuse;
  const pr::ValidationReport report = pr::validate_mesh(copy, "perturbed", strict);
  CHECK(report.removed_unreferenced_vertices == 0);
  CHECK(copy.num_vertices() == mesh.num_vertices());
}

int euler_characteristic(const TriMesh& mesh) {
  return mesh.num_vertices() - static_cast<int>(pr::unique_edges(mesh).rows()) + mesh.num_faces();
}

bool same_mesh(const TriMesh& a, const TriMesh& b) { return pr::mesh_hash(a) == pr::mesh_hash(b); }

TriMesh perturb(const TriMesh& mesh, PerturbationKind kind, double severity, std::uint64_t seed = 13) {
  return pr::apply_perturbation(mesh, Perturbation{kind, severity, seed});
}

}  // namespace

TEST_CASE("perturbation names round-trip and unknown names list the valid ones") {
  for (const auto kind : kKinds) {
    CHECK(pr::perturbation_kind_from_string(pr::to_string(kind)) == kind);
    CHECK(!pr::severity_meaning(kind).empty());
  }
  CHECK(pr::severity_meaning(PerturbationKind::partial) !=
        pr::severity_meaning(PerturbationKind::decimation));
  try {
    pr::perturbation_kind_from_string("blur");
    FAIL("no exception");
  } catch (const pr::InvalidInputError& e) {
    const std::string message = e.what();
    CHECK(message.find("'blur'") != std::string::npos);
    CHECK(message.find("partial, decimation, remeshing, noise") != std::string::npos);
  }
}

TEST_CASE("identity severities return the input bitwise, even one validation would clean") {
  CHECK(pr::identity_severity(PerturbationKind::partial) == 1.0);
  CHECK(pr::identity_severity(PerturbationKind::decimation) == 1.0);
  CHECK(pr::identity_severity(PerturbationKind::remeshing) == 0.0);
  CHECK(pr::identity_severity(PerturbationKind::noise) == 0.0);
  TriMesh mesh = pr::test::icosphere(2);
  mesh.V.conservativeResize(mesh.V.rows() + 1, 3);  // an unreferenced vertex: any processing would drop it
  mesh.V.row(mesh.V.rows() - 1) << 5.0, 5.0, 5.0;
  for (const auto kind : kKinds) {
    CAPTURE(pr::to_string(kind));
    CHECK(same_mesh(perturb(mesh, kind, pr::identity_severity(kind)), mesh));
  }
}

TEST_CASE("severities outside the valid range throw InvalidInputError") {
  const TriMesh mesh = pr::test::icosphere(1);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const auto kind : kKinds) {
    CAPTURE(pr::to_string(kind));
    for (const double bad : {nan, -0.1, -inf, inf})
      CHECK_THROWS_AS(perturb(mesh, kind, bad), pr::InvalidInputError);
  }
  for (const auto kind : {PerturbationKind::partial, PerturbationKind::decimation}) {
    CHECK_THROWS_AS(perturb(mesh, kind, 0.0), pr::InvalidInputError);
    CHECK_THROWS_AS(perturb(mesh, kind, 1.01), pr::InvalidInputError);
  }
  // Valid severity, impossible result: 12 vertices to 1.
  CHECK_THROWS_AS(perturb(pr::test::icosphere(0), PerturbationKind::decimation, 0.1), pr::MeshError);
}

TEST_CASE("partial keeps the requested area fraction of a real mesh, as a subset of its vertices") {
  const TriMesh& mesh = bull();
  const double total = pr::surface_area(mesh);
  std::set<std::array<double, 3>> input_points;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    input_points.insert({mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)});
  for (const double s : {0.6, 0.8}) {
    CAPTURE(s);
    const TriMesh out = perturb(mesh, PerturbationKind::partial, s);
    CHECK(std::abs(pr::surface_area(out) / total - s) <= 0.05 * s);
    require_clean(out);
    for (int v = 0; v < out.num_vertices(); ++v)
      CHECK(input_points.count({out.V(v, 0), out.V(v, 1), out.V(v, 2)}) == 1);
  }
  // Also on an open mesh and on an exact sphere, other seeds.
  for (const std::uint64_t seed : {1, 2, 3}) {
    const TriMesh sphere = pr::test::icosphere(4);
    CHECK(std::abs(pr::surface_area(perturb(sphere, PerturbationKind::partial, 0.5, seed)) /
                       pr::surface_area(sphere) -
                   0.5) <= 0.025);
    const TriMesh plane = pr::test::grid(40, 40);
    CHECK(std::abs(pr::surface_area(perturb(plane, PerturbationKind::partial, 0.7, seed)) /
                       pr::surface_area(plane) -
                   0.7) <= 0.035);
  }
}

TEST_CASE("partial is deterministic per seed and the seed moves the cut") {
  const TriMesh& mesh = bull();
  const TriMesh a = perturb(mesh, PerturbationKind::partial, 0.6, 13);
  CHECK(same_mesh(a, perturb(mesh, PerturbationKind::partial, 0.6, 13)));
  CHECK(!same_mesh(a, perturb(mesh, PerturbationKind::partial, 0.6, 14)));
}

TEST_CASE("decimation reaches the target vertex count on a real mesh and stays a closed manifold") {
  const TriMesh& mesh = bull();
  for (const double s : {0.6, 0.8}) {
    CAPTURE(s);
    const TriMesh out = perturb(mesh, PerturbationKind::decimation, s);
    const double target = std::round(s * mesh.num_vertices());
    CHECK(std::abs(out.num_vertices() - target) <= 0.02 * target);
    require_clean(out);
    CHECK(euler_characteristic(out) == euler_characteristic(mesh));  // no holes opened, genus kept
    CHECK(std::abs(pr::surface_area(out) / pr::surface_area(mesh) - 1.0) < 0.03);  // same shape
    CHECK(same_mesh(out, perturb(mesh, PerturbationKind::decimation, s)));
  }
}

TEST_CASE("remeshing re-triangulates at (1 + s) x the mean edge length, deterministically") {
  const TriMesh& mesh = bull();
  const double input_edge = pr::mean_edge_length(mesh);
  const Eigen::MatrixX2i edges = pr::unique_edges(mesh);
  double longest_edge = 0.0;
  for (Eigen::Index e = 0; e < edges.rows(); ++e)
    longest_edge = std::max(longest_edge, (mesh.V.row(edges(e, 0)) - mesh.V.row(edges(e, 1))).norm());
  for (const double s : {0.2, 0.4}) {
    CAPTURE(s);
    const TriMesh out = perturb(mesh, PerturbationKind::remeshing, s);
    const double ratio = pr::mean_edge_length(out) / ((1.0 + s) * input_edge);
    CAPTURE(ratio);
    CHECK(ratio > 0.8);
    CHECK(ratio < 1.2);
    require_clean(out);
    CHECK(euler_characteristic(out) == euler_characteristic(mesh));
    // The bull's finest details (edges down to a quarter of the mean) are smoothed away: ~4-5 % of area.
    CHECK(std::abs(pr::surface_area(out) / pr::surface_area(mesh) - 1.0) < 0.07);
    // Vertices are projected back onto the input: each lies within one input edge of an input vertex.
    double farthest = 0.0;
    for (int v = 0; v < out.num_vertices(); ++v)
      farthest = std::max(farthest, (mesh.V.rowwise() - out.V.row(v)).rowwise().squaredNorm().minCoeff());
    CHECK(std::sqrt(farthest) < longest_edge);
    CHECK(same_mesh(out, perturb(mesh, PerturbationKind::remeshing, s)));
  }
}

TEST_CASE("noise displaces along the oriented normals with sigma = s x bounding-box diagonal") {
  const TriMesh& mesh = bull();
  const Eigen::MatrixX3d normals = pr::noise_normals(mesh);
  const Eigen::MatrixX3d mesh_normals = pr::area_weighted_vertex_normals(mesh);
  // PCL's normals: unit, oriented like the surface, and close to the mesh's own normals on average.
  CHECK((normals.rowwise().norm().array() - 1.0).abs().maxCoeff() < 1e-9);
  CHECK((normals.array() * mesh_normals.array()).rowwise().sum().minCoeff() >= 0.0);
  CHECK((normals.array() * mesh_normals.array()).rowwise().sum().mean() > 0.9);

  const double s = 0.01;
  const double sigma = s * pr::bounding_box_diagonal(mesh);
  const TriMesh out = perturb(mesh, PerturbationKind::noise, s);
  CHECK(out.F == mesh.F);  // connectivity unchanged
  const Eigen::MatrixX3d displacement = out.V - mesh.V;
  const Eigen::VectorXd along = (displacement.array() * normals.array()).rowwise().sum();
  const double off_normal = (displacement - along.asDiagonal() * normals).rowwise().norm().maxCoeff();
  CHECK(off_normal < 1e-12 * pr::bounding_box_diagonal(mesh));
  const double mean = along.mean();
  const double std_dev =
      std::sqrt((along.array() - mean).square().sum() / static_cast<double>(along.size() - 1));
  CAPTURE(std_dev / sigma);
  CHECK(std::abs(std_dev / sigma - 1.0) < 0.05);
  CHECK(std::abs(mean) < 5.0 * sigma / std::sqrt(static_cast<double>(along.size())));
  require_clean(out);

  CHECK(same_mesh(out, perturb(mesh, PerturbationKind::noise, s, 13)));
  CHECK(!same_mesh(out, perturb(mesh, PerturbationKind::noise, s, 14)));
}

TEST_CASE("noise with mesh normals uses the area-weighted vertex normals") {
  const TriMesh sphere = pr::test::icosphere(3);
  pr::PerturbationOptions options;
  options.noise_normals = pr::NoiseNormals::mesh_area_weighted;
  const Eigen::MatrixX3d normals = pr::noise_normals(sphere, options);
  // On the unit sphere the area-weighted normal is close to the position itself.
  CHECK(((normals - sphere.V).rowwise().norm().maxCoeff()) < 0.02);
  const TriMesh out = pr::apply_perturbation(sphere, Perturbation{PerturbationKind::noise, 0.02}, options);
  const Eigen::MatrixX3d displacement = out.V - sphere.V;
  CHECK((displacement -
         (displacement.array() * normals.array()).rowwise().sum().matrix().asDiagonal() * normals)
            .rowwise()
            .norm()
            .maxCoeff() < 1e-12);
}

TEST_CASE("apply_perturbations applies the steps in order, identity steps leave the mesh unchanged") {
  const TriMesh mesh = pr::test::icosphere(3);
  const Perturbation jitter{PerturbationKind::noise, 1e-3, 5}, halve{PerturbationKind::decimation, 0.5, 5};
  const TriMesh composite = pr::apply_perturbations(mesh, {jitter, halve});
  CHECK(same_mesh(composite, pr::apply_perturbation(pr::apply_perturbation(mesh, jitter), halve)));
  CHECK_FALSE(same_mesh(composite, pr::apply_perturbation(mesh, halve)));  // the jitter changed the collapses
  CHECK(same_mesh(pr::apply_perturbations(mesh, {Perturbation{PerturbationKind::noise, 0.0, 5}, halve}),
                  pr::apply_perturbation(mesh, halve)));
  CHECK(same_mesh(pr::apply_perturbations(mesh, {}), mesh));
  CHECK_THROWS_AS(pr::apply_perturbations(mesh, {jitter, Perturbation{PerturbationKind::decimation, 1.5, 5}}),
                  pr::InvalidInputError);
}

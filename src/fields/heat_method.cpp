#include "fields/heat_method.h"

#include <cmath>
#include <exception>
#include <string>

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include "core/errors.h"
#include "mesh/cgal.h"

namespace pr {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;  // no exact predicates needed: all numerics are double
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = CgalMesh::Vertex_index;
using IntrinsicSolver =
    CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<CgalMesh, CGAL::Heat_method_3::Intrinsic_Delaunay>;
using DirectSolver =
    CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<CgalMesh, CGAL::Heat_method_3::Direct>;

// Vertex i of the TriMesh is Vertex_index(i) of the Surface_mesh (added in order, none removed).
CgalMesh to_surface_mesh(const TriMesh& mesh) {
  if (mesh.num_vertices() == 0 || mesh.num_faces() == 0) {
    throw InvalidInputError("HeatMethodSolver: empty mesh");
  }
  CgalMesh out = to_cgal_surface_mesh<Kernel::Point_3>(mesh, "HeatMethodSolver");
  std::vector<bool> referenced(static_cast<std::size_t>(mesh.num_vertices()), false);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) referenced[static_cast<std::size_t>(mesh.F(f, c))] = true;
  for (std::size_t v = 0; v < referenced.size(); ++v) {
    // An isolated vertex has zero mass and zero stiffness: the heat system would be singular.
    if (!referenced[v])
      throw InvalidInputError("HeatMethodSolver: vertex " + std::to_string(v) + " is unreferenced");
  }
  return out;
}

}  // namespace

std::string to_string(HeatMethodMode mode) {
  switch (mode) {
    case HeatMethodMode::intrinsic_delaunay:
      return "intrinsic_delaunay";
    case HeatMethodMode::direct:
      return "direct";
  }
  return "unknown";
}

HeatMethodMode heat_method_mode_from_string(const std::string& name) {
  for (const HeatMethodMode mode : {HeatMethodMode::intrinsic_delaunay, HeatMethodMode::direct}) {
    if (to_string(mode) == name) return mode;
  }
  throw InvalidInputError("heat method mode '" + name + "': expected intrinsic_delaunay or direct");
}

struct HeatMethodSolver::Impl {
  HeatMethodMode mode;
  CgalMesh mesh;  // the CGAL solvers keep a reference to it: Impl is heap-allocated and never moves
  CgalMesh::Property_map<VertexIndex, double> distance_map;
  std::unique_ptr<IntrinsicSolver> intrinsic;
  std::unique_ptr<DirectSolver> direct;

  template <class Solver>
  void estimate(Solver& solver, VertexIndex source) {
    solver.clear_sources();
    solver.add_source(source);
    solver.estimate_geodesic_distances(distance_map);
  }
};

HeatMethodSolver::HeatMethodSolver(const TriMesh& mesh, HeatMethodMode mode)
    : impl_(std::make_unique<Impl>()) {
  impl_->mode = mode;
  impl_->mesh = to_surface_mesh(mesh);
  impl_->distance_map = impl_->mesh.add_property_map<VertexIndex, double>("v:pr_distance", 0.0).first;
  try {
    // Construction assembles L and M, picks t, and factorises both systems once.
    if (mode == HeatMethodMode::intrinsic_delaunay) {
      impl_->intrinsic = std::make_unique<IntrinsicSolver>(impl_->mesh);
    } else {
      impl_->direct = std::make_unique<DirectSolver>(impl_->mesh);
    }
  } catch (const CGAL::Failure_exception& error) {
    throw NumericalError(std::string("HeatMethodSolver: CGAL failed to factorise: ") + error.what());
  }
}

HeatMethodSolver::~HeatMethodSolver() = default;
HeatMethodSolver::HeatMethodSolver(HeatMethodSolver&&) noexcept = default;
HeatMethodSolver& HeatMethodSolver::operator=(HeatMethodSolver&&) noexcept = default;

HeatMethodMode HeatMethodSolver::mode() const { return impl_->mode; }
int HeatMethodSolver::num_vertices() const { return static_cast<int>(impl_->mesh.number_of_vertices()); }

Vec HeatMethodSolver::distances(int source) {
  const int n = num_vertices();
  if (source < 0 || source >= n) {
    throw InvalidInputError("HeatMethodSolver::distances: source " + std::to_string(source) +
                            " outside [0, " + std::to_string(n) + ")");
  }
  const VertexIndex vertex(static_cast<CgalMesh::size_type>(source));
  try {
    if (impl_->intrinsic) {
      impl_->estimate(*impl_->intrinsic, vertex);
    } else {
      impl_->estimate(*impl_->direct, vertex);
    }
  } catch (const CGAL::Failure_exception& error) {
    throw NumericalError(std::string("HeatMethodSolver::distances: CGAL solve failed: ") + error.what());
  }
  Vec d(n);
  for (int v = 0; v < n; ++v) {
    d(v) = impl_->distance_map[VertexIndex(static_cast<CgalMesh::size_type>(v))];
    if (!std::isfinite(d(v))) {
      throw NumericalError("HeatMethodSolver::distances: non-finite distance at vertex " + std::to_string(v) +
                           " from source " + std::to_string(source) + " (disconnected mesh?)");
    }
  }
  return d;
}

Mat HeatMethodSolver::distances(const std::vector<int>& sources) {
  Mat out(num_vertices(), static_cast<Eigen::Index>(sources.size()));
  for (std::size_t i = 0; i < sources.size(); ++i)
    out.col(static_cast<Eigen::Index>(i)) = distances(sources[i]);
  return out;
}

}  // namespace pr

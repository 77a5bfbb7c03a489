// Remeshing: CGAL's isotropic remeshing (Botsch–Kobbelt split/collapse/flip/relax/project).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

#include "core/errors.h"
#include "perturb/perturb.h"

namespace pr {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
}  // namespace

TriMesh remesh_isotropic(const TriMesh& mesh, double target_edge_length, int iterations) {
  const std::string source = "isotropic remeshing";
  if (!(target_edge_length > 0.0)) throw MeshError(source, "target edge length must be positive");
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> handles(static_cast<std::size_t>(mesh.num_vertices()));
  for (int v = 0; v < mesh.num_vertices(); ++v)
    handles[static_cast<std::size_t>(v)] =
        sm.add_vertex(Kernel::Point_3(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto face = sm.add_face(handles[static_cast<std::size_t>(mesh.F(f, 0))],
                                  handles[static_cast<std::size_t>(mesh.F(f, 1))],
                                  handles[static_cast<std::size_t>(mesh.F(f, 2))]);
    if (face == SurfaceMesh::null_face())
      throw MeshError(source, "CGAL refused face " + std::to_string(f) + " (non-manifold input)");
  }

  // Deterministic for a given input order: no random choices inside CGAL's remesher.
  CGAL::Polygon_mesh_processing::isotropic_remeshing(
      faces(sm), target_edge_length, sm,
      CGAL::parameters::number_of_iterations(static_cast<unsigned int>(iterations))
          .protect_constraints(false));
  sm.collect_garbage();

  TriMesh out;
  out.V.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  for (const auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    out.V.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  out.F.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  for (const auto f : sm.faces()) {
    int c = 0;
    for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (c == 3) throw MeshError(source, "CGAL produced a non-triangular face");
      out.F(static_cast<Eigen::Index>(f.idx()), c++) = static_cast<int>(v.idx());
    }
  }
  return out;
}

}  // namespace pr

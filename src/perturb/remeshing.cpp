// Remeshing: CGAL's isotropic remeshing (Botsch–Kobbelt split/collapse/flip/relax/project).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include "core/errors.h"
#include "mesh/cgal.h"
#include "perturb/perturb.h"

namespace pr {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
}  // namespace

TriMesh remesh_isotropic(const TriMesh& mesh, double target_edge_length, int iterations) {
  const std::string source = "isotropic remeshing";
  if (!(target_edge_length > 0.0)) throw MeshError(source, "target edge length must be positive");
  SurfaceMesh sm = to_cgal_surface_mesh<Kernel::Point_3>(mesh, source);

  // Deterministic for a given input order: no random choices inside CGAL's remesher.
  CGAL::Polygon_mesh_processing::isotropic_remeshing(
      faces(sm), target_edge_length, sm,
      CGAL::parameters::number_of_iterations(static_cast<unsigned int>(iterations))
          .protect_constraints(false));
  return from_cgal_surface_mesh(sm, source);
}

}  // namespace pr

// Decimation: quadric-error edge collapses (Garland–Heckbert) through OpenMesh's Decimater.
#include "mesh/openmesh.h"  // first: MeshIO.hh before OpenMesh's kernel and tool headers

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <cmath>
#include <vector>

#include "core/errors.h"
#include "core/log.h"
#include "perturb/perturb.h"

namespace pr {

TriMesh decimate_to_vertex_count(const TriMesh& mesh, int target_vertices) {
  const std::string source = "decimation to " + std::to_string(target_vertices) + " vertices";
  OpenMeshTriMesh om = to_openmesh(mesh, source);

  om.request_vertex_status();
  om.request_edge_status();
  om.request_face_status();
  om.request_face_normals();  // ModNormalFlipping compares face normals before/after each collapse
  om.update_face_normals();

  OpenMesh::Decimater::DecimaterT<OpenMeshTriMesh> decimater(om);
  OpenMesh::Decimater::ModQuadricT<OpenMeshTriMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OpenMeshTriMesh>::Handle no_flips;
  decimater.add(quadric);   // priority: quadric error, no error bound
  decimater.add(no_flips);  // binary: refuse collapses that flip a face normal (> 90 degrees)
  if (!decimater.initialize()) throw MeshError(source, "OpenMesh decimater failed to initialise");
  decimater.decimate_to(static_cast<std::size_t>(target_vertices));
  om.garbage_collection();
  // The flip guard (or the topology checks) can leave no legal collapse before the target.
  const double miss = std::abs(static_cast<double>(om.n_vertices()) - target_vertices) / target_vertices;
  if (miss > 0.02)
    log_warning(source + ": stopped at " + std::to_string(om.n_vertices()) +
                " vertices (no further legal collapse)");

  return from_openmesh(om);
}

}  // namespace pr

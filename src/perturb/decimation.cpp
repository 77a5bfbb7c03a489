// Decimation: quadric-error edge collapses (Garland–Heckbert) through OpenMesh's Decimater.
#include <OpenMesh/Core/IO/MeshIO.hh>  // before the kernel headers (OpenMesh's own requirement)
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <cmath>
#include <vector>

#include "core/errors.h"
#include "core/log.h"
#include "perturb/perturb.h"

namespace pr {
namespace {

// Double-precision points: the default OpenMesh traits are float, which would round the kept vertices.
struct DoubleTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

}  // namespace

TriMesh decimate_to_vertex_count(const TriMesh& mesh, int target_vertices) {
  const std::string source = "decimation to " + std::to_string(target_vertices) + " vertices";
  OmMesh om;
  std::vector<OmMesh::VertexHandle> handles(static_cast<std::size_t>(mesh.num_vertices()));
  for (int v = 0; v < mesh.num_vertices(); ++v)
    handles[static_cast<std::size_t>(v)] =
        om.add_vertex(OmMesh::Point(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto face = om.add_face(handles[static_cast<std::size_t>(mesh.F(f, 0))],
                                  handles[static_cast<std::size_t>(mesh.F(f, 1))],
                                  handles[static_cast<std::size_t>(mesh.F(f, 2))]);
    if (!face.is_valid())
      throw MeshError(source, "OpenMesh refused face " + std::to_string(f) + " (non-manifold input)");
  }

  om.request_vertex_status();
  om.request_edge_status();
  om.request_face_status();
  om.request_face_normals();  // ModNormalFlipping compares face normals before/after each collapse
  om.update_face_normals();

  OpenMesh::Decimater::DecimaterT<OmMesh> decimater(om);
  OpenMesh::Decimater::ModQuadricT<OmMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OmMesh>::Handle no_flips;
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

  TriMesh out;
  out.V.resize(static_cast<Eigen::Index>(om.n_vertices()), 3);
  for (const auto vh : om.vertices()) {
    const auto& p = om.point(vh);
    out.V.row(vh.idx()) << p[0], p[1], p[2];
  }
  out.F.resize(static_cast<Eigen::Index>(om.n_faces()), 3);
  for (const auto fh : om.faces()) {
    int c = 0;
    for (const auto vh : om.fv_range(fh)) out.F(fh.idx(), c++) = vh.idx();
  }
  return out;
}

}  // namespace pr

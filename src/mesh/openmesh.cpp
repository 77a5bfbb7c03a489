#include "mesh/openmesh.h"

#include <vector>

#include "core/errors.h"

namespace pr {

OpenMeshTriMesh to_openmesh(const TriMesh& mesh, const std::string& source) {
  OpenMeshTriMesh om;
  std::vector<OpenMeshTriMesh::VertexHandle> handles(static_cast<std::size_t>(mesh.num_vertices()));
  for (int v = 0; v < mesh.num_vertices(); ++v)
    handles[static_cast<std::size_t>(v)] =
        om.add_vertex(OpenMeshTriMesh::Point(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto face = om.add_face(handles[static_cast<std::size_t>(mesh.F(f, 0))],
                                  handles[static_cast<std::size_t>(mesh.F(f, 1))],
                                  handles[static_cast<std::size_t>(mesh.F(f, 2))]);
    if (!face.is_valid())
      throw MeshError(source, "OpenMesh refused face " + std::to_string(f) + " (non-manifold input)");
  }
  return om;
}

TriMesh from_openmesh(const OpenMeshTriMesh& om) {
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

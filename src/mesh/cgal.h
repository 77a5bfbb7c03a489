#pragma once
// TriMesh <-> CGAL Surface_mesh, for the algorithms the library takes from CGAL (isotropic remeshing,
// the surface mesher, the heat method). Header-only over the point type (callers pick their kernel),
// so only targets that already use CGAL include this header and pr_mesh does not link CGAL.
#include <CGAL/Surface_mesh.h>

#include <string>
#include <vector>

#include "core/errors.h"
#include "mesh/trimesh.h"

namespace pr {

// Vertex v becomes Vertex_index(v) and face f Face_index(f), in order. A face index outside the
// vertices, or a face Surface_mesh refuses (non-manifold or inconsistently oriented), is a MeshError
// naming `source` and the face.
template <class Point>
CGAL::Surface_mesh<Point> to_cgal_surface_mesh(const TriMesh& mesh, const std::string& source) {
  using SurfaceMesh = CGAL::Surface_mesh<Point>;
  SurfaceMesh sm;
  sm.reserve(static_cast<typename SurfaceMesh::size_type>(mesh.num_vertices()),
             static_cast<typename SurfaceMesh::size_type>(3 * mesh.num_faces() / 2),
             static_cast<typename SurfaceMesh::size_type>(mesh.num_faces()));
  std::vector<typename SurfaceMesh::Vertex_index> vertices;
  vertices.reserve(static_cast<std::size_t>(mesh.num_vertices()));
  for (int v = 0; v < mesh.num_vertices(); ++v)
    vertices.push_back(sm.add_vertex(Point(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2))));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c)
      if (mesh.F(f, c) < 0 || mesh.F(f, c) >= mesh.num_vertices())
        throw MeshError(source, "face " + std::to_string(f) + " references vertex " +
                                    std::to_string(mesh.F(f, c)) + " outside the mesh");
    const auto face = sm.add_face(vertices[static_cast<std::size_t>(mesh.F(f, 0))],
                                  vertices[static_cast<std::size_t>(mesh.F(f, 1))],
                                  vertices[static_cast<std::size_t>(mesh.F(f, 2))]);
    if (face == SurfaceMesh::null_face())
      throw MeshError(source, "CGAL Surface_mesh rejects face " + std::to_string(f) +
                                  " (non-manifold or inconsistently oriented)");
  }
  return sm;
}

// Vertices and faces in index order, each face's vertices in CGAL's circulation order. A mesh with
// removed elements is garbage-collected first (on a copy: CGAL moves the last elements into the
// holes). A non-triangular face is a MeshError.
template <class Point>
TriMesh from_cgal_surface_mesh(const CGAL::Surface_mesh<Point>& sm, const std::string& source) {
  if (sm.has_garbage()) {
    CGAL::Surface_mesh<Point> collected = sm;
    collected.collect_garbage();
    return from_cgal_surface_mesh(collected, source);
  }
  TriMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  for (const auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    mesh.V.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  mesh.F.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  for (const auto f : sm.faces()) {
    int corner = 0;
    for (const auto v : sm.vertices_around_face(sm.halfedge(f))) {
      if (corner == 3) throw MeshError(source, "CGAL produced a non-triangular face");
      mesh.F(static_cast<Eigen::Index>(f.idx()), corner++) = static_cast<int>(v.idx());
    }
  }
  return mesh;
}

}  // namespace pr

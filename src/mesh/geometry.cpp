#include "mesh/geometry.h"

#include <Eigen/Geometry>  // cross()

#include <algorithm>
#include <numeric>

#include "core/sha256.h"
#include "core/union_find.h"

namespace pr {

Eigen::VectorXd face_areas(const TriMesh& mesh) {
  Eigen::VectorXd areas(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0));
    const Eigen::RowVector3d b = mesh.V.row(mesh.F(f, 1));
    const Eigen::RowVector3d c = mesh.V.row(mesh.F(f, 2));
    areas(f) = 0.5 * (b - a).cross(c - a).norm();
  }
  return areas;
}

double surface_area(const TriMesh& mesh) { return face_areas(mesh).sum(); }

Eigen::RowVector3d area_weighted_centroid(const TriMesh& mesh) {
  const Eigen::VectorXd areas = face_areas(mesh);
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::RowVector3d face_centre =
        (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0;
    centroid += areas(f) * face_centre;
  }
  const double total = areas.sum();
  return total > 0 ? Eigen::RowVector3d(centroid / total) : Eigen::RowVector3d(mesh.V.colwise().mean());
}

Eigen::MatrixX2i unique_edges(const TriMesh& mesh) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<std::size_t>(mesh.num_faces()) * 3);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Eigen::MatrixX2i out(static_cast<Eigen::Index>(edges.size()), 2);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    out(static_cast<Eigen::Index>(i), 0) = edges[i].first;
    out(static_cast<Eigen::Index>(i), 1) = edges[i].second;
  }
  return out;
}

double mean_edge_length(const TriMesh& mesh) {
  const Eigen::MatrixX2i edges = unique_edges(mesh);
  if (edges.rows() == 0) return 0.0;
  double total = 0;
  for (Eigen::Index e = 0; e < edges.rows(); ++e)
    total += (mesh.V.row(edges(e, 0)) - mesh.V.row(edges(e, 1))).norm();
  return total / static_cast<double>(edges.rows());
}

std::vector<int> connected_components(const TriMesh& mesh, int* count) {
  const int n = mesh.num_vertices();
  UnionFind sets(n);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 1; c < 3; ++c) sets.unite(mesh.F(f, 0), mesh.F(f, c));
  std::vector<int> component(static_cast<std::size_t>(n), -1);
  std::vector<int> root_id(static_cast<std::size_t>(n), -1);
  int next = 0;
  for (int v = 0; v < n; ++v) {
    const int r = sets.find(v);
    if (root_id[static_cast<std::size_t>(r)] < 0) root_id[static_cast<std::size_t>(r)] = next++;
    component[static_cast<std::size_t>(v)] = root_id[static_cast<std::size_t>(r)];
  }
  if (count) *count = next;
  return component;
}

void center_and_normalize_area(TriMesh& mesh) {
  const Eigen::RowVector3d centroid = area_weighted_centroid(mesh);
  mesh.V.rowwise() -= centroid;
  const double area = surface_area(mesh);
  if (area > 0) mesh.V /= std::sqrt(area);
}

TriMesh submesh(const TriMesh& mesh, const std::vector<int>& kept_vertices) {
  std::vector<int> new_index(static_cast<std::size_t>(mesh.num_vertices()), -1);
  TriMesh out;
  out.V.resize(static_cast<Eigen::Index>(kept_vertices.size()), 3);
  for (std::size_t i = 0; i < kept_vertices.size(); ++i) {
    new_index[static_cast<std::size_t>(kept_vertices[i])] = static_cast<int>(i);
    out.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(kept_vertices[i]);
  }
  std::vector<Eigen::RowVector3i> faces;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Eigen::RowVector3i face;
    bool keep = true;
    for (int c = 0; c < 3 && keep; ++c) {
      face(c) = new_index[static_cast<std::size_t>(mesh.F(f, c))];
      keep = face(c) >= 0;
    }
    if (keep) faces.push_back(face);
  }
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) out.F.row(static_cast<Eigen::Index>(f)) = faces[f];
  return out;
}

std::string mesh_hash(const TriMesh& mesh) {
  Sha256 hasher;
  hasher.update("pr-trimesh-v1");
  hasher.update_u64(static_cast<std::uint64_t>(mesh.num_vertices()));
  hasher.update_u64(static_cast<std::uint64_t>(mesh.num_faces()));
  for (int v = 0; v < mesh.num_vertices(); ++v)
    for (int c = 0; c < 3; ++c) hasher.update_f64(mesh.V(v, c));
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const auto index = static_cast<std::uint32_t>(mesh.F(f, c));
      const std::uint8_t le[4] = {static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8),
                                  static_cast<std::uint8_t>(index >> 16),
                                  static_cast<std::uint8_t>(index >> 24)};
      hasher.update(le, 4);
    }
  return hasher.hex_digest();
}

}  // namespace pr

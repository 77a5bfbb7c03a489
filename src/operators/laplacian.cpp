#include "operators/laplacian.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <string>
#include <utility>

#include "core/errors.h"

namespace pr {
namespace {

// Corner k of face f opposite the edge (i, j): cot of the angle at k from edge vectors,
// dot/|cross| (no acos/atan round trip, stable for thin triangles).
double cotangent_at(const Eigen::RowVector3d& apex, const Eigen::RowVector3d& a, const Eigen::RowVector3d& b,
                    int face) {
  const Eigen::RowVector3d u = a - apex, v = b - apex;
  const double cross_norm = u.cross(v).norm();
  if (!(cross_norm > 0.0))
    throw MeshError("cotan_stiffness", "face " + std::to_string(face) + " has zero area");
  return u.dot(v) / cross_norm;
}

void check_face_indices(const TriMesh& mesh, const char* who) {
  const int n = mesh.num_vertices();
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (mesh.F(f, c) < 0 || mesh.F(f, c) >= n)
        throw MeshError(who, "face " + std::to_string(f) + " references vertex " +
                                 std::to_string(mesh.F(f, c)) + " outside 0.." + std::to_string(n - 1));
}

}  // namespace

SparseMatrix cotan_stiffness(const TriMesh& mesh) {
  check_face_indices(mesh, "cotan_stiffness");
  const int n = mesh.num_vertices();
  std::vector<Triplet> triplets;
  triplets.reserve(static_cast<std::size_t>(mesh.num_faces()) * 12);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int k = mesh.F(f, c), i = mesh.F(f, (c + 1) % 3), j = mesh.F(f, (c + 2) % 3);
      // w_ij gets ½cot of the angle opposite (i, j) from each of its (up to two) faces.
      const double w = 0.5 * cotangent_at(mesh.V.row(k), mesh.V.row(i), mesh.V.row(j), f);
      triplets.emplace_back(i, j, -w);
      triplets.emplace_back(j, i, -w);
      triplets.emplace_back(i, i, w);
      triplets.emplace_back(j, j, w);
    }
  }
  SparseMatrix L(n, n);
  L.setFromTriplets(triplets.begin(), triplets.end());
  L.makeCompressed();
  return L;
}

Vec lumped_mass(const TriMesh& mesh, MassType type) {
  check_face_indices(mesh, "lumped_mass");
  Vec mass = Vec::Zero(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int idx[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    const Eigen::RowVector3d p[3] = {mesh.V.row(idx[0]), mesh.V.row(idx[1]), mesh.V.row(idx[2])};
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (type == MassType::barycentric) {
      for (int c = 0; c < 3; ++c) mass(idx[c]) += area / 3.0;
      continue;
    }
    // Meyer et al. 2003 mixed Voronoi: circumcentric areas unless the triangle is obtuse.
    double dots[3];  // dot of the two edge vectors at corner c: < 0 means obtuse there
    for (int c = 0; c < 3; ++c) dots[c] = (p[(c + 1) % 3] - p[c]).dot(p[(c + 2) % 3] - p[c]);
    const int obtuse = dots[0] < 0 ? 0 : dots[1] < 0 ? 1 : dots[2] < 0 ? 2 : -1;
    if (obtuse >= 0) {
      for (int c = 0; c < 3; ++c) mass(idx[c]) += (c == obtuse ? area / 2.0 : area / 4.0);
      continue;
    }
    if (!(area > 0.0)) continue;  // a zero-area face adds nothing (and would give 0/0 below)
    const double twice_area = 2.0 * area;
    for (int c = 0; c < 3; ++c) {
      const int a = (c + 1) % 3, b = (c + 2) % 3;
      // Voronoi area at c: (|ca|² cot∠b + |cb|² cot∠a) / 8, with cot∠x = dots[x] / (2A).
      const double cot_a = dots[a] / twice_area, cot_b = dots[b] / twice_area;
      mass(idx[c]) += ((p[a] - p[c]).squaredNorm() * cot_b + (p[b] - p[c]).squaredNorm() * cot_a) / 8.0;
    }
  }
  return mass;
}

EdgeGraph edge_graph(const TriMesh& mesh) {
  check_face_indices(mesh, "edge_graph");
  const int n = mesh.num_vertices();
  std::vector<std::pair<int, int>> directed;
  directed.reserve(static_cast<std::size_t>(mesh.num_faces()) * 6);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      if (a == b) continue;
      directed.emplace_back(a, b);
      directed.emplace_back(b, a);
    }
  std::sort(directed.begin(), directed.end());
  directed.erase(std::unique(directed.begin(), directed.end()), directed.end());

  EdgeGraph graph;
  graph.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  graph.neighbors.reserve(directed.size());
  graph.lengths.reserve(directed.size());
  for (const auto& [a, b] : directed) {
    ++graph.offsets[static_cast<std::size_t>(a) + 1];
    graph.neighbors.push_back(b);
    graph.lengths.push_back((mesh.V.row(a) - mesh.V.row(b)).norm());
  }
  for (int v = 0; v < n; ++v)
    graph.offsets[static_cast<std::size_t>(v) + 1] += graph.offsets[static_cast<std::size_t>(v)];
  return graph;
}

}  // namespace pr

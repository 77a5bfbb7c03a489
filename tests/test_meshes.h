#pragma once
// Meshes for property tests: exact primitives built here, and real scanned meshes from Debian's
// libcgal-demo package (extracted at configure time into the build folder, never committed).
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mesh/trimesh.h"

namespace pr::test {

// Icosahedron subdivided `levels` times, projected to the unit sphere (10·4^l + 2 vertices).
inline TriMesh icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::RowVector3d> verts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                           {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                           {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::RowVector3i> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                           {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                           {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : verts) v.normalize();
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      verts.push_back((verts[static_cast<std::size_t>(a)] + verts[static_cast<std::size_t>(b)]).normalized());
      const int id = static_cast<int>(verts.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<Eigen::RowVector3i> next;
    for (const auto& f : faces) {
      const int a = mid(f(0), f(1)), b = mid(f(1), f(2)), c = mid(f(2), f(0));
      next.push_back({f(0), a, c});
      next.push_back({f(1), b, a});
      next.push_back({f(2), c, b});
      next.push_back({a, b, c});
    }
    faces = std::move(next);
  }
  TriMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(verts.size()), 3);
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < verts.size(); ++i) mesh.V.row(static_cast<Eigen::Index>(i)) = verts[i];
  for (std::size_t i = 0; i < faces.size(); ++i) mesh.F.row(static_cast<Eigen::Index>(i)) = faces[i];
  return mesh;
}

// A flat nx×ny grid of unit squares split into triangles (open: has a boundary).
inline TriMesh grid(int nx, int ny) {
  TriMesh mesh;
  mesh.V.resize((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) mesh.V.row(j * (nx + 1) + i) << i, j, 0;
  mesh.F.resize(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      mesh.F.row(f++) << a, b, d;
      mesh.F.row(f++) << a, d, c;
    }
  return mesh;
}

// The same surface with renumbered vertices: new vertex i is old vertex perm[i], faces follow.
inline TriMesh permuted_mesh(const TriMesh& mesh, const std::vector<int>& perm) {
  std::vector<int> old_to_new(perm.size());
  for (std::size_t i = 0; i < perm.size(); ++i)
    old_to_new[static_cast<std::size_t>(perm[i])] = static_cast<int>(i);
  TriMesh out;
  out.V.resize(mesh.V.rows(), 3);
  for (std::size_t i = 0; i < perm.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(perm[i]);
  out.F = mesh.F;
  for (Eigen::Index f = 0; f < out.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) out.F(f, c) = old_to_new[static_cast<std::size_t>(mesh.F(f, c))];
  return out;
}

// Path to a mesh of libcgal-demo's data set, e.g. cgal_mesh("bunny00.off"). The set-up script installs
// the package and configure extracts it, so a missing mesh is a failure (thrown, which doctest reports),
// never a reason to skip: a test that skips silently passes having tested nothing.
inline std::filesystem::path cgal_mesh(const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(PR_CGAL_DATA_DIR) / "data" / "meshes" / name;
  if (!std::filesystem::exists(path))
    throw std::runtime_error(path.string() +
                             ": libcgal-demo test mesh missing (scripts/setup-debian.sh installs "
                             "libcgal-demo; re-run cmake to extract /usr/share/doc/libcgal-dev/data.tar.gz)");
  return path;
}

}  // namespace pr::test

#include "mesh/validate.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <numeric>
#include <tuple>
#include <vector>

#include "core/errors.h"
#include "core/union_find.h"
#include "mesh/geometry.h"

namespace pr {
namespace {

std::string face_name(int f) { return "face " + std::to_string(f); }

std::string format_double(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

void check_coordinates_and_indices(const TriMesh& mesh, const std::string& source) {
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (!mesh.V.row(v).allFinite())
      throw MeshError(source, "vertex " + std::to_string(v) + " has a non-finite coordinate");
  const int n = mesh.num_vertices();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c)
      if (mesh.F(f, c) < 0 || mesh.F(f, c) >= n)
        throw MeshError(source, face_name(f) + " has vertex index " + std::to_string(mesh.F(f, c)) +
                                    " out of range [0, " + std::to_string(n) + ")");
    for (int c = 0; c < 3; ++c)
      if (mesh.F(f, c) == mesh.F(f, (c + 1) % 3))
        throw MeshError(source, face_name(f) + " repeats vertex " + std::to_string(mesh.F(f, c)));
  }
}

// Two faces on the same three vertices (either orientation).
void check_duplicate_faces(const TriMesh& mesh, const std::string& source) {
  std::vector<std::pair<std::array<int, 3>, int>> keyed(static_cast<std::size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    std::array<int, 3> key = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    std::sort(key.begin(), key.end());
    keyed[static_cast<std::size_t>(f)] = {key, f};
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t i = 1; i < keyed.size(); ++i)
    if (keyed[i].first == keyed[i - 1].first) {
      const auto& k = keyed[i].first;
      throw MeshError(source, "faces " + std::to_string(keyed[i - 1].second) + " and " +
                                  std::to_string(keyed[i].second) + " are duplicates (vertices " +
                                  std::to_string(k[0]) + ", " + std::to_string(k[1]) + ", " +
                                  std::to_string(k[2]) + ")");
    }
}

void check_degenerate_faces(const TriMesh& mesh, const std::string& source, double fraction) {
  const Eigen::VectorXd areas = face_areas(mesh);
  const double mean_area = areas.mean();
  const double threshold = fraction * mean_area;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (areas(f) == 0.0 || areas(f) < threshold)
      throw MeshError(source, face_name(f) + " is degenerate (area " + format_double(areas(f)) +
                                  ", mean face area " + format_double(mean_area) + ")");
}

// Each undirected edge in at most two faces; the faces around each vertex form a single fan.
void check_manifold(const TriMesh& mesh, const std::string& source) {
  // (low, high, face, corner of the edge's start) for every face edge, grouped by edge.
  struct EdgeUse {
    int low, high, face;
  };
  std::vector<EdgeUse> uses;
  uses.reserve(static_cast<std::size_t>(mesh.num_faces()) * 3);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      uses.push_back({std::min(a, b), std::max(a, b), f});
    }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.low, x.high, x.face) < std::tie(y.low, y.high, y.face);
  });
  for (std::size_t begin = 0; begin < uses.size();) {
    std::size_t end = begin;
    while (end < uses.size() && uses[end].low == uses[begin].low && uses[end].high == uses[begin].high) ++end;
    if (end - begin > 2)
      throw MeshError(source, "non-manifold edge (" + std::to_string(uses[begin].low) + ", " +
                                  std::to_string(uses[begin].high) + ") shared by " +
                                  std::to_string(end - begin) + " faces");
    begin = end;
  }

  // Union the corners (face, vertex) of the two faces across each interior edge, at both of the
  // edge's end vertices; a vertex whose corners end up in more than one set is a pinch point.
  UnionFind corners(mesh.num_faces() * 3);
  auto corner_of = [&](int face, int vertex) {
    for (int c = 0; c < 3; ++c)
      if (mesh.F(face, c) == vertex) return face * 3 + c;
    return -1;  // unreachable: the vertex is on the face by construction
  };
  for (std::size_t i = 0; i + 1 < uses.size(); ++i) {
    const EdgeUse& a = uses[i];
    const EdgeUse& b = uses[i + 1];
    if (a.low != b.low || a.high != b.high) continue;
    for (const int vertex : {a.low, a.high}) {
      corners.unite(corner_of(a.face, vertex), corner_of(b.face, vertex));
    }
  }
  std::vector<std::pair<int, int>> vertex_fans;  // (vertex, fan root)
  vertex_fans.reserve(static_cast<std::size_t>(corners.size()));
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) vertex_fans.emplace_back(mesh.F(f, c), corners.find(f * 3 + c));
  std::sort(vertex_fans.begin(), vertex_fans.end());
  vertex_fans.erase(std::unique(vertex_fans.begin(), vertex_fans.end()), vertex_fans.end());
  for (std::size_t i = 0; i < vertex_fans.size();) {
    std::size_t end = i;
    while (end < vertex_fans.size() && vertex_fans[end].first == vertex_fans[i].first) ++end;
    if (end - i > 1)
      throw MeshError(source, "non-manifold vertex " + std::to_string(vertex_fans[i].first) +
                                  ": its faces form " + std::to_string(end - i) + " separate fans");
    i = end;
  }
}

void remove_unreferenced_vertices(TriMesh& mesh, const std::string& source, ValidationReport& report) {
  std::vector<char> referenced(static_cast<std::size_t>(mesh.num_vertices()), 0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) referenced[static_cast<std::size_t>(mesh.F(f, c))] = 1;
  std::vector<int> kept;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (referenced[static_cast<std::size_t>(v)]) kept.push_back(v);
  const int removed = mesh.num_vertices() - static_cast<int>(kept.size());
  if (removed == 0) return;
  mesh = submesh(mesh, kept);
  report.kept_vertices = std::move(kept);
  report.removed_unreferenced_vertices = removed;
  report.warnings.push_back(source + ": removed " + std::to_string(removed) + " unreferenced vertices");
}

void handle_components(TriMesh& mesh, const std::string& source, ComponentPolicy policy,
                       ValidationReport& report) {
  int count = 0;
  const std::vector<int> component = connected_components(mesh, &count);
  report.component_count = count;
  if (count <= 1) return;
  if (policy == ComponentPolicy::refuse)
    throw MeshError(
        source, "mesh has " + std::to_string(count) + " connected components (component policy 'refuse')");

  const Eigen::VectorXd areas = face_areas(mesh);
  std::vector<double> component_area(static_cast<std::size_t>(count), 0.0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    component_area[static_cast<std::size_t>(component[static_cast<std::size_t>(mesh.F(f, 0))])] += areas(f);
  int largest = 0;
  for (int c = 1; c < count; ++c)  // strict '>' keeps the lower id on ties
    if (component_area[static_cast<std::size_t>(c)] > component_area[static_cast<std::size_t>(largest)])
      largest = c;

  std::vector<int> kept;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (component[static_cast<std::size_t>(v)] == largest) kept.push_back(v);
  TriMesh kept_mesh = submesh(mesh, kept);
  for (int& v : kept) v = report.kept_vertices[static_cast<std::size_t>(v)];  // back to input numbering
  report.kept_vertices = std::move(kept);
  report.removed_component_vertices = mesh.num_vertices() - kept_mesh.num_vertices();
  report.removed_component_faces = mesh.num_faces() - kept_mesh.num_faces();
  report.warnings.push_back(
      source + ": kept the largest of " + std::to_string(count) + " connected components (area " +
      format_double(component_area[static_cast<std::size_t>(largest)]) + " of " + format_double(areas.sum()) +
      "), removed " + std::to_string(report.removed_component_vertices) + " vertices and " +
      std::to_string(report.removed_component_faces) + " faces");
  mesh = std::move(kept_mesh);
}

}  // namespace

ValidationReport validate_mesh(TriMesh& mesh, const std::string& source, const ValidationOptions& options) {
  if (mesh.num_vertices() == 0 || mesh.num_faces() == 0)
    throw MeshError(source, "empty mesh (" + std::to_string(mesh.num_vertices()) + " vertices, " +
                                std::to_string(mesh.num_faces()) + " faces)");
  check_coordinates_and_indices(mesh, source);
  check_duplicate_faces(mesh, source);
  check_degenerate_faces(mesh, source, options.degenerate_area_fraction);
  check_manifold(mesh, source);

  ValidationReport report;
  report.kept_vertices.resize(static_cast<std::size_t>(mesh.num_vertices()));
  std::iota(report.kept_vertices.begin(), report.kept_vertices.end(), 0);
  remove_unreferenced_vertices(mesh, source, report);
  handle_components(mesh, source, options.components, report);
  return report;
}

}  // namespace pr

#include "diagnostics/mesh_quality.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "core/errors.h"

namespace pr {

VertexQuality vertex_quality(const TriMesh& mesh) {
  const int n = mesh.num_vertices();
  if (n == 0 || mesh.num_faces() == 0) throw InvalidInputError("vertex_quality: empty mesh");
  // Undirected edges as (min, max) pairs, each counted once, for valence and edge statistics.
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(n));
  VertexQuality q;
  q.aspect_ratio = Vec::Zero(n);
  q.vertex_area = Vec::Zero(n);
  Vec incident_faces = Vec::Zero(n);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c)
      if (mesh.F(f, c) < 0 || mesh.F(f, c) >= n)
        throw InvalidInputError("vertex_quality: face " + std::to_string(f) + " has an out-of-range index");
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    if (!(area > 0)) throw InvalidInputError("vertex_quality: face " + std::to_string(f) + " has zero area");
    const double aspect = std::max({ab, bc, ca}) * (ab + bc + ca) / (4.0 * std::sqrt(3.0) * area);
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k), w = mesh.F(f, (k + 1) % 3);
      q.aspect_ratio[v] += aspect;
      q.vertex_area[v] += area / 3.0;
      incident_faces[v] += 1.0;
      neighbours[static_cast<std::size_t>(v)].push_back(w);
      neighbours[static_cast<std::size_t>(w)].push_back(v);
    }
  }
  q.valence_deviation = Vec::Zero(n);
  q.edge_length_cv = Vec::Zero(n);
  for (int v = 0; v < n; ++v) {
    auto& around = neighbours[static_cast<std::size_t>(v)];
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    if (around.empty()) continue;  // unreferenced vertex: no incident edge, all proxies stay 0
    q.aspect_ratio[v] /= incident_faces[v];
    q.valence_deviation[v] = std::abs(static_cast<double>(around.size()) - 6.0);
    double sum = 0, sum_sq = 0;
    for (int w : around) {
      const double length = (mesh.V.row(w) - mesh.V.row(v)).norm();
      sum += length;
      sum_sq += length * length;
    }
    const double count = static_cast<double>(around.size());
    const double mean = sum / count;
    const double variance = std::max(0.0, sum_sq / count - mean * mean);
    q.edge_length_cv[v] = mean > 0 ? std::sqrt(variance) / mean : 0.0;
  }
  return q;
}

const std::vector<std::string>& vertex_quality_names() {
  static const std::vector<std::string> names = {"valence_deviation", "edge_length_cv", "aspect_ratio",
                                                 "vertex_area"};
  return names;
}

const Vec& vertex_quality_column(const VertexQuality& quality, const std::string& name) {
  if (name == "valence_deviation") return quality.valence_deviation;
  if (name == "edge_length_cv") return quality.edge_length_cv;
  if (name == "aspect_ratio") return quality.aspect_ratio;
  if (name == "vertex_area") return quality.vertex_area;
  throw InvalidInputError("vertex_quality_column: unknown proxy '" + name + "'");
}

double pearson_correlation(const Vec& x, const Vec& y) {
  if (x.size() != y.size()) throw InvalidInputError("pearson_correlation: samples differ in length");
  if (x.size() < 2) throw InvalidInputError("pearson_correlation: needs at least two samples");
  const Vec dx = x.array() - x.mean();
  const Vec dy = y.array() - y.mean();
  const double sxx = dx.squaredNorm(), syy = dy.squaredNorm();
  // Relative threshold: a column constant up to round-off has no measurable linear relation.
  if (sxx <= 1e-24 * (1.0 + x.squaredNorm()) || syy <= 1e-24 * (1.0 + y.squaredNorm())) return 0.0;
  return dx.dot(dy) / std::sqrt(sxx * syy);
}

}  // namespace pr

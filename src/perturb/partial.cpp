// Partiality: cut the surface by a random plane, keeping a given fraction of its area.
#include <pcl/filters/plane_clipper3D.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "core/errors.h"
#include "core/rng.h"
#include "mesh/geometry.h"
#include "perturb/perturb.h"

namespace pr {
namespace {

int find_root(std::vector<int>& parent, int x) {
  while (parent[static_cast<std::size_t>(x)] != x) {
    parent[static_cast<std::size_t>(x)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    x = parent[static_cast<std::size_t>(x)];
  }
  return x;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
}

// Drops, at every pinch vertex (kept faces forming several fans around it, which a plane cut
// creates where it grazes the surface), all fans but the one of largest area. Returns whether
// any face was dropped; dropping can create new pinches, so the caller repeats.
bool drop_pinched_fans(const TriMesh& mesh, const Eigen::VectorXd& areas, std::vector<int>& faces) {
  const std::size_t n = faces.size();
  struct EdgeUse {
    int low, high, slot;
  };
  std::vector<EdgeUse> uses;
  uses.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(faces[i], c), b = mesh.F(faces[i], (c + 1) % 3);
      uses.push_back({std::min(a, b), std::max(a, b), static_cast<int>(i)});
    }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.low != y.low ? x.low < y.low : x.high != y.high ? x.high < y.high : x.slot < y.slot;
  });
  // Corners (slot, vertex) are united across each edge shared by two kept faces.
  std::vector<int> parent(3 * n);
  std::iota(parent.begin(), parent.end(), 0);
  auto corner = [&](int slot, int vertex) {
    for (int c = 0; c < 3; ++c)
      if (mesh.F(faces[static_cast<std::size_t>(slot)], c) == vertex) return 3 * slot + c;
    return -1;  // unreachable: the vertex is on the face by construction
  };
  for (std::size_t i = 0; i + 1 < uses.size(); ++i) {
    const EdgeUse& a = uses[i];
    const EdgeUse& b = uses[i + 1];
    if (a.low != b.low || a.high != b.high) continue;
    for (const int vertex : {a.low, a.high}) unite(parent, corner(a.slot, vertex), corner(b.slot, vertex));
  }
  // (vertex, fan root, slot) per corner; group by vertex, then by fan.
  struct CornerFan {
    int vertex, fan, slot;
  };
  std::vector<CornerFan> corners;
  corners.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      corners.push_back(
          {mesh.F(faces[i], c), find_root(parent, 3 * static_cast<int>(i) + c), static_cast<int>(i)});
  std::sort(corners.begin(), corners.end(), [](const CornerFan& x, const CornerFan& y) {
    return x.vertex != y.vertex ? x.vertex < y.vertex : x.fan != y.fan ? x.fan < y.fan : x.slot < y.slot;
  });
  std::vector<char> dropped(n, 0);
  bool any = false;
  for (std::size_t begin = 0; begin < corners.size();) {
    std::size_t end = begin;
    while (end < corners.size() && corners[end].vertex == corners[begin].vertex) ++end;
    if (corners[end - 1].fan != corners[begin].fan) {  // several fans at this vertex
      int best_fan = -1;
      double best_area = -1.0;
      for (std::size_t i = begin; i < end;) {
        std::size_t j = i;
        double fan_area = 0.0;
        for (; j < end && corners[j].fan == corners[i].fan; ++j)
          fan_area += areas(faces[static_cast<std::size_t>(corners[j].slot)]);
        if (fan_area > best_area) {  // strict: the lowest fan root wins ties
          best_area = fan_area;
          best_fan = corners[i].fan;
        }
        i = j;
      }
      for (std::size_t i = begin; i < end; ++i)
        if (corners[i].fan != best_fan) {
          dropped[static_cast<std::size_t>(corners[i].slot)] = 1;
          any = true;
        }
    }
    begin = end;
  }
  if (any) {
    std::vector<int> kept;
    for (std::size_t i = 0; i < n; ++i)
      if (!dropped[i]) kept.push_back(faces[i]);
    faces = std::move(kept);
  }
  return any;
}

// Faces with all three corners kept, pinch fans removed, then the largest component by area.
std::vector<int> kept_faces(const TriMesh& mesh, const Eigen::VectorXd& areas,
                            const std::vector<char>& vertex_kept) {
  std::vector<int> faces;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (vertex_kept[static_cast<std::size_t>(mesh.F(f, 0))] &&
        vertex_kept[static_cast<std::size_t>(mesh.F(f, 1))] &&
        vertex_kept[static_cast<std::size_t>(mesh.F(f, 2))])
      faces.push_back(f);
  for (int round = 0; round < 1000 && drop_pinched_fans(mesh, areas, faces); ++round) {
  }
  if (faces.empty()) return faces;
  // Largest component through shared vertices (no pinches left, so it equals edge connectivity).
  std::vector<int> parent(static_cast<std::size_t>(mesh.num_vertices()));
  std::iota(parent.begin(), parent.end(), 0);
  for (const int f : faces) {
    unite(parent, mesh.F(f, 0), mesh.F(f, 1));
    unite(parent, mesh.F(f, 0), mesh.F(f, 2));
  }
  std::vector<double> component_area(static_cast<std::size_t>(mesh.num_vertices()), 0.0);
  for (const int f : faces)
    component_area[static_cast<std::size_t>(find_root(parent, mesh.F(f, 0)))] += areas(f);
  const auto largest = static_cast<int>(std::max_element(component_area.begin(), component_area.end()) -
                                        component_area.begin());
  std::vector<int> result;
  for (const int f : faces)
    if (find_root(parent, mesh.F(f, 0)) == largest) result.push_back(f);
  return result;
}

}  // namespace

TriMesh cut_to_area_fraction(const TriMesh& mesh, double kept_area_fraction, std::uint64_t seed,
                             int bisection_steps) {
  const Eigen::VectorXd areas = face_areas(mesh);
  const double target_area = kept_area_fraction * areas.sum();

  // Uniform direction on the sphere: a normalised standard Gaussian 3-vector.
  Rng rng(seed);
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  while (normal.norm() < 1e-12) normal = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  normal.normalize();

  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.resize(static_cast<std::size_t>(mesh.num_vertices()));
  for (int v = 0; v < mesh.num_vertices(); ++v)
    cloud[static_cast<std::size_t>(v)] = pcl::PointXYZ(
        static_cast<float>(mesh.V(v, 0)), static_cast<float>(mesh.V(v, 1)), static_cast<float>(mesh.V(v, 2)));
  const Eigen::Vector3f normal_f = normal.cast<float>();

  // The kept half-space is {x : normal·x <= offset}; PlaneClipper3D keeps a·x + d >= 0, so the
  // plane is (-normal, offset). Returns the kept faces and their area.
  auto cut = [&](double offset, std::vector<int>& faces) {
    const pcl::PlaneClipper3D<pcl::PointXYZ> clipper(
        Eigen::Vector4f(-normal_f.x(), -normal_f.y(), -normal_f.z(), static_cast<float>(offset)));
    pcl::Indices inside;
    clipper.clipPointCloud3D(cloud, inside);
    std::vector<char> vertex_kept(static_cast<std::size_t>(mesh.num_vertices()), 0);
    for (const auto i : inside) vertex_kept[static_cast<std::size_t>(i)] = 1;
    faces = kept_faces(mesh, areas, vertex_kept);
    double area = 0.0;
    for (const int f : faces) area += areas(f);
    return area;
  };

  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& p : cloud) {
    const double projection = normal_f.dot(p.getVector3fMap());
    lo = std::min(lo, projection);
    hi = std::max(hi, projection);
  }
  const double margin = 1e-6 * (hi - lo) + 1e-12;
  lo -= margin;  // nothing kept
  hi += margin;  // everything kept
  std::vector<int> lo_faces, hi_faces;
  double lo_area = 0.0, hi_area = cut(hi, hi_faces);
  // Kept area grows with the offset (up to component switches); bisect the bracket around the target.
  for (int step = 0; step < bisection_steps; ++step) {
    const double mid = 0.5 * (lo + hi);
    // The clipper works in float: once the bracket is one float wide, further halvings change nothing.
    if (static_cast<float>(mid) == static_cast<float>(lo) ||
        static_cast<float>(mid) == static_cast<float>(hi))
      break;
    std::vector<int> faces;
    const double area = cut(mid, faces);
    if (area < target_area) {
      lo = mid;
      lo_area = area;
      lo_faces = std::move(faces);
    } else {
      hi = mid;
      hi_area = area;
      hi_faces = std::move(faces);
    }
  }
  const bool take_lo = !lo_faces.empty() && target_area - lo_area < hi_area - target_area;
  const std::vector<int>& faces = take_lo ? lo_faces : hi_faces;

  // Not submesh(): dropped pinch fans can have all corners kept, so the face list is rebuilt from
  // the kept faces themselves (vertices and faces in input order).
  std::vector<int> new_index(static_cast<std::size_t>(mesh.num_vertices()), -1);
  for (const int f : faces)
    for (int c = 0; c < 3; ++c) new_index[static_cast<std::size_t>(mesh.F(f, c))] = 0;
  TriMesh out;
  int count = 0;
  for (auto& index : new_index)
    if (index == 0) index = count++;
  out.V.resize(count, 3);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (new_index[static_cast<std::size_t>(v)] >= 0)
      out.V.row(new_index[static_cast<std::size_t>(v)]) = mesh.V.row(v);
  std::vector<int> sorted_faces = faces;
  std::sort(sorted_faces.begin(), sorted_faces.end());  // input face order
  out.F.resize(static_cast<Eigen::Index>(sorted_faces.size()), 3);
  for (std::size_t i = 0; i < sorted_faces.size(); ++i)
    for (int c = 0; c < 3; ++c)
      out.F(static_cast<Eigen::Index>(i), c) =
          new_index[static_cast<std::size_t>(mesh.F(sorted_faces[i], c))];
  return out;
}

}  // namespace pr

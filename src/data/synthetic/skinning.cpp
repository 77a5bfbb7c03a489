// Class templates (meshed skeletons with skinning weights and side labels), subjects (per-bone
// proportions), per-shape nuisance (girth, length, bumps) and poses by linear blend skinning.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "core/errors.h"
#include "data/synthetic/internal.h"
#include "mesh/geometry.h"
#include "mesh/validate.h"

namespace pr::synthetic_detail {

SkinWeights skinning_weights(const Skeleton& skeleton, const TriMesh& mesh) {
  // Smooth weights from the part distance fields: a part whose surface passes through the vertex
  // gets weight 1, decaying over about a third of the part's thickness outside it.
  SkinWeights weights;
  weights.per_vertex.resize(static_cast<std::size_t>(mesh.num_vertices()));
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Vector3d p = mesh.V.row(v).transpose();
    std::vector<std::pair<int, double>> list;
    double total = 0;
    for (std::size_t i = 0; i < skeleton.parts.size(); ++i) {
      const Part& part = skeleton.parts[i];
      const double d = std::max(part_sdf(part, p), 0.0) / (0.35 * part_thickness(part));
      const double w = std::exp(-d);
      if (w > 1e-4) {
        list.emplace_back(static_cast<int>(i), w);
        total += w;
      }
    }
    if (list.empty())
      throw NumericalError("synthetic: vertex " + std::to_string(v) + " of " + skeleton.name +
                           " has no skinning weight");
    for (auto& entry : list) entry.second /= total;
    weights.per_vertex[static_cast<std::size_t>(v)] = std::move(list);
  }
  return weights;
}

std::vector<std::pair<int, int>> edge_list(const TriMesh& mesh) {
  const Eigen::MatrixX2i edges = unique_edges(mesh);
  std::vector<std::pair<int, int>> out(static_cast<std::size_t>(edges.rows()));
  for (Eigen::Index e = 0; e < edges.rows(); ++e)
    out[static_cast<std::size_t>(e)] = {edges(e, 0), edges(e, 1)};
  return out;
}

// Closed = every undirected edge is shared by exactly two faces.
void require_closed(const TriMesh& mesh, const std::string& source) {
  std::map<std::pair<int, int>, int> count;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [edge, n] : count)
    if (n != 2)
      throw MeshError(source, "edge (" + std::to_string(edge.first) + ", " + std::to_string(edge.second) +
                                  ") is shared by " + std::to_string(n) +
                                  " faces, expected a closed surface");
}

// validate_mesh without any clean-up allowed: the generator must produce a usable mesh as is.
void require_valid(const TriMesh& mesh, const std::string& source) {
  TriMesh copy = mesh;
  ValidationOptions options;
  options.components = ComponentPolicy::refuse;
  const ValidationReport report = validate_mesh(copy, source, options);
  if (report.removed_unreferenced_vertices > 0 || copy.num_vertices() != mesh.num_vertices())
    throw MeshError(source, "generator left unreferenced vertices");
  require_closed(mesh, source);
}

double target_edge(const SyntheticOptions& options) {
  return options.target_edge_length > 0 ? options.target_edge_length : kDefaultTargetEdge;
}

// CGAL surface mesh of the skeleton's implicit surface, finer than `edge_fraction` (the
// area-normalised edge length the caller will remesh to) so remeshing projects onto an
// accurate surface. Its scale comes from the summed part areas (an overestimate, overlaps count
// twice); callers take the remeshing target from the area actually meshed.
TriMesh mesh_skeleton_dense(const Skeleton& skeleton, double edge_fraction, std::uint64_t seed) {
  const Bounds bounds = skeleton_bounds(skeleton);
  const Vector3d inside = skeleton.parts[0].ellipsoid ? skeleton.parts[0].a : skeleton.parts[0].pivot;
  double radius = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vector3d p((corner & 1) ? bounds.hi.x() : bounds.lo.x(),
                     (corner & 2) ? bounds.hi.y() : bounds.lo.y(),
                     (corner & 4) ? bounds.hi.z() : bounds.lo.z());
    radius = std::max(radius, (p - inside).norm());
  }
  const synthetic_detail::SignedDistance sdf = [&skeleton](const Vector3d& p) {
    return skeleton_sdf(skeleton, p);
  };
  ImplicitMeshingOptions mesher;
  mesher.inside_point = inside;
  mesher.bounding_radius = radius * 1.05;
  mesher.facet_size = 0.7 * edge_fraction * std::sqrt(summed_part_area(skeleton));
  mesher.facet_distance = 0.07 * mesher.facet_size;
  mesher.seed = seed;
  return synthetic_detail::mesh_implicit_surface(sdf, mesher);
}

ClassTemplate build_template(Skeleton skeleton, const SyntheticOptions& options, std::uint64_t seed) {
  const TriMesh dense = mesh_skeleton_dense(skeleton, target_edge(options), seed);
  const double edge = target_edge(options) * std::sqrt(surface_area(dense));
  ClassTemplate result;
  result.rest = synthetic_detail::isotropic_remesh(dense, edge, kRemeshIterations);
  require_valid(result.rest, "synthetic template '" + skeleton.name + "'");
  result.weights = skinning_weights(skeleton, result.rest);
  result.mean_edge = mean_edge_length(result.rest);
  result.rest_area = surface_area(result.rest);
  result.thickness.assign(static_cast<std::size_t>(result.rest.num_vertices()), 0.0);
  for (std::size_t v = 0; v < result.thickness.size(); ++v)
    for (const auto& [i, w] : result.weights.per_vertex[v])
      result.thickness[v] += w * part_thickness(skeleton.parts[static_cast<std::size_t>(i)]);
  // Side from the rest-pose lateral coordinate; the skeletons are symmetric about x = 0.
  const double band = 0.75 * result.mean_edge;
  result.side.resize(static_cast<std::size_t>(result.rest.num_vertices()));
  for (int v = 0; v < result.rest.num_vertices(); ++v) {
    const double x = result.rest.V(v, 0);
    result.side[static_cast<std::size_t>(v)] = x > band ? 1 : (x < -band ? -1 : 0);
  }
  result.skeleton = std::move(skeleton);
  return result;
}

// Per-shape non-isometric nuisance (real scans: muscles flex, soft tissue and skin stretch with
// the pose): independent per group and per shape, girth 1 ± n and bone length 1 ± 0.4 n,
// multiplied onto the subject's own proportions.
Proportions with_nuisance(Proportions proportions, double nuisance, Rng& rng) {
  for (std::size_t g = 0; g < proportions.along.size(); ++g) {
    proportions.radial[g] *= 1.0 + nuisance * rng.uniform(-1, 1);
    proportions.along[g] *= 1.0 + 0.4 * nuisance * rng.uniform(-1, 1);
  }
  return proportions;
}

Subject make_subject(const Skeleton& skeleton, const Proportions& proportions) {
  Subject subject;
  const std::size_t n = skeleton.parts.size();
  subject.pivot.resize(n);
  subject.stretch.resize(n);
  subject.rest_pivot.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Part& part = skeleton.parts[i];
    const auto g = static_cast<std::size_t>(part.group);
    subject.stretch[i] = part_axis_scaling(part, proportions.along[g], proportions.radial[g]);
    subject.rest_pivot[i] = part.pivot;
    if (part.parent < 0) {
      subject.pivot[i] = part.pivot;
    } else {
      // The child's pivot rides on its parent's deformation, so the skeleton stays connected.
      const auto p = static_cast<std::size_t>(part.parent);
      subject.pivot[i] = subject.pivot[p] + subject.stretch[p] * (part.pivot - subject.rest_pivot[p]);
    }
  }
  return subject;
}

TriMesh apply_subject(const ClassTemplate& tpl, const Subject& subject) {
  TriMesh mesh = tpl.rest;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Vector3d x = tpl.rest.V.row(v).transpose();
    Vector3d y = Vector3d::Zero();
    for (const auto& [i, w] : tpl.weights.per_vertex[static_cast<std::size_t>(v)]) {
      const auto k = static_cast<std::size_t>(i);
      y += w * (subject.pivot[k] + subject.stretch[k] * (x - subject.rest_pivot[k]));
    }
    mesh.V.row(v) = y.transpose();
  }
  return mesh;
}

PoseParameters random_pose(const Skeleton& skeleton, Rng& rng) {
  PoseParameters pose(skeleton.parts.size());
  for (std::size_t i = 0; i < skeleton.parts.size(); ++i)
    for (std::size_t j = 0; j < skeleton.parts[i].joints.size(); ++j) pose[i].push_back(rng.uniform());
  return pose;
}

PoseParameters jitter_pose(PoseParameters pose, double jitter, Rng& rng) {
  for (auto& joint : pose)
    for (double& t : joint) t = std::clamp(t + jitter * rng.uniform(-1, 1), 0.0, 1.0);
  return pose;
}

TriMesh apply_pose(const TriMesh& subject_mesh, const ClassTemplate& tpl, const Subject& subject,
                   const PoseParameters& pose, double pose_scale) {
  const Skeleton& skeleton = tpl.skeleton;
  const std::size_t n = skeleton.parts.size();
  std::vector<Matrix3d> rotation(n);
  std::vector<Vector3d> posed_pivot(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Part& part = skeleton.parts[i];
    Matrix3d local = Matrix3d::Identity();
    for (std::size_t j = 0; j < part.joints.size(); ++j) {
      const JointAxis& joint = part.joints[j];
      // Interpolate inside the range, then scale about the rest angle 0 (pose_variation).
      const double degrees = pose_scale * (joint.lo_deg + pose[i][j] * (joint.hi_deg - joint.lo_deg));
      local = local * Eigen::AngleAxisd(radians(degrees), joint.axis.normalized()).toRotationMatrix();
    }
    if (part.parent < 0) {
      rotation[i] = local;
      posed_pivot[i] = subject.pivot[i];
    } else {
      const auto p = static_cast<std::size_t>(part.parent);
      rotation[i] = rotation[p] * local;
      posed_pivot[i] = posed_pivot[p] + rotation[p] * (subject.pivot[i] - subject.pivot[p]);
    }
  }
  TriMesh mesh = subject_mesh;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Vector3d x = subject_mesh.V.row(v).transpose();
    Vector3d y = Vector3d::Zero();
    for (const auto& [i, w] : tpl.weights.per_vertex[static_cast<std::size_t>(v)]) {
      const auto k = static_cast<std::size_t>(i);
      y += w * (posed_pivot[k] + rotation[k] * (x - subject.pivot[k]));
    }
    mesh.V.row(v) = y.transpose();
  }
  return mesh;
}

double edge_distortion(const TriMesh& posed, const TriMesh& rest,
                       const std::vector<std::pair<int, int>>& edges) {
  double total = 0;
  for (const auto& [a, b] : edges) {
    const double l0 = (rest.V.row(a) - rest.V.row(b)).norm();
    const double l = (posed.V.row(a) - posed.V.row(b)).norm();
    total += std::abs(l - l0) / l0;
  }
  return edges.empty() ? 0.0 : total / static_cast<double>(edges.size());
}

Eigen::MatrixX3d vertex_normals(const TriMesh& mesh) {
  Eigen::MatrixX3d normals = Eigen::MatrixX3d::Zero(mesh.num_vertices(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const Vector3d n = (b - a).cross(c - a);  // area-weighted
    for (int k = 0; k < 3; ++k) normals.row(mesh.F(f, k)) += n.transpose();
  }
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double len = normals.row(v).norm();
    if (len > 0) normals.row(v) /= len;
  }
  return normals;
}

// Tiny deterministic displacement along the normal, so shapes are not piecewise-identical.
void add_normal_noise(TriMesh& mesh, double amplitude, Rng& rng) {
  if (amplitude <= 0) return;
  const Eigen::MatrixX3d normals = vertex_normals(mesh);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    mesh.V.row(v) += amplitude * rng.uniform(-1, 1) * normals.row(v);
}

// Smooth low-frequency bumps (bulging or flattened soft tissue): kBumps Gaussian blobs centred
// on random template vertices, width kBumpWidth·sqrt(template area) measured on the rest
// template (so a bump stays on its body part), height up to `nuisance` times the local part
// thickness, displaced along the normal. Applied to the reproportioned shape before posing.
constexpr int kBumps = 12;
constexpr double kBumpWidth = 0.06;

void add_bumps(TriMesh& mesh, const ClassTemplate& tpl, double nuisance, Rng& rng) {
  if (nuisance <= 0) return;
  const int n = tpl.rest.num_vertices();
  const double sigma = kBumpWidth * std::sqrt(tpl.rest_area);
  std::vector<Vector3d> centre(kBumps);
  std::vector<double> height(kBumps);
  for (int k = 0; k < kBumps; ++k) {
    const auto v = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(n)));
    centre[static_cast<std::size_t>(k)] = tpl.rest.V.row(v).transpose();
    height[static_cast<std::size_t>(k)] =
        nuisance * tpl.thickness[static_cast<std::size_t>(v)] * rng.uniform(-1, 1);
  }
  const Eigen::MatrixX3d normals = vertex_normals(mesh);
  for (int v = 0; v < n; ++v) {
    const Vector3d x = tpl.rest.V.row(v).transpose();
    double offset = 0;
    for (int k = 0; k < kBumps; ++k)
      offset += height[static_cast<std::size_t>(k)] *
                std::exp(-(x - centre[static_cast<std::size_t>(k)]).squaredNorm() / (2 * sigma * sigma));
    mesh.V.row(v) += offset * normals.row(v);
  }
}

}  // namespace pr::synthetic_detail

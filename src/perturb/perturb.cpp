// Entry point of the robustness perturbations: severity checks, identity shortcut, dispatch, and
// the final validation every perturbed mesh goes through.
#include "perturb/perturb.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>  // cross()

#include "core/errors.h"
#include "core/log.h"
#include "mesh/geometry.h"
#include "mesh/validate.h"

namespace pr {
namespace {

constexpr PerturbationKind kAllKinds[] = {PerturbationKind::partial, PerturbationKind::decimation,
                                          PerturbationKind::remeshing, PerturbationKind::noise};

std::string format_severity(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

std::string describe(const Perturbation& p) {
  return "perturbation " + to_string(p.kind) + "(" + format_severity(p.severity) + ")";
}

// partial/decimation: a kept fraction in (0, 1]; remeshing/noise: a finite non-negative scale.
void check_severity(const Perturbation& p) {
  const double s = p.severity;
  const bool fraction = p.kind == PerturbationKind::partial || p.kind == PerturbationKind::decimation;
  const bool valid = fraction ? (s > 0.0 && s <= 1.0) : (std::isfinite(s) && s >= 0.0);  // NaN fails both
  if (!valid)
    throw InvalidInputError("perturbation '" + to_string(p.kind) + "': severity " + format_severity(s) +
                            " is outside " + (fraction ? "(0, 1]" : "[0, inf)"));
}

}  // namespace

std::string to_string(PerturbationKind kind) {
  switch (kind) {
    case PerturbationKind::partial:
      return "partial";
    case PerturbationKind::decimation:
      return "decimation";
    case PerturbationKind::remeshing:
      return "remeshing";
    case PerturbationKind::noise:
      return "noise";
  }
  return "unknown";
}

PerturbationKind perturbation_kind_from_string(const std::string& name) {
  std::string valid;
  for (const PerturbationKind kind : kAllKinds) {
    if (name == to_string(kind)) return kind;
    valid += (valid.empty() ? "" : ", ") + to_string(kind);
  }
  throw InvalidInputError("unknown perturbation '" + name + "' (valid: " + valid + ")");
}

double identity_severity(PerturbationKind kind) {
  switch (kind) {
    case PerturbationKind::partial:
    case PerturbationKind::decimation:
      return 1.0;
    case PerturbationKind::remeshing:
    case PerturbationKind::noise:
      return 0.0;
  }
  return 0.0;
}

std::string severity_meaning(PerturbationKind kind) {
  switch (kind) {
    case PerturbationKind::partial:
      return "fraction of surface area kept after a random-plane cut (largest component); 1 = identity";
    case PerturbationKind::decimation:
      return "fraction of vertices kept by quadric edge-collapse decimation; 1 = identity";
    case PerturbationKind::remeshing:
      return "isotropic remeshing to target edge length (1 + s) x input mean edge length, 3 iterations; 0 = "
             "identity";
    case PerturbationKind::noise:
      return "Gaussian displacement along vertex normals, sigma = s x bounding-box diagonal; 0 = identity";
  }
  return "";
}

double bounding_box_diagonal(const TriMesh& mesh) {
  if (mesh.num_vertices() == 0) return 0.0;
  return (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
}

Eigen::MatrixX3d area_weighted_vertex_normals(const TriMesh& mesh) {
  Eigen::MatrixX3d normals = Eigen::MatrixX3d::Zero(mesh.num_vertices(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                             c = mesh.V.row(mesh.F(f, 2));
    const Eigen::RowVector3d twice_area_normal =
        (b - a).cross(c - a);  // length = 2·area: area weighting for free
    for (int k = 0; k < 3; ++k) normals.row(mesh.F(f, k)) += twice_area_normal;
  }
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double length = normals.row(v).norm();
    if (length > 0.0) normals.row(v) /= length;
  }
  return normals;
}

TriMesh apply_perturbations(const TriMesh& mesh, const std::vector<Perturbation>& steps,
                            const PerturbationOptions& options) {
  TriMesh out = mesh;
  for (const Perturbation& step : steps) out = apply_perturbation(out, step, options);
  return out;
}

TriMesh apply_perturbation(const TriMesh& mesh, const Perturbation& perturbation,
                           const PerturbationOptions& options) {
  check_severity(perturbation);
  if (perturbation.severity == identity_severity(perturbation.kind)) return mesh;
  const std::string source = describe(perturbation);
  if (mesh.num_vertices() == 0 || mesh.num_faces() == 0) throw MeshError(source, "empty input mesh");

  const double s = perturbation.severity;
  TriMesh out;
  switch (perturbation.kind) {
    case PerturbationKind::partial:
      out = cut_to_area_fraction(mesh, s, perturbation.seed, options.partial_bisection_steps);
      break;
    case PerturbationKind::decimation: {
      const int target = static_cast<int>(std::lround(s * mesh.num_vertices()));
      if (target < 4)
        throw MeshError(source, "target of " + std::to_string(target) + " vertices (from " +
                                    std::to_string(mesh.num_vertices()) + ") is too small for a surface");
      out = target >= mesh.num_vertices() ? mesh : decimate_to_vertex_count(mesh, target);
      break;
    }
    case PerturbationKind::remeshing:
      out = remesh_isotropic(mesh, (1.0 + s) * mean_edge_length(mesh), options.remeshing_iterations);
      break;
    case PerturbationKind::noise:
      out = displace_along_normals(mesh, s * bounding_box_diagonal(mesh), perturbation.seed, options);
      break;
  }
  if (out.num_vertices() == 0 || out.num_faces() == 0)
    throw MeshError(source, "the perturbation left an empty mesh");
  // keep_largest: a split mesh keeps its largest component; clean-ups are expected, so info, not warnings.
  const ValidationReport report = validate_mesh(out, source, ValidationOptions{});
  for (const std::string& line : report.warnings) log_info(line);
  return out;
}

}  // namespace pr

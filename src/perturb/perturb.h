#pragma once
// Mesh perturbations of the paper's robustness protocol ("Robustness protocol",
// tab:robustness-fixed, tab:robustness-full-grid): partiality, decimation, remeshing, noise, each
// with one scalar severity. Severities of the paper's grid: partial 0.6/0.8, decimation 0.6/0.8,
// remeshing 0.2/0.4, noise 0.01/0.02/0.05.
//
// What a severity means (severity_meaning() returns the same text, one line, for configs/records):
//  - partial    s in (0, 1]: fraction of the surface AREA kept. The mesh is cut by a plane with a
//               random normal (uniform on the sphere, from Rng(seed)); the plane's offset is
//               bisected until the kept part (faces whose three corners are on the kept side, the
//               largest connected component of them) has area s * total area. Area rather than a
//               vertex count, because area does not depend on the sampling density of the shape.
//               Identity: s = 1.
//  - decimation s in (0, 1]: fraction of the VERTICES kept. Quadric-error edge collapses (OpenMesh
//               Decimater + ModQuadric, with ModNormalFlipping so no triangle folds over) down to
//               round(s * #V) vertices. A vertex ratio, because decimation is a change of sampling
//               density at fixed shape. Identity: s = 1. Deterministic; the seed is unused.
//  - remeshing  s >= 0: isotropic remeshing (CGAL::Polygon_mesh_processing::isotropic_remeshing,
//               3 iterations, nothing protected) to a target edge length of (1 + s) * the input's
//               mean edge length. Relative to the input's own resolution, so s = 0.2 / 0.4 mean a
//               re-triangulated mesh about 1.2x / 1.4x coarser in edge length for every shape,
//               whatever its scale or original density: the sampling stays comparable and only the
//               triangulation (connectivity, vertex placement) changes. Identity: s = 0.
//               Deterministic; the seed is unused.
//  - noise      s >= 0: Gaussian displacement of every vertex along its unit normal,
//               sigma = s * bounding-box diagonal (the usual convention of robustness benchmarks:
//               scale-free, comparable across datasets). Normals are estimated by PCL
//               (pcl::NormalEstimation, k = 12 nearest vertices, a PCA plane fit) and oriented to
//               agree with the mesh's area-weighted vertex normals, so the sign is deterministic;
//               draws are Rng(seed).normal() in vertex order. Connectivity is unchanged.
//               Identity: s = 0.
//
// Every non-identity result is validated like an input mesh (mesh/validate.h, keep_largest): the
// largest connected component is kept if the operation split the mesh, unreferenced vertices are
// removed, and a degenerate result throws MeshError. Everything is single-threaded and drawn from
// pr::Rng, so results depend only on (mesh, perturbation) and never on the thread count.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/rng.h"
#include "mesh/trimesh.h"

namespace pr {

enum class PerturbationKind { partial, decimation, remeshing, noise };

std::string to_string(PerturbationKind kind);
// Throws InvalidInputError naming the valid names ("partial, decimation, remeshing, noise").
PerturbationKind perturbation_kind_from_string(const std::string& name);

struct Perturbation {
  PerturbationKind kind;
  double severity;
  std::uint64_t seed = kDefaultSeed;  // used by partial (plane normal) and noise (displacements)
  // The robustness path (Workspace::perturbed_mesh) re-centres and rescales every perturbed mesh to
  // unit area like an input; false keeps it in the clean shape's frame (a path that loses the
  // per-shape normalisation: a candidate reading of the paper's drops, `perturbed_scale: none`).
  bool rescale_to_unit_area = true;
};

// The severity at which the perturbation is the identity: partial 1, decimation 1, remeshing 0, noise 0.
double identity_severity(PerturbationKind kind);

// One line saying what a severity of this kind means (see the header comment), for configs/records.
std::string severity_meaning(PerturbationKind kind);

// Knobs that are fixed by the protocol; the defaults are the published ones.
enum class NoiseNormals {
  pcl_knn,             // pcl::NormalEstimation on the k nearest vertices, oriented by the mesh normals
  mesh_area_weighted,  // area-weighted average of the incident face normals
};

struct PerturbationOptions {
  int remeshing_iterations = 3;
  int noise_normal_neighbours = 12;  // k of the PCL normal estimation
  NoiseNormals noise_normals = NoiseNormals::pcl_knn;
  int partial_bisection_steps =
      60;  // max offset halvings; stops earlier at float resolution (PCL clips in float)
};

// Returns the perturbed mesh, validated (see above). At identity_severity() it returns the input
// unchanged (bitwise, no validation). Throws InvalidInputError for a severity outside the valid
// range (NaN, negative, > 1 for partial/decimation, infinite), MeshError if the result is degenerate.
TriMesh apply_perturbation(const TriMesh& mesh, const Perturbation& perturbation,
                           const PerturbationOptions& options = {});
// A composite perturbation: the steps applied in order, each to the previous result (e.g. a tiny
// noise jitter before a decimation, so the collapse order differs between shapes). Identity steps
// leave the mesh unchanged; each step is validated as above.
TriMesh apply_perturbations(const TriMesh& mesh, const std::vector<Perturbation>& steps,
                            const PerturbationOptions& options = {});

// ---- Building blocks (used by apply_perturbation; exposed for tests and diagnostics) ----

double bounding_box_diagonal(const TriMesh& mesh);
// Unit area-weighted vertex normals (zero rows for vertices whose incident normals cancel).
Eigen::MatrixX3d area_weighted_vertex_normals(const TriMesh& mesh);
// The unit normals the noise perturbation displaces along (one row per vertex).
Eigen::MatrixX3d noise_normals(const TriMesh& mesh, const PerturbationOptions& options = {});

// The raw operations: no severity check, no identity shortcut, no final validation.
TriMesh cut_to_area_fraction(const TriMesh& mesh, double kept_area_fraction, std::uint64_t seed,
                             int bisection_steps);
TriMesh decimate_to_vertex_count(const TriMesh& mesh, int target_vertices);
TriMesh remesh_isotropic(const TriMesh& mesh, double target_edge_length, int iterations);
TriMesh displace_along_normals(const TriMesh& mesh, double sigma, std::uint64_t seed,
                               const PerturbationOptions& options = {});

}  // namespace pr

#pragma once
// The built-in synthetic benchmark: articulated, closed surfaces built from skeletons, generated
// deterministically (same options → byte-identical files) and cached after the first run.
// Two views, mirroring the paper's two main benchmarks:
//   synth_faust_reg: one humanoid class, 10 subjects × 10 poses, one shared template topology,
//                    labels = subject, exact ground-truth correspondence (identity).
//   synth_tosca:     11 classes (8 limb structures, with near-duplicates like TOSCA's three
//                    humans and dog/wolf), 80 shapes, each independently remeshed (varying vertex
//                    counts), labels = class, ground truth by projection onto the class template.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mesh/trimesh.h"

namespace pr {

struct SyntheticOptions {
  std::uint64_t seed = 13;
  double target_edge_length =
      0.0;  // area-normalised units; 0 = default 0.02 (about 3,400 vertices per shape)
  int faust_subjects = 10;
  int faust_poses = 10;
  int tosca_shapes = 80;
  // Variation levels (defaults chosen so retrieval is neither trivial nor hopeless; tunable).
  // Real FAUST subjects differ subtly while each scan carries non-isometric pose nuisance, and
  // real TOSCA has near-duplicate classes; the defaults mimic both (see synthetic/skeletons.cpp).
  double subject_variation =
      0.10;  // synth_faust_reg subjects: per-bone length 1 ± v; limb girth 1 ± 0.6 v, global girth 1 ± 0.5 v
  double shape_nuisance =
      0.06;  // per shape and bone group: girth 1 ± n, length 1 ± 0.4 n; smooth bumps up to n·thickness
  double tosca_shape_variation =
      0.04;  // synth_tosca: per-shape build spread within a class (same scheme as subject_variation)
  double tosca_variant_variation =
      0.07;  // synth_tosca: class-level build separating human_a/b/c (TOSCA's three humans)
  double pose_variation = 1.0;        // scales every joint's maximum rotation angle
  double pose_subject_jitter = 0.15;  // per-subject deviation from a shared pose (fraction of the range)
  double noise_fraction = 0.002;      // normal noise amplitude, fraction of the mean edge length
  double tosca_edge_jitter = 0.2;     // synth_tosca target edge length drawn in (1 ± jitter)·target
  // For checking the ground truth: also write posed/<id>.off, the posed class template of each
  // synth_tosca shape in that shape's normalised frame (same topology as the class template).
  bool write_posed_templates = false;
};

struct SyntheticSummary {
  std::string view;
  int shapes = 0;
  int classes = 0;  // distinct labels (subjects for synth_faust_reg)
  double mean_vertices = 0;
  // Mean over shapes of mean_e |l_pose − l_rest| / l_rest, posed (with its per-shape nuisance) vs.
  // the same subject at rest without nuisance, on the template topology (before noise, remeshing
  // and normalisation): articulation plus the non-isometric nuisance.
  double mean_edge_length_distortion = 0;
  double seconds = 0;  // generation wall time; 0 when the cached folder was reused
};

inline const std::vector<std::string> kSyntheticViews = {"synth_faust_reg", "synth_tosca"};

// A short tag of the generator options (both views): the workspace keeps each option set in its own
// folder, so the default and the small benchmark never overwrite each other.
std::string synthetic_options_tag(const SyntheticOptions& options);

// Writes <root>/<view>/manifest.yaml (+ meshes/, gt/, side/) unless a complete copy generated
// with the same options already exists there. Returns the manifest path.
std::filesystem::path ensure_synthetic_view(const std::filesystem::path& root, const std::string& view,
                                            const SyntheticOptions& options = {},
                                            SyntheticSummary* summary = nullptr);

// The humanoid class template (rest pose, mean proportions), isotropically remeshed so that its
// vertex count is within 1% of `target_vertices` (iterating on the edge length); closed,
// validated, centred and area-normalised. For timing at a realistic size (FAUST: 6,890).
TriMesh synthetic_benchmark_mesh(int target_vertices, std::uint64_t seed = 13);

// Building blocks, exposed for tests (implemented in synthetic/mesher.cpp, the CGAL unit).
namespace synthetic_detail {

using SignedDistance = std::function<double(const Eigen::Vector3d&)>;

struct ImplicitMeshingOptions {
  Eigen::Vector3d inside_point = Eigen::Vector3d::Zero();  // must be inside (sdf < 0)
  double bounding_radius = 1;                              // sphere about inside_point enclosing the surface
  double facet_size = 0.05;                                // CGAL radius bound
  double facet_distance = 0.005;                           // CGAL distance bound
  double angle_bound_degrees = 30;
  std::uint64_t seed = 1;  // CGAL's initial-point generator
};

// CGAL surface mesher (Manifold_tag) on the zero level set of `sdf`; outward-oriented.
TriMesh mesh_implicit_surface(const SignedDistance& sdf, const ImplicitMeshingOptions& options);
// CGAL Polygon_mesh_processing::isotropic_remeshing of a closed manifold mesh.
TriMesh isotropic_remesh(const TriMesh& mesh, double target_edge_length, int iterations);
// For each point: the corner of `surface`'s closest face that is nearest to the closest point
// (AABB tree). Optionally the point-to-surface distance.
std::vector<int> nearest_corner_of_closest_face(const TriMesh& surface, const Eigen::MatrixX3d& points,
                                                std::vector<double>* distances = nullptr);

}  // namespace synthetic_detail

}  // namespace pr

#pragma once
// Internals of the built-in synthetic benchmark (public interface: data/synthetic.h), shared by its
// translation units: skeletons and their signed distance (skeletons.cpp), class templates, subjects
// and poses by linear blend skinning (skinning.cpp), the two dataset views and their files
// (views.cpp), and the CGAL surface mesher and remesher (mesher.cpp).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/rng.h"
#include "data/synthetic.h"
#include "mesh/trimesh.h"

namespace pr::synthetic_detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Bump whenever the generated files change for unchanged options (it is part of the cache hash).
// 2: per-shape nuisance (girth/length, bumps), near-duplicate TOSCA classes, subtler subjects.
constexpr const char* kGeneratorVersion = "pr-synthetic 2";
// Area-normalised target edge length: a unit-area mesh of near-equilateral triangles with edge l
// has about 1 / (0.866 l²) vertices; CGAL's remeshing lands a little below the target, so 0.02
// gives about 3,500 vertices per shape.
constexpr double kDefaultTargetEdge = 0.02;
constexpr int kRemeshIterations = 5;
constexpr double kPi = 3.14159265358979323846;
inline double radians(double degrees) { return degrees * kPi / 180.0; }

struct JointAxis {
  Vector3d axis;  // unit, in the rest-pose world frame
  double lo_deg = 0, hi_deg = 0;
};

// One skeleton part: a tapered capsule (round cone) or an axis-aligned ellipsoid. Each part is
// also a skinning bone that rotates about its pivot, relative to its parent part.
struct Part {
  bool ellipsoid = false;
  Vector3d a = Vector3d::Zero(), b = Vector3d::Zero();  // capsule endpoints; ellipsoid centre = a
  double ra = 0, rb = 0;                                // capsule radii at a and b
  Vector3d radii = Vector3d::Zero();                    // ellipsoid semi-axes
  Vector3d pivot = Vector3d::Zero();
  int parent = -1;
  int group = 0;  // parts of one group (a limb segment and its mirror) share subject proportions
  int chain = 0;  // segments of one capsule chain are joined by a plain union (see skeleton_sdf)
  std::vector<JointAxis> joints;
};

struct Skeleton {
  std::string name;
  std::vector<Part> parts;  // parents before children
  double blend = 0.03;      // smooth-union radius (same units as the parts)
  int groups = 0;
};

struct SkinWeights {
  std::vector<std::vector<std::pair<int, double>>> per_vertex;  // (part, weight), weights sum to 1
};

struct ClassTemplate {
  Skeleton skeleton;
  TriMesh rest;  // mean proportions, rest pose, skeleton units
  SkinWeights weights;
  std::vector<int> side;
  std::vector<double> thickness;  // per vertex: skinning-weighted thickness of its parts
  double mean_edge = 0;
  double rest_area = 0;
};

struct Subject {
  std::vector<Vector3d> pivot;       // per part, subject rest pose
  std::vector<Matrix3d> stretch;     // per part: along-bone length and radial scaling
  std::vector<Vector3d> rest_pivot;  // template pivots
};

// Per proportion group: bone length and girth factors.
struct Proportions {
  std::vector<double> along, radial;
};

// A pose: one value in [0, 1] per joint axis (position within the axis' range).
using PoseParameters = std::vector<std::vector<double>>;

// --- skeletons.cpp ---
double part_sdf(const Part& part, const Vector3d& p);
// Smooth union of the parts (plain union along a capsule chain).
double skeleton_sdf(const Skeleton& skeleton, const Vector3d& p);
double part_thickness(const Part& part);
struct Bounds {
  Vector3d lo, hi;
};
Bounds skeleton_bounds(const Skeleton& skeleton);
double summed_part_area(const Skeleton& skeleton);
Matrix3d part_axis_scaling(const Part& part, double along, double radial);
Proportions random_proportions(const Skeleton& skeleton, double variation, Rng& rng);
Skeleton make_human();
std::vector<Skeleton> tosca_classes(double variant_variation, std::uint64_t seed);

// --- skinning.cpp ---
std::vector<std::pair<int, int>> edge_list(const TriMesh& mesh);
void require_valid(const TriMesh& mesh, const std::string& source);
double target_edge(const SyntheticOptions& options);
TriMesh mesh_skeleton_dense(const Skeleton& skeleton, double edge_fraction, std::uint64_t seed);
ClassTemplate build_template(Skeleton skeleton, const SyntheticOptions& options, std::uint64_t seed);
Proportions with_nuisance(Proportions proportions, double nuisance, Rng& rng);
Subject make_subject(const Skeleton& skeleton, const Proportions& proportions);
TriMesh apply_subject(const ClassTemplate& tpl, const Subject& subject);
PoseParameters random_pose(const Skeleton& skeleton, Rng& rng);
PoseParameters jitter_pose(PoseParameters pose, double jitter, Rng& rng);
TriMesh apply_pose(const TriMesh& subject_mesh, const ClassTemplate& tpl, const Subject& subject,
                   const PoseParameters& pose, double pose_scale);
double edge_distortion(const TriMesh& posed, const TriMesh& rest,
                       const std::vector<std::pair<int, int>>& edges);
void add_normal_noise(TriMesh& mesh, double amplitude, Rng& rng);
void add_bumps(TriMesh& mesh, const ClassTemplate& tpl, double nuisance, Rng& rng);

}  // namespace pr::synthetic_detail

// The built-in synthetic benchmark (see synthetic.h): skeleton classes, smooth-union signed
// distance, per-class template meshing, subject proportions and poses by linear blend skinning,
// and the two dataset views with their manifests. CGAL lives in synthetic_mesher.cpp.
#include "data/synthetic.h"

#include <unistd.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <sstream>

#include "core/errors.h"
#include "core/fs.h"
#include "core/log.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "data/manifest.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "mesh/validate.h"

namespace pr {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using synthetic_detail::ImplicitMeshingOptions;

// Bump whenever the generated files change for unchanged options (it is part of the cache hash).
// 2: per-shape nuisance (girth/length, bumps), near-duplicate TOSCA classes, subtler subjects.
constexpr const char* kGeneratorVersion = "pr-synthetic 2";
// Area-normalised target edge length: a unit-area mesh of near-equilateral triangles with edge l
// has about 1 / (0.866 l²) vertices; CGAL's remeshing lands a little below the target, so 0.02
// gives about 3,500 vertices per shape.
constexpr double kDefaultTargetEdge = 0.02;
constexpr int kRemeshIterations = 5;

constexpr double kPi = 3.14159265358979323846;
// Rng stream of the class-level proportions of near-duplicate TOSCA-like classes (the other
// stream families are listed with the views below).
constexpr std::uint64_t kStreamVariant = 6ull << 20;
double radians(double degrees) { return degrees * kPi / 180.0; }

// ---------------------------------------------------------------------------------------------
// Skeletons
// ---------------------------------------------------------------------------------------------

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

double sdf_round_cone(const Vector3d& p, const Vector3d& a, const Vector3d& b, double r1, double r2) {
  // Exact distance to the convex hull of two spheres (Quílez's round cone).
  const Vector3d ba = b - a;
  const double l2 = ba.squaredNorm();
  const double rr = r1 - r2;
  const double a2 = l2 - rr * rr;
  const double il2 = 1.0 / l2;
  const Vector3d pa = p - a;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = (rr > 0 ? 1.0 : -1.0) * rr * rr * x2;
  if ((z > 0 ? 1.0 : -1.0) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - r2;
  if ((y > 0 ? 1.0 : -1.0) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - r1;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - r1;
}

double sdf_ellipsoid(const Vector3d& p, const Vector3d& center, const Vector3d& radii) {
  // First-order distance estimate; exact on the surface, which is all the mesher needs.
  const Vector3d q = p - center;
  const double k0 = q.cwiseQuotient(radii).norm();
  const double k1 = q.cwiseQuotient(radii.cwiseProduct(radii)).norm();
  if (k1 < 1e-12) return -radii.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}

double part_sdf(const Part& part, const Vector3d& p) {
  return part.ellipsoid ? sdf_ellipsoid(p, part.a, part.radii) : sdf_round_cone(p, part.a, part.b, part.ra, part.rb);
}

double smooth_min(double a, double b, double k) {
  // Polynomial smooth minimum: C¹ blend over |a − b| < k.
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

// Consecutive round cones of a chain share their joint spheres, so their plain union is already
// smooth where they are collinear; a smooth minimum there would add a bead at every joint.
// Distinct chains and ellipsoids are blended with the smooth minimum.
double skeleton_sdf(const Skeleton& skeleton, const Vector3d& p) {
  double total = 0, current = part_sdf(skeleton.parts[0], p);
  bool have_total = false;
  for (std::size_t i = 1; i < skeleton.parts.size(); ++i) {
    const double d = part_sdf(skeleton.parts[i], p);
    if (skeleton.parts[i].chain == skeleton.parts[i - 1].chain) {
      current = std::min(current, d);
      continue;
    }
    total = have_total ? smooth_min(total, current, skeleton.blend) : current;
    have_total = true;
    current = d;
  }
  return have_total ? smooth_min(total, current, skeleton.blend) : current;
}

Vector3d mirror_x(Vector3d v) {
  v.x() = -v.x();
  return v;
}

class SkeletonBuilder {
 public:
  explicit SkeletonBuilder(std::string name, double blend) {
    skeleton_.name = std::move(name);
    skeleton_.blend = blend;
  }

  int ellipsoid(const Vector3d& center, const Vector3d& radii, int parent, const Vector3d& pivot,
                std::vector<JointAxis> joints = {}) {
    Part part;
    part.ellipsoid = true;
    part.a = center;
    part.radii = radii;
    part.parent = parent;
    part.pivot = pivot;
    part.joints = std::move(joints);
    part.group = skeleton_.groups++;
    return add(part);
  }

  // A chain of tapered capsules through `points` with radii `radii`; joints[i] for segment i
  // (the last entry repeats for further segments). Returns the index of the last segment.
  int chain(const std::vector<Vector3d>& points, const std::vector<double>& radii, int parent,
            const std::vector<std::vector<JointAxis>>& joints, bool mirrored) {
    const int first_group = skeleton_.groups;
    skeleton_.groups += static_cast<int>(points.size()) - 1;
    const int last = add_chain(points, radii, parent, joints, first_group, false);
    if (mirrored) add_chain(points, radii, mirror_parent(parent), joints, first_group, true);
    return last;
  }

  // Ellipsoid with its mirror image about x = 0, sharing one proportion group.
  void mirrored_ellipsoid(const Vector3d& center, const Vector3d& radii, int parent, const Vector3d& pivot,
                          const std::vector<JointAxis>& joints) {
    const int group = skeleton_.groups++;
    for (int side = 0; side < 2; ++side) {
      Part part;
      part.ellipsoid = true;
      part.a = side ? mirror_x(center) : center;
      part.radii = radii;
      part.parent = side ? mirror_parent(parent) : parent;
      part.pivot = side ? mirror_x(pivot) : pivot;
      part.joints = side ? mirror_joints(joints) : joints;
      part.group = group;
      const int index = add(part);
      if (side == 0) last_left_ = index;
      else mirror_of_[last_left_] = index;
    }
  }

  int last_left() const { return last_left_; }
  Skeleton build() { return std::move(skeleton_); }

 private:
  int add(Part part, bool continues_chain = false) {
    part.chain = continues_chain ? chains_ - 1 : chains_++;
    skeleton_.parts.push_back(part);
    return static_cast<int>(skeleton_.parts.size()) - 1;
  }

  int mirror_parent(int parent) const {
    const auto it = mirror_of_.find(parent);
    return it == mirror_of_.end() ? parent : it->second;
  }

  // A reflection M conjugates a rotation R(u, θ) into R(Mu, −θ).
  static std::vector<JointAxis> mirror_joints(const std::vector<JointAxis>& joints) {
    std::vector<JointAxis> out;
    for (const JointAxis& j : joints) out.push_back({mirror_x(j.axis), -j.hi_deg, -j.lo_deg});
    return out;
  }

  int add_chain(const std::vector<Vector3d>& points, const std::vector<double>& radii, int parent,
                const std::vector<std::vector<JointAxis>>& joints, int first_group, bool mirrored) {
    int previous = parent;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      Part part;
      part.a = mirrored ? mirror_x(points[i]) : points[i];
      part.b = mirrored ? mirror_x(points[i + 1]) : points[i + 1];
      part.ra = radii[i];
      part.rb = radii[i + 1];
      part.pivot = part.a;
      part.parent = previous;
      const auto& segment_joints = joints.empty() ? std::vector<JointAxis>{} : joints[std::min(i, joints.size() - 1)];
      part.joints = mirrored ? mirror_joints(segment_joints) : segment_joints;
      part.group = first_group + static_cast<int>(i);
      const int index = add(part, i > 0);
      if (!mirrored) left_chain_.push_back(index);
      else mirror_of_[left_chain_[left_chain_.size() - (points.size() - 1) + i]] = index;
      previous = index;
    }
    return previous;
  }

  Skeleton skeleton_;
  std::map<int, int> mirror_of_;  // left part → its right mirror, for parenting mirrored chains
  std::vector<int> left_chain_;
  int last_left_ = -1;
  int chains_ = 0;
};

const Vector3d kX(1, 0, 0), kY(0, 1, 0), kZ(0, 0, 1);

// Rotation-direction convention: a positive angle about axis u moves a point v by ≈ θ u × v.
// For a limb hanging down (−y): axis −x swings it forward (+z), +x backward, +z outward to +x.

Skeleton make_human() {
  SkeletonBuilder b("human", 0.05);
  const int pelvis = b.ellipsoid({0, 1.0, 0}, {0.16, 0.15, 0.11}, -1, {0, 1.0, 0});
  const int chest = b.ellipsoid({0, 1.29, 0}, {0.18, 0.23, 0.115}, pelvis, {0, 1.1, 0},
                                {{kX, -12, 25}, {kY, -25, 25}});
  const int neck = b.chain({{0, 1.48, 0}, {0, 1.6, 0.01}}, {0.06, 0.055}, chest, {{{kX, -10, 15}}}, false);
  b.ellipsoid({0, 1.7, 0.02}, {0.09, 0.115, 0.1}, neck, {0, 1.6, 0.01}, {{kX, -25, 25}, {kY, -45, 45}});
  const std::vector<std::vector<JointAxis>> arm_joints = {
      {{kZ, -5, 55}, {-kX, -30, 70}}, {{-kX, 0, 80}, {kY, -20, 20}}, {{kZ, -25, 25}}};
  b.chain({{0.19, 1.43, 0}, {0.33, 1.17, 0}, {0.43, 0.93, 0.02}, {0.48, 0.82, 0.03}}, {0.052, 0.043, 0.034, 0.032},
          chest, arm_joints, true);
  const std::vector<std::vector<JointAxis>> leg_joints = {
      {{-kX, -25, 50}, {kZ, -2, 25}}, {{kX, 0, 70}}, {{kX, -20, 20}}};
  b.chain({{0.09, 0.93, 0}, {0.11, 0.52, 0}, {0.12, 0.1, 0}, {0.12, 0.05, 0.15}}, {0.085, 0.058, 0.042, 0.036},
          pelvis, leg_joints, true);
  return b.build();
}

Skeleton make_gorilla() {
  SkeletonBuilder b("gorilla", 0.05);
  const int pelvis = b.ellipsoid({0, 0.75, 0}, {0.2, 0.14, 0.15}, -1, {0, 0.75, 0});
  const int chest = b.ellipsoid({0, 1.08, 0.06}, {0.3, 0.28, 0.2}, pelvis, {0, 0.85, 0.02},
                                {{kX, -15, 20}, {kY, -20, 20}});
  const int neck = b.chain({{0, 1.3, 0.1}, {0, 1.4, 0.15}}, {0.1, 0.09}, chest, {{{kX, -10, 15}}}, false);
  b.ellipsoid({0, 1.46, 0.2}, {0.12, 0.13, 0.13}, neck, {0, 1.4, 0.15}, {{kX, -20, 20}, {kY, -40, 40}});
  const std::vector<std::vector<JointAxis>> arm_joints = {
      {{kZ, -20, 40}, {-kX, -35, 55}}, {{-kX, 0, 60}}, {{-kX, -20, 20}}};
  b.chain({{0.3, 1.22, 0.05}, {0.45, 0.82, 0.1}, {0.5, 0.4, 0.15}, {0.52, 0.24, 0.2}}, {0.085, 0.07, 0.058, 0.06},
          chest, arm_joints, true);
  const std::vector<std::vector<JointAxis>> leg_joints = {{{-kX, -20, 40}, {kZ, -5, 20}}, {{kX, 0, 50}}, {{kX, -15, 15}}};
  b.chain({{0.13, 0.68, 0}, {0.21, 0.4, 0.08}, {0.21, 0.08, 0}, {0.21, 0.05, 0.15}}, {0.095, 0.07, 0.055, 0.05},
          pelvis, leg_joints, true);
  return b.build();
}

struct QuadrupedShape {
  double height, length, body_rx, body_ry, leg_radius;
  double neck_length, neck_radius, neck_angle_deg, head_radius, snout_length;
  double tail_length, tail_radius, tail_angle_deg;
  int tail_segments;
};

// Body (hind + chest ellipsoids), four legs, optional neck and head, tail. Returns the chest index.
int add_quadruped(SkeletonBuilder& b, const QuadrupedShape& s, bool with_head) {
  const double H = s.height, L = s.length;
  const int hind = b.ellipsoid({0, H, -L * 0.2}, {s.body_rx, s.body_ry, L * 0.38}, -1, {0, H, -L * 0.2});
  const int chest = b.ellipsoid({0, H, L * 0.2}, {s.body_rx * 1.05, s.body_ry * 1.08, L * 0.38}, hind, {0, H, 0},
                                {{kX, -10, 10}, {kY, -14, 14}});
  const double paw = s.leg_radius * 0.9;
  const double top = H - 0.35 * s.body_ry;
  const double drop = top - paw;
  const std::vector<std::vector<JointAxis>> front_joints = {
      {{-kX, -25, 30}, {kZ, -8, 12}}, {{-kX, -5, 45}}, {{kX, -25, 25}}};
  const std::vector<std::vector<JointAxis>> hind_joints = {
      {{-kX, -25, 30}, {kZ, -8, 12}}, {{kX, -40, 10}}, {{-kX, -25, 25}}};
  const double xf = s.body_rx * 0.6;
  const double zf = L * 0.4, zh = -L * 0.4;
  b.chain({{xf, top, zf}, {xf, top - 0.5 * drop, zf + 0.02 * L}, {xf, paw + 0.12 * drop, zf}, {xf, paw, zf + 0.09 * L}},
          {s.leg_radius * 1.35, s.leg_radius, s.leg_radius * 0.8, paw}, chest, front_joints, true);
  b.chain({{xf, top, zh}, {xf, top - 0.45 * drop, zh - 0.06 * L}, {xf, paw + 0.15 * drop, zh - 0.01 * L},
           {xf, paw, zh + 0.08 * L}},
          {s.leg_radius * 1.5, s.leg_radius * 1.05, s.leg_radius * 0.8, paw}, hind, hind_joints, true);
  if (with_head) {
    const double angle = radians(s.neck_angle_deg);
    const Vector3d neck_start(0, H + 0.35 * s.body_ry, L * 0.45);
    const Vector3d direction(0, std::sin(angle), std::cos(angle));
    const Vector3d neck_end = neck_start + s.neck_length * direction;
    const int neck = b.chain({neck_start, neck_end}, {s.neck_radius * 1.25, s.neck_radius}, chest,
                             {{{kX, -25, 20}, {kY, -30, 30}}}, false);
    const Vector3d head_center = neck_end + Vector3d(0, 0.2, 0.8).normalized() * s.head_radius * 0.7;
    const int head = b.ellipsoid(head_center, {0.8 * s.head_radius, 0.85 * s.head_radius, s.head_radius}, neck,
                                 neck_end, {{kX, -20, 25}, {kY, -30, 30}});
    if (s.snout_length > 0) {
      const Vector3d snout_start = head_center + Vector3d(0, -0.15, 0.6) * s.head_radius;
      b.chain({snout_start, snout_start + Vector3d(0, -0.25, 1).normalized() * s.snout_length},
              {0.55 * s.head_radius, 0.42 * s.head_radius}, head, {}, false);
    }
  }
  if (s.tail_length > 0) {
    const double angle = radians(s.tail_angle_deg);
    std::vector<Vector3d> points;
    std::vector<double> radii;
    const Vector3d start(0, H + 0.3 * s.body_ry, -L * 0.5);
    for (int i = 0; i <= s.tail_segments; ++i) {
      const double t = static_cast<double>(i) / s.tail_segments;
      // A gently curving tail: the elevation angle relaxes toward horizontal along its length.
      const double a = angle * (1.0 - 0.5 * t);
      points.push_back(start + s.tail_length * t * Vector3d(0, std::sin(a), -std::cos(a)));
      radii.push_back(s.tail_radius * (1.0 - 0.45 * t));
    }
    b.chain(points, radii, hind, {{{kX, -25, 25}, {kY, -30, 30}}}, false);
  }
  return chest;
}

Skeleton make_dog() {
  SkeletonBuilder b("dog", 0.04);
  add_quadruped(b, {0.5, 0.8, 0.15, 0.16, 0.045, 0.2, 0.075, 50, 0.11, 0.13, 0.35, 0.035, 35, 3}, true);
  return b.build();
}

// A wolf is a dog's plan with a wolf's build: taller and longer, thicker neck, longer snout, a
// heavier tail carried low. A near-duplicate class, like TOSCA's dog and wolf.
Skeleton make_wolf() {
  SkeletonBuilder b("wolf", 0.045);
  add_quadruped(b, {0.58, 0.9, 0.15, 0.17, 0.048, 0.22, 0.085, 42, 0.115, 0.17, 0.42, 0.045, -10, 3}, true);
  return b.build();
}

Skeleton make_horse() {
  SkeletonBuilder b("horse", 0.08);
  add_quadruped(b, {1.35, 1.5, 0.27, 0.3, 0.065, 0.7, 0.13, 55, 0.15, 0.38, 0.65, 0.065, -30, 3}, true);
  return b.build();
}

Skeleton make_cat() {
  SkeletonBuilder b("cat", 0.025);
  add_quadruped(b, {0.28, 0.5, 0.085, 0.09, 0.027, 0.09, 0.05, 40, 0.075, 0.035, 0.6, 0.026, 40, 5}, true);
  return b.build();
}

Skeleton make_centaur() {
  SkeletonBuilder b("centaur", 0.07);
  const QuadrupedShape s{1.1, 1.3, 0.25, 0.27, 0.06, 0, 0, 0, 0, 0, 0.55, 0.06, -30, 3};
  const int body = add_quadruped(b, s, false);
  const double H = s.height, L = s.length;
  const int waist = b.ellipsoid({0, H + 0.32, L * 0.47}, {0.17, 0.23, 0.14}, body, {0, H + 0.15, L * 0.45},
                                {{kX, -15, 20}, {kY, -20, 20}});
  const int chest = b.ellipsoid({0, H + 0.62, L * 0.48}, {0.2, 0.2, 0.12}, waist, {0, H + 0.45, L * 0.47},
                                {{kX, -10, 20}, {kY, -25, 25}});
  const double y0 = H + 0.62 - 1.31;  // the human arm and head layout, shifted onto the chest
  const double z0 = L * 0.48;
  const int neck = b.chain({{0, 1.48 + y0, z0}, {0, 1.6 + y0, z0 + 0.01}}, {0.06, 0.055}, chest,
                           {{{kX, -10, 15}}}, false);
  b.ellipsoid({0, 1.7 + y0, z0 + 0.02}, {0.09, 0.115, 0.1}, neck, {0, 1.6 + y0, z0 + 0.01},
              {{kX, -25, 25}, {kY, -45, 45}});
  b.chain({{0.2, 1.43 + y0, z0}, {0.34, 1.17 + y0, z0}, {0.44, 0.93 + y0, z0 + 0.02}, {0.49, 0.82 + y0, z0 + 0.03}},
          {0.052, 0.043, 0.034, 0.032}, chest, {{{kZ, -5, 55}, {-kX, -30, 70}}, {{-kX, 0, 80}}, {{kZ, -25, 25}}},
          true);
  return b.build();
}

Skeleton make_dinosaur() {
  SkeletonBuilder b("dinosaur", 0.07);
  const int hips = b.ellipsoid({0, 1.1, 0}, {0.22, 0.25, 0.36}, -1, {0, 1.1, 0});
  const int chest = b.ellipsoid({0, 1.2, 0.45}, {0.2, 0.24, 0.3}, hips, {0, 1.15, 0.2}, {{kX, -12, 12}, {kY, -15, 15}});
  const int neck = b.chain({{0, 1.32, 0.68}, {0, 1.58, 0.92}}, {0.13, 0.1}, chest, {{{kX, -25, 20}, {kY, -30, 30}}},
                           false);
  b.ellipsoid({0, 1.68, 1.08}, {0.13, 0.14, 0.25}, neck, {0, 1.58, 0.92}, {{kX, -20, 20}, {kY, -30, 30}});
  b.chain({{0.16, 1.1, 0.66}, {0.25, 0.92, 0.75}, {0.27, 0.8, 0.86}}, {0.05, 0.04, 0.035}, chest,
          {{{-kX, -30, 40}, {kZ, -10, 20}}, {{-kX, 0, 50}}}, true);
  b.chain({{0.2, 0.98, 0}, {0.26, 0.6, 0.16}, {0.26, 0.2, -0.05}, {0.26, 0.06, 0.17}}, {0.13, 0.09, 0.065, 0.06}, hips,
          {{{-kX, -25, 40}, {kZ, -8, 15}}, {{kX, -15, 40}}, {{-kX, -20, 20}}}, true);
  b.chain({{0, 1.15, -0.3}, {0, 1.1, -0.8}, {0, 1.0, -1.3}, {0, 0.9, -1.75}, {0, 0.82, -2.1}},
          {0.2, 0.14, 0.095, 0.06, 0.04}, hips, {{{kX, -15, 15}, {kY, -25, 25}}}, false);
  return b.build();
}

Skeleton make_bird() {
  SkeletonBuilder b("bird", 0.03);
  const int body = b.ellipsoid({0, 0.5, 0}, {0.13, 0.13, 0.22}, -1, {0, 0.5, 0});
  const int neck = b.chain({{0, 0.58, 0.16}, {0, 0.72, 0.25}}, {0.07, 0.06}, body, {{{kX, -20, 20}, {kY, -25, 25}}},
                           false);
  const int head = b.ellipsoid({0, 0.78, 0.28}, {0.075, 0.075, 0.085}, neck, {0, 0.72, 0.25},
                               {{kX, -25, 25}, {kY, -40, 40}});
  b.chain({{0, 0.77, 0.34}, {0, 0.75, 0.45}}, {0.036, 0.016}, head, {}, false);
  b.mirrored_ellipsoid({0.27, 0.58, 0}, {0.17, 0.04, 0.11}, body, {0.1, 0.58, 0}, {{kZ, -35, 35}, {kX, -12, 12}});
  b.mirrored_ellipsoid({0.58, 0.58, -0.03}, {0.17, 0.035, 0.085}, b.last_left(), {0.42, 0.58, -0.01},
                       {{kZ, -30, 30}, {kY, -12, 12}});
  b.chain({{0.06, 0.41, 0.02}, {0.08, 0.23, 0.07}, {0.08, 0.06, 0.0}, {0.08, 0.035, 0.1}}, {0.035, 0.027, 0.023, 0.021},
          body, {{{-kX, -25, 30}, {kZ, -8, 12}}, {{kX, -10, 40}}, {{-kX, -20, 20}}}, true);
  b.ellipsoid({0, 0.52, -0.3}, {0.1, 0.035, 0.13}, body, {0, 0.5, -0.18}, {{kX, -20, 20}, {kY, -15, 15}});
  return b.build();
}

// ---------------------------------------------------------------------------------------------
// Templates, subjects and poses
// ---------------------------------------------------------------------------------------------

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

double part_thickness(const Part& part) { return part.ellipsoid ? part.radii.minCoeff() : std::min(part.ra, part.rb); }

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
    if (list.empty()) throw NumericalError("synthetic: vertex " + std::to_string(v) + " of " + skeleton.name + " has no skinning weight");
    for (auto& entry : list) entry.second /= total;
    weights.per_vertex[static_cast<std::size_t>(v)] = std::move(list);
  }
  return weights;
}

struct Bounds {
  Vector3d lo, hi;
};

Bounds skeleton_bounds(const Skeleton& skeleton) {
  Vector3d lo = Vector3d::Constant(1e300), hi = Vector3d::Constant(-1e300);
  for (const Part& part : skeleton.parts) {
    if (part.ellipsoid) {
      lo = lo.cwiseMin(part.a - part.radii);
      hi = hi.cwiseMax(part.a + part.radii);
    } else {
      lo = lo.cwiseMin(part.a - Vector3d::Constant(part.ra)).cwiseMin(part.b - Vector3d::Constant(part.rb));
      hi = hi.cwiseMax(part.a + Vector3d::Constant(part.ra)).cwiseMax(part.b + Vector3d::Constant(part.rb));
    }
  }
  return {lo, hi};
}

double summed_part_area(const Skeleton& skeleton) {
  double area = 0;
  for (const Part& part : skeleton.parts) {
    if (part.ellipsoid) {
      // Knud Thomsen's approximation of an ellipsoid's area (within about 1 %).
      const double p = 1.6075;
      const double a = std::pow(part.radii.x(), p), b = std::pow(part.radii.y(), p), c = std::pow(part.radii.z(), p);
      area += 4 * kPi * std::pow((a * b + a * c + b * c) / 3, 1 / p);
    } else {
      const double mean_radius = 0.5 * (part.ra + part.rb);
      area += 2 * kPi * mean_radius * (part.b - part.a).norm() + 2 * kPi * mean_radius * mean_radius;
    }
  }
  return area;
}

std::vector<std::pair<int, int>> edge_list(const TriMesh& mesh) {
  const Eigen::MatrixX2i edges = unique_edges(mesh);
  std::vector<std::pair<int, int>> out(static_cast<std::size_t>(edges.rows()));
  for (Eigen::Index e = 0; e < edges.rows(); ++e) out[static_cast<std::size_t>(e)] = {edges(e, 0), edges(e, 1)};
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
      throw MeshError(source, "edge (" + std::to_string(edge.first) + ", " + std::to_string(edge.second) + ") is shared by " +
                                  std::to_string(n) + " faces, expected a closed surface");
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
    const Vector3d p((corner & 1) ? bounds.hi.x() : bounds.lo.x(), (corner & 2) ? bounds.hi.y() : bounds.lo.y(),
                     (corner & 4) ? bounds.hi.z() : bounds.lo.z());
    radius = std::max(radius, (p - inside).norm());
  }
  const synthetic_detail::SignedDistance sdf = [&skeleton](const Vector3d& p) { return skeleton_sdf(skeleton, p); };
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

struct Subject {
  std::vector<Vector3d> pivot;      // per part, subject rest pose
  std::vector<Matrix3d> stretch;    // per part: along-bone length and radial scaling
  std::vector<Vector3d> rest_pivot; // template pivots
};

Matrix3d part_axis_scaling(const Part& part, double along, double radial) {
  if (part.ellipsoid) {
    // The longest semi-axis plays the role of the bone.
    Eigen::Index longest = 0;
    part.radii.maxCoeff(&longest);
    Vector3d diagonal = Vector3d::Constant(radial);
    diagonal(longest) = along;
    return diagonal.asDiagonal();
  }
  const Vector3d d = (part.b - part.a).normalized();
  return along * d * d.transpose() + radial * (Matrix3d::Identity() - d * d.transpose());
}

// Per proportion group: bone length and girth factors.
struct Proportions {
  std::vector<double> along, radial;
};

// Between-subject (or between-class) build: per group, bone length 1 ± v and girth 1 ± 0.6 v,
// times a global girth 1 ± 0.5 v.
Proportions random_proportions(const Skeleton& skeleton, double variation, Rng& rng) {
  Proportions out;
  out.along.resize(static_cast<std::size_t>(skeleton.groups));
  out.radial.resize(out.along.size());
  const double girth = 1.0 + 0.5 * variation * rng.uniform(-1, 1);
  for (std::size_t g = 0; g < out.along.size(); ++g) {
    out.along[g] = 1.0 + variation * rng.uniform(-1, 1);
    out.radial[g] = girth * (1.0 + 0.6 * variation * rng.uniform(-1, 1));
  }
  return out;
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

// A pose: one value in [0, 1] per joint axis (position within the axis' range).
using PoseParameters = std::vector<std::vector<double>>;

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

double edge_distortion(const TriMesh& posed, const TriMesh& rest, const std::vector<std::pair<int, int>>& edges) {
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
  for (int v = 0; v < mesh.num_vertices(); ++v) mesh.V.row(v) += amplitude * rng.uniform(-1, 1) * normals.row(v);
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
    height[static_cast<std::size_t>(k)] = nuisance * tpl.thickness[static_cast<std::size_t>(v)] * rng.uniform(-1, 1);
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

// Class-level proportions: a copy of `skeleton` whose parts are rescaled per proportion group
// (bone length `along[g]`, girth `radial[g]`), children re-attached to their rescaled parents.
// Used for near-duplicate classes (TOSCA's three humans, dog vs. wolf), which share a limb
// structure and differ only in build, so each still gets its own independently meshed template.
Skeleton proportioned(Skeleton skeleton, std::string name, const Proportions& proportions) {
  const std::vector<Part> rest = skeleton.parts;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const Part& old_part = rest[i];
    Part& part = skeleton.parts[i];
    const auto g = static_cast<std::size_t>(old_part.group);
    const Matrix3d stretch = part_axis_scaling(old_part, proportions.along[g], proportions.radial[g]);
    if (old_part.parent >= 0) {
      const auto p = static_cast<std::size_t>(old_part.parent);
      const Matrix3d parent_stretch = part_axis_scaling(rest[p], proportions.along[static_cast<std::size_t>(rest[p].group)],
                                                        proportions.radial[static_cast<std::size_t>(rest[p].group)]);
      part.pivot = skeleton.parts[p].pivot + parent_stretch * (old_part.pivot - rest[p].pivot);
    }
    const auto map = [&](const Vector3d& x) -> Vector3d { return part.pivot + stretch * (x - old_part.pivot); };
    part.a = map(old_part.a);
    if (old_part.ellipsoid) {
      part.radii = (stretch * old_part.radii.asDiagonal()).colwise().norm().transpose();  // axis-aligned stretch
    } else {
      part.b = map(old_part.b);
      part.ra = old_part.ra * proportions.radial[g];
      part.rb = old_part.rb * proportions.radial[g];
    }
  }
  skeleton.name = std::move(name);
  return skeleton;
}

Skeleton make_variant(const Skeleton& base, std::string name, double variation, Rng rng) {
  return proportioned(base, std::move(name), random_proportions(base, variation, rng));
}

// TOSCA-like class list. Like TOSCA (three human actors; cat, dog, wolf, horse on one quadruped
// plan), several classes share a limb structure and differ only in build, so class retrieval
// is not decided by the skeleton's structure alone; 8 distinct limb structures remain (human,
// dog/wolf, cat, horse, centaur, gorilla, bird, dinosaur). The three humans draw class-level
// proportion factors of amplitude `variant_variation` (seeded by the benchmark seed); the wolf
// is a dog plan with its own hand-set build.
std::vector<Skeleton> tosca_classes(double variant_variation, std::uint64_t seed) {
  const Skeleton human = make_human();
  const Rng base(seed);
  return {make_variant(human, "human_a", variant_variation, base.split(kStreamVariant + 0)),
          make_variant(human, "human_b", variant_variation, base.split(kStreamVariant + 1)),
          make_variant(human, "human_c", variant_variation, base.split(kStreamVariant + 2)),
          make_cat(),
          make_dog(),
          make_wolf(),
          make_horse(),
          make_centaur(),
          make_gorilla(),
          make_bird(),
          make_dinosaur()};
}

// TOSCA-like uneven class sizes (weights of the classes above, in order; TOSCA itself has
// michael 20, victoria 12, david 7, cat 11, dog 9, wolf 3, horse 8, centaur 6, gorilla 4).
const std::array<double, 11> kClassWeights = {16, 10, 7, 10, 8, 4, 7, 5, 4, 5, 4};

// ---------------------------------------------------------------------------------------------
// Views
// ---------------------------------------------------------------------------------------------

std::string options_hash(const std::string& view, const SyntheticOptions& o) {
  Sha256 h;
  h.update(kGeneratorVersion).update(view);
  h.update_u64(o.seed).update_f64(target_edge(o));
  h.update_u64(static_cast<std::uint64_t>(o.faust_subjects)).update_u64(static_cast<std::uint64_t>(o.faust_poses));
  h.update_u64(static_cast<std::uint64_t>(o.tosca_shapes));
  h.update_f64(o.subject_variation).update_f64(o.pose_variation).update_f64(o.pose_subject_jitter);
  h.update_f64(o.noise_fraction).update_f64(o.tosca_edge_jitter);
  h.update_f64(o.shape_nuisance).update_f64(o.tosca_shape_variation).update_f64(o.tosca_variant_variation);
  h.update_u64(o.write_posed_templates ? 1 : 0);
  return h.hex_digest();
}

std::string generator_string(const SyntheticOptions& o) {
  std::ostringstream out;
  out.precision(17);
  out << kGeneratorVersion << " seed=" << o.seed << " target_edge_length=" << target_edge(o)
      << " faust_subjects=" << o.faust_subjects << " faust_poses=" << o.faust_poses
      << " tosca_shapes=" << o.tosca_shapes << " subject_variation=" << o.subject_variation
      << " pose_variation=" << o.pose_variation << " pose_subject_jitter=" << o.pose_subject_jitter
      << " noise_fraction=" << o.noise_fraction << " tosca_edge_jitter=" << o.tosca_edge_jitter
      << " shape_nuisance=" << o.shape_nuisance << " tosca_shape_variation=" << o.tosca_shape_variation
      << " tosca_variant_variation=" << o.tosca_variant_variation;
  return out.str();
}

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string two_digits(int i) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%02d", i);
  return buffer;
}

// Deterministic stream identifiers (Rng::split), one family per kind of random choice.
constexpr std::uint64_t kStreamFaustSubject = 1ull << 20;
constexpr std::uint64_t kStreamFaustPose = 2ull << 20;
constexpr std::uint64_t kStreamFaustShape = 3ull << 20;
constexpr std::uint64_t kStreamToscaShape = 4ull << 20;
constexpr std::uint64_t kStreamMesher = 5ull << 20;

std::uint64_t mesher_seed(const SyntheticOptions& options, std::size_t class_index) {
  return Rng(options.seed).split(kStreamMesher + class_index).next_u64() & 0x7fffffffu;
}

struct WrittenShape {
  ShapeEntry entry;
  double distortion = 0;
};

ShapeEntry write_shape(const std::filesystem::path& folder, const std::string& id, const std::string& label,
                       TriMesh mesh, const std::vector<int>& correspondence, const std::vector<int>& side) {
  center_and_normalize_area(mesh);
  require_valid(mesh, id);
  ShapeEntry entry;
  entry.id = id;
  entry.file = "meshes/" + id + ".off";
  entry.label = label;
  entry.vertices = mesh.num_vertices();
  entry.faces = mesh.num_faces();
  entry.correspondence_file = "gt/" + id + ".txt";
  entry.side_file = "side/" + id + ".txt";
  entry.source = "synthetic";
  write_off(folder / entry.file, mesh);
  entry.sha256 = sha256_file(folder / entry.file);
  write_vertex_ints(folder / entry.correspondence_file, correspondence);
  write_vertex_ints(folder / entry.side_file, side);
  return entry;
}

void write_template(const std::filesystem::path& folder, const ClassTemplate& tpl) {
  TriMesh mesh = tpl.rest;
  center_and_normalize_area(mesh);
  require_valid(mesh, "template_" + tpl.skeleton.name);
  write_off(folder / ("meshes/template_" + tpl.skeleton.name + ".off"), mesh);
}

std::vector<ClassTemplate> build_templates(const std::vector<Skeleton>& classes, const SyntheticOptions& options,
                                           const std::string& view) {
  std::vector<ClassTemplate> templates(classes.size());
  Progress progress("synthetic:templates " + view, classes.size(), "classes");
  parallel_for(classes.size(), [&](std::size_t i) {
    templates[i] = build_template(classes[i], options, mesher_seed(options, i));
    progress.tick();
  });
  return templates;
}

void generate_faust(const std::filesystem::path& folder, const SyntheticOptions& options, SyntheticSummary& summary) {
  const std::vector<ClassTemplate> templates = build_templates({make_human()}, options, "synth_faust_reg");
  const ClassTemplate& tpl = templates[0];
  write_template(folder, tpl);
  const Rng base(options.seed);
  const int subjects = options.faust_subjects, poses = options.faust_poses;
  std::vector<Proportions> subject_proportions;
  std::vector<TriMesh> subject_meshes;  // each subject at rest, without nuisance
  for (int s = 0; s < subjects; ++s) {
    Rng rng = base.split(kStreamFaustSubject + static_cast<std::uint64_t>(s));
    subject_proportions.push_back(random_proportions(tpl.skeleton, options.subject_variation, rng));
    subject_meshes.push_back(apply_subject(tpl, make_subject(tpl.skeleton, subject_proportions.back())));
  }
  // FAUST-like: every subject performs the same poses, up to a small personal deviation.
  std::vector<PoseParameters> shared_poses;
  for (int p = 0; p < poses; ++p) {
    Rng rng = base.split(kStreamFaustPose + static_cast<std::uint64_t>(p));
    shared_poses.push_back(random_pose(tpl.skeleton, rng));
  }
  const auto edges = edge_list(tpl.rest);
  std::vector<int> identity(static_cast<std::size_t>(tpl.rest.num_vertices()));
  std::iota(identity.begin(), identity.end(), 0);
  const std::size_t total = static_cast<std::size_t>(subjects * poses);
  std::vector<WrittenShape> written(total);
  Progress progress("synthetic:shapes synth_faust_reg", total, "shapes");
  parallel_for(total, [&](std::size_t index) {
    const int s = static_cast<int>(index) / poses, p = static_cast<int>(index) % poses;
    Rng rng = base.split(kStreamFaustShape + index);
    const PoseParameters pose = jitter_pose(shared_poses[static_cast<std::size_t>(p)], options.pose_subject_jitter, rng);
    // This scan's subject: the subject's build times this shape's nuisance, then bumps.
    const Subject subject =
        make_subject(tpl.skeleton, with_nuisance(subject_proportions[static_cast<std::size_t>(s)], options.shape_nuisance, rng));
    TriMesh shaped = apply_subject(tpl, subject);
    add_bumps(shaped, tpl, options.shape_nuisance, rng);
    TriMesh posed = apply_pose(shaped, tpl, subject, pose, options.pose_variation);
    written[index].distortion = edge_distortion(posed, subject_meshes[static_cast<std::size_t>(s)], edges);
    add_normal_noise(posed, options.noise_fraction * mean_edge_length(posed), rng);
    const std::string id = "s" + two_digits(s) + "_p" + two_digits(p);
    written[index].entry = write_shape(folder, id, "subject_" + two_digits(s), std::move(posed), identity, tpl.side);
    progress.tick();
  });

  Manifest manifest;
  manifest.name = "synth_faust_reg";
  manifest.description =
      "Built-in synthetic stand-in for FAUST-Reg: one humanoid template topology, " + std::to_string(subjects) +
      " subjects x " + std::to_string(poses) +
      " poses (subject proportions by per-bone scaling, variation " + format_number(options.subject_variation) +
      "; per-shape non-isometric nuisance " + format_number(options.shape_nuisance) +
      " on girth, bone length and smooth bumps; poses by linear blend skinning); labels are subjects; "
      "correspondence is the identity onto meshes/template_human.off.";
  manifest.label_kind = "subject";
  manifest.synthetic = true;
  manifest.reference_file = "meshes/template_human.off";
  manifest.generator = generator_string(options);
  double distortion = 0, vertices = 0;
  for (const WrittenShape& w : written) {
    manifest.shapes.push_back(w.entry);
    distortion += w.distortion;
    vertices += w.entry.vertices;
  }
  write_manifest(folder / "manifest.yaml", manifest);
  summary.shapes = static_cast<int>(total);
  summary.classes = subjects;
  summary.mean_vertices = total ? vertices / static_cast<double>(total) : 0;
  summary.mean_edge_length_distortion = total ? distortion / static_cast<double>(total) : 0;
}

// Largest-remainder split of `total` shapes over the first min(total, #classes) classes.
std::vector<int> tosca_class_sizes(int total) {
  const int classes = std::min<int>(total, static_cast<int>(kClassWeights.size()));
  std::vector<int> sizes(static_cast<std::size_t>(classes), 1);
  double weight_sum = 0;
  for (int c = 0; c < classes; ++c) weight_sum += kClassWeights[static_cast<std::size_t>(c)];
  const int extra = total - classes;
  std::vector<std::pair<double, int>> remainders;
  int assigned = 0;
  for (int c = 0; c < classes; ++c) {
    const double share = extra * kClassWeights[static_cast<std::size_t>(c)] / weight_sum;
    const int whole = static_cast<int>(std::floor(share));
    sizes[static_cast<std::size_t>(c)] += whole;
    assigned += whole;
    remainders.emplace_back(-(share - whole), c);
  }
  std::sort(remainders.begin(), remainders.end());
  for (int k = 0; k < extra - assigned; ++k) ++sizes[static_cast<std::size_t>(remainders[static_cast<std::size_t>(k)].second)];
  return sizes;
}

void generate_tosca(const std::filesystem::path& folder, const SyntheticOptions& options, SyntheticSummary& summary) {
  const std::vector<int> sizes = tosca_class_sizes(options.tosca_shapes);
  const std::vector<Skeleton> all = tosca_classes(options.tosca_variant_variation, options.seed);
  const std::vector<Skeleton> classes(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(sizes.size()));
  const std::vector<ClassTemplate> templates = build_templates(classes, options, "synth_tosca");
  for (const ClassTemplate& tpl : templates) write_template(folder, tpl);

  struct Job {
    std::size_t class_slot;
    int index_in_class;
  };
  std::vector<Job> jobs;
  for (std::size_t c = 0; c < sizes.size(); ++c)
    for (int j = 0; j < sizes[c]; ++j) jobs.push_back({c, j});
  std::vector<std::vector<std::pair<int, int>>> edges;
  for (const ClassTemplate& tpl : templates) edges.push_back(edge_list(tpl.rest));

  const Rng base(options.seed);
  std::vector<WrittenShape> written(jobs.size());
  Progress progress("synthetic:shapes synth_tosca", jobs.size(), "shapes");
  parallel_for(jobs.size(), [&](std::size_t index) {
    const Job& job = jobs[index];
    const ClassTemplate& tpl = templates[job.class_slot];
    Rng rng = base.split(kStreamToscaShape + 1000 * job.class_slot + static_cast<std::uint64_t>(job.index_in_class));
    // A TOSCA class is one character: a small per-shape build spread, then the per-shape nuisance.
    const Proportions build = random_proportions(tpl.skeleton, options.tosca_shape_variation, rng);
    const Subject subject = make_subject(tpl.skeleton, with_nuisance(build, options.shape_nuisance, rng));
    TriMesh shaped = apply_subject(tpl, subject);
    add_bumps(shaped, tpl, options.shape_nuisance, rng);
    const PoseParameters pose = random_pose(tpl.skeleton, rng);
    const TriMesh posed = apply_pose(shaped, tpl, subject, pose, options.pose_variation);
    const TriMesh at_rest = apply_subject(tpl, make_subject(tpl.skeleton, build));
    written[index].distortion = edge_distortion(posed, at_rest, edges[job.class_slot]);
    // Independent remeshing at a jittered resolution: a new topology and vertex count per shape.
    const double jitter = 1.0 + options.tosca_edge_jitter * rng.uniform(-1, 1);
    const double edge = target_edge(options) * jitter * std::sqrt(surface_area(posed));
    TriMesh remeshed = synthetic_detail::isotropic_remesh(posed, edge, kRemeshIterations);
    // Ground truth by projection onto the posed class template (indices into the template).
    const std::vector<int> correspondence = synthetic_detail::nearest_corner_of_closest_face(posed, remeshed.V);
    std::vector<int> side(correspondence.size());
    for (std::size_t v = 0; v < side.size(); ++v) side[v] = tpl.side[static_cast<std::size_t>(correspondence[v])];
    add_normal_noise(remeshed, options.noise_fraction * mean_edge_length(remeshed), rng);
    const std::string id = tpl.skeleton.name + "_" + two_digits(job.index_in_class);
    if (options.write_posed_templates) {
      // The transform center_and_normalize_area will apply to the shape, applied to the template.
      const Eigen::RowVector3d centroid = area_weighted_centroid(remeshed);
      const double scale = 1.0 / std::sqrt(surface_area(remeshed));
      TriMesh posed_copy = posed;
      posed_copy.V = (posed.V.rowwise() - centroid) * scale;
      write_off(folder / ("posed/" + id + ".off"), posed_copy);
    }
    written[index].entry = write_shape(folder, id, tpl.skeleton.name, std::move(remeshed), correspondence, side);
    progress.tick();
  });

  Manifest manifest;
  manifest.name = "synth_tosca";
  manifest.description =
      "Built-in synthetic stand-in for TOSCA: " + std::to_string(jobs.size()) + " articulated shapes in " +
      std::to_string(sizes.size()) +
      " classes (8 limb structures; near-duplicate classes: human_a/b/c differ by class-level proportions, "
      "variation " + format_number(options.tosca_variant_variation) + ", dog/wolf by a hand-set build; per-shape build spread " +
      format_number(options.tosca_shape_variation) + " and non-isometric nuisance " + format_number(options.shape_nuisance) +
      "), each independently remeshed; labels are classes. The correspondence file of a shape "
      "indexes the vertices of its class template meshes/template_<label>.off (ground truth by "
      "projection onto the posed template); there is no single reference shape.";
  manifest.label_kind = "class";
  manifest.synthetic = true;
  manifest.generator = generator_string(options);
  double distortion = 0, vertices = 0;
  for (const WrittenShape& w : written) {
    manifest.shapes.push_back(w.entry);
    distortion += w.distortion;
    vertices += w.entry.vertices;
  }
  write_manifest(folder / "manifest.yaml", manifest);
  summary.shapes = static_cast<int>(jobs.size());
  summary.classes = static_cast<int>(sizes.size());
  summary.mean_vertices = jobs.empty() ? 0 : vertices / static_cast<double>(jobs.size());
  summary.mean_edge_length_distortion = jobs.empty() ? 0 : distortion / static_cast<double>(jobs.size());
}

std::string summary_line(const SyntheticSummary& s) {
  std::ostringstream out;
  out.precision(17);
  // No timing here: the stamp, like every other file, depends on the options only.
  out << s.shapes << ' ' << s.classes << ' ' << s.mean_vertices << ' ' << s.mean_edge_length_distortion;
  return out.str();
}

void check_options(const SyntheticOptions& o) {
  if (o.faust_subjects < 1 || o.faust_poses < 1 || o.tosca_shapes < 1)
    throw InvalidInputError("synthetic options: faust_subjects, faust_poses and tosca_shapes must be positive");
  if (o.target_edge_length < 0 || o.target_edge_length > 0.2)
    throw InvalidInputError("synthetic options: target_edge_length must be in [0, 0.2] (area-normalised units)");
  if (o.subject_variation < 0 || o.subject_variation > 0.5 || o.pose_variation < 0 || o.pose_variation > 1.5 ||
      o.pose_subject_jitter < 0 || o.noise_fraction < 0 || o.noise_fraction > 0.05 || o.tosca_edge_jitter < 0 ||
      o.tosca_edge_jitter > 0.5 || o.shape_nuisance < 0 || o.shape_nuisance > 0.3 || o.tosca_shape_variation < 0 ||
      o.tosca_shape_variation > 0.5 || o.tosca_variant_variation < 0 || o.tosca_variant_variation > 0.5)
    throw InvalidInputError("synthetic options: a variation level is out of its range");
}

}  // namespace

namespace {

// A per-process staging folder name beside the view's folder.
std::string fmt_staging_name(const std::string& view) {
  const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
  return "." + view + ".staging-" + std::to_string(::getpid()) + "-" + std::to_string(ticks);
}

bool complete_with_hash(const std::filesystem::path& folder, const std::string& hash) {
  const std::filesystem::path stamp = folder / ".complete";
  if (!std::filesystem::exists(stamp) || !std::filesystem::exists(folder / "manifest.yaml")) return false;
  std::istringstream in(read_file(stamp));
  std::string stored;
  in >> stored;
  return stored == hash;
}

}  // namespace

std::string synthetic_options_tag(const SyntheticOptions& options) { return options_hash("options", options).substr(0, 12); }

std::filesystem::path ensure_synthetic_view(const std::filesystem::path& root, const std::string& view,
                                            const SyntheticOptions& options, SyntheticSummary* summary) {
  if (std::find(kSyntheticViews.begin(), kSyntheticViews.end(), view) == kSyntheticViews.end())
    throw UnknownNameError("synthetic view '" + view + "': expected synth_faust_reg or synth_tosca");
  check_options(options);
  const std::filesystem::path folder = root / view;
  const std::filesystem::path stamp = folder / ".complete";
  const std::filesystem::path manifest_path = folder / "manifest.yaml";
  const std::string hash = options_hash(view, options);

  SyntheticSummary result;
  result.view = view;
  if (std::filesystem::exists(stamp) && std::filesystem::exists(manifest_path)) {
    std::istringstream in(read_file(stamp));
    std::string stored_hash;
    in >> stored_hash >> result.shapes >> result.classes >> result.mean_vertices >> result.mean_edge_length_distortion;
    if (stored_hash == hash && in) {
      result.seconds = 0;  // reused, nothing generated
      if (summary) *summary = result;
      return manifest_path;
    }
  }
  // Missing, stale or partial (no stamp): generate from scratch into a private folder and rename
  // it into place, so concurrent processes (sharded runs) never see or delete a half-written view.
  const std::filesystem::path staging =
      root / fmt_staging_name(view);
  std::filesystem::remove_all(staging);
  const auto start = std::chrono::steady_clock::now();
  try {
    std::filesystem::create_directories(staging / "meshes");
    std::filesystem::create_directories(staging / "gt");
    std::filesystem::create_directories(staging / "side");
    if (options.write_posed_templates && view == "synth_tosca")
      std::filesystem::create_directories(staging / "posed");
    if (view == "synth_faust_reg")
      generate_faust(staging, options, result);
    else
      generate_tosca(staging, options, result);
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_file_atomic(staging / ".complete",
                      hash + "\n" + summary_line(result) + "\n");  // marks the folder complete
  } catch (const std::filesystem::filesystem_error& error) {
    // A failed generation (e.g. a full disk) leaves no partial folder behind for anyone to find.
    std::error_code ignored;
    std::filesystem::remove_all(staging, ignored);
    if (error.code().value() == ENOSPC || error.code().value() == EDQUOT)
      throw StorageError(error.path1().string() + ": no space left on device (" + error.code().message() +
                         ")");
    throw;
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove_all(staging, ignored);
    throw;
  }
  std::error_code error;
  std::filesystem::rename(staging, folder, error);
  if (error) {
    // Another process finished first (keep its copy) or a stale partial folder is in the way.
    if (complete_with_hash(folder, hash)) {
      std::filesystem::remove_all(staging);
      if (summary) *summary = result;
      return manifest_path;
    }
    std::filesystem::remove_all(folder);
    std::filesystem::rename(staging, folder);
  }
  log_info("synthetic " + view + ": " + std::to_string(result.shapes) + " shapes, " + std::to_string(result.classes) +
           " labels, " + std::to_string(static_cast<int>(result.mean_vertices)) + " vertices on average, mean edge distortion " +
           std::to_string(result.mean_edge_length_distortion));
  if (summary) *summary = result;
  return manifest_path;
}

TriMesh synthetic_benchmark_mesh(int target_vertices, std::uint64_t seed) {
  if (target_vertices < 100 || target_vertices > 2000000)
    throw InvalidInputError("synthetic_benchmark_mesh: target_vertices must be in [100, 2000000]");
  const Skeleton human = make_human();
  SyntheticOptions options;
  options.seed = seed;
  // Unit area, near-equilateral triangles: about two faces of area (√3/4) l² per vertex.
  const double target = static_cast<double>(target_vertices);
  const double unit_edge = std::sqrt(2.0 / (std::sqrt(3.0) * target));
  const TriMesh dense = mesh_skeleton_dense(human, unit_edge, mesher_seed(options, 0));
  double edge = unit_edge * std::sqrt(surface_area(dense));
  TriMesh best;
  for (int attempt = 0; attempt < 6; ++attempt) {
    TriMesh mesh = synthetic_detail::isotropic_remesh(dense, edge, kRemeshIterations);
    const double count = mesh.num_vertices();
    if (best.num_vertices() == 0 || std::abs(count - target) < std::abs(best.num_vertices() - target)) best = std::move(mesh);
    if (std::abs(count - target) <= 0.01 * target) break;
    edge *= std::sqrt(count / target);  // vertex count scales as 1 / l²
  }
  if (std::abs(best.num_vertices() - target) > 0.01 * target)
    log_warning("synthetic_benchmark_mesh: " + std::to_string(best.num_vertices()) + " vertices, target " +
                std::to_string(target_vertices));
  center_and_normalize_area(best);
  require_valid(best, "synthetic benchmark mesh");
  return best;
}

}  // namespace pr

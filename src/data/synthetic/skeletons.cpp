// Skeleton classes of the synthetic benchmark: parts (tapered capsules and ellipsoids) with their
// joints, the smooth-union signed distance the mesher samples, and class-level proportions.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "data/synthetic/internal.h"

namespace pr::synthetic_detail {

// Rng stream of the class-level proportions of near-duplicate TOSCA-like classes (the other
// stream families are listed with the views, views.cpp).
constexpr std::uint64_t kStreamVariant = 6ull << 20;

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
  return part.ellipsoid ? sdf_ellipsoid(p, part.a, part.radii)
                        : sdf_round_cone(p, part.a, part.b, part.ra, part.rb);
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
      if (side == 0)
        last_left_ = index;
      else
        mirror_of_[last_left_] = index;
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
      const auto& segment_joints =
          joints.empty() ? std::vector<JointAxis>{} : joints[std::min(i, joints.size() - 1)];
      part.joints = mirrored ? mirror_joints(segment_joints) : segment_joints;
      part.group = first_group + static_cast<int>(i);
      const int index = add(part, i > 0);
      if (!mirrored)
        left_chain_.push_back(index);
      else
        mirror_of_[left_chain_[left_chain_.size() - (points.size() - 1) + i]] = index;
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
  const int chest =
      b.ellipsoid({0, 1.29, 0}, {0.18, 0.23, 0.115}, pelvis, {0, 1.1, 0}, {{kX, -12, 25}, {kY, -25, 25}});
  const int neck = b.chain({{0, 1.48, 0}, {0, 1.6, 0.01}}, {0.06, 0.055}, chest, {{{kX, -10, 15}}}, false);
  b.ellipsoid({0, 1.7, 0.02}, {0.09, 0.115, 0.1}, neck, {0, 1.6, 0.01}, {{kX, -25, 25}, {kY, -45, 45}});
  const std::vector<std::vector<JointAxis>> arm_joints = {
      {{kZ, -5, 55}, {-kX, -30, 70}}, {{-kX, 0, 80}, {kY, -20, 20}}, {{kZ, -25, 25}}};
  b.chain({{0.19, 1.43, 0}, {0.33, 1.17, 0}, {0.43, 0.93, 0.02}, {0.48, 0.82, 0.03}},
          {0.052, 0.043, 0.034, 0.032}, chest, arm_joints, true);
  const std::vector<std::vector<JointAxis>> leg_joints = {
      {{-kX, -25, 50}, {kZ, -2, 25}}, {{kX, 0, 70}}, {{kX, -20, 20}}};
  b.chain({{0.09, 0.93, 0}, {0.11, 0.52, 0}, {0.12, 0.1, 0}, {0.12, 0.05, 0.15}},
          {0.085, 0.058, 0.042, 0.036}, pelvis, leg_joints, true);
  return b.build();
}

Skeleton make_gorilla() {
  SkeletonBuilder b("gorilla", 0.05);
  const int pelvis = b.ellipsoid({0, 0.75, 0}, {0.2, 0.14, 0.15}, -1, {0, 0.75, 0});
  const int chest =
      b.ellipsoid({0, 1.08, 0.06}, {0.3, 0.28, 0.2}, pelvis, {0, 0.85, 0.02}, {{kX, -15, 20}, {kY, -20, 20}});
  const int neck = b.chain({{0, 1.3, 0.1}, {0, 1.4, 0.15}}, {0.1, 0.09}, chest, {{{kX, -10, 15}}}, false);
  b.ellipsoid({0, 1.46, 0.2}, {0.12, 0.13, 0.13}, neck, {0, 1.4, 0.15}, {{kX, -20, 20}, {kY, -40, 40}});
  const std::vector<std::vector<JointAxis>> arm_joints = {
      {{kZ, -20, 40}, {-kX, -35, 55}}, {{-kX, 0, 60}}, {{-kX, -20, 20}}};
  b.chain({{0.3, 1.22, 0.05}, {0.45, 0.82, 0.1}, {0.5, 0.4, 0.15}, {0.52, 0.24, 0.2}},
          {0.085, 0.07, 0.058, 0.06}, chest, arm_joints, true);
  const std::vector<std::vector<JointAxis>> leg_joints = {
      {{-kX, -20, 40}, {kZ, -5, 20}}, {{kX, 0, 50}}, {{kX, -15, 15}}};
  b.chain({{0.13, 0.68, 0}, {0.21, 0.4, 0.08}, {0.21, 0.08, 0}, {0.21, 0.05, 0.15}},
          {0.095, 0.07, 0.055, 0.05}, pelvis, leg_joints, true);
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
  const int chest = b.ellipsoid({0, H, L * 0.2}, {s.body_rx * 1.05, s.body_ry * 1.08, L * 0.38}, hind,
                                {0, H, 0}, {{kX, -10, 10}, {kY, -14, 14}});
  const double paw = s.leg_radius * 0.9;
  const double top = H - 0.35 * s.body_ry;
  const double drop = top - paw;
  const std::vector<std::vector<JointAxis>> front_joints = {
      {{-kX, -25, 30}, {kZ, -8, 12}}, {{-kX, -5, 45}}, {{kX, -25, 25}}};
  const std::vector<std::vector<JointAxis>> hind_joints = {
      {{-kX, -25, 30}, {kZ, -8, 12}}, {{kX, -40, 10}}, {{-kX, -25, 25}}};
  const double xf = s.body_rx * 0.6;
  const double zf = L * 0.4, zh = -L * 0.4;
  b.chain({{xf, top, zf},
           {xf, top - 0.5 * drop, zf + 0.02 * L},
           {xf, paw + 0.12 * drop, zf},
           {xf, paw, zf + 0.09 * L}},
          {s.leg_radius * 1.35, s.leg_radius, s.leg_radius * 0.8, paw}, chest, front_joints, true);
  b.chain({{xf, top, zh},
           {xf, top - 0.45 * drop, zh - 0.06 * L},
           {xf, paw + 0.15 * drop, zh - 0.01 * L},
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
    const int head = b.ellipsoid(head_center, {0.8 * s.head_radius, 0.85 * s.head_radius, s.head_radius},
                                 neck, neck_end, {{kX, -20, 25}, {kY, -30, 30}});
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
  const int neck =
      b.chain({{0, 1.48 + y0, z0}, {0, 1.6 + y0, z0 + 0.01}}, {0.06, 0.055}, chest, {{{kX, -10, 15}}}, false);
  b.ellipsoid({0, 1.7 + y0, z0 + 0.02}, {0.09, 0.115, 0.1}, neck, {0, 1.6 + y0, z0 + 0.01},
              {{kX, -25, 25}, {kY, -45, 45}});
  b.chain({{0.2, 1.43 + y0, z0},
           {0.34, 1.17 + y0, z0},
           {0.44, 0.93 + y0, z0 + 0.02},
           {0.49, 0.82 + y0, z0 + 0.03}},
          {0.052, 0.043, 0.034, 0.032}, chest,
          {{{kZ, -5, 55}, {-kX, -30, 70}}, {{-kX, 0, 80}}, {{kZ, -25, 25}}}, true);
  return b.build();
}

Skeleton make_dinosaur() {
  SkeletonBuilder b("dinosaur", 0.07);
  const int hips = b.ellipsoid({0, 1.1, 0}, {0.22, 0.25, 0.36}, -1, {0, 1.1, 0});
  const int chest =
      b.ellipsoid({0, 1.2, 0.45}, {0.2, 0.24, 0.3}, hips, {0, 1.15, 0.2}, {{kX, -12, 12}, {kY, -15, 15}});
  const int neck = b.chain({{0, 1.32, 0.68}, {0, 1.58, 0.92}}, {0.13, 0.1}, chest,
                           {{{kX, -25, 20}, {kY, -30, 30}}}, false);
  b.ellipsoid({0, 1.68, 1.08}, {0.13, 0.14, 0.25}, neck, {0, 1.58, 0.92}, {{kX, -20, 20}, {kY, -30, 30}});
  b.chain({{0.16, 1.1, 0.66}, {0.25, 0.92, 0.75}, {0.27, 0.8, 0.86}}, {0.05, 0.04, 0.035}, chest,
          {{{-kX, -30, 40}, {kZ, -10, 20}}, {{-kX, 0, 50}}}, true);
  b.chain({{0.2, 0.98, 0}, {0.26, 0.6, 0.16}, {0.26, 0.2, -0.05}, {0.26, 0.06, 0.17}},
          {0.13, 0.09, 0.065, 0.06}, hips,
          {{{-kX, -25, 40}, {kZ, -8, 15}}, {{kX, -15, 40}}, {{-kX, -20, 20}}}, true);
  b.chain({{0, 1.15, -0.3}, {0, 1.1, -0.8}, {0, 1.0, -1.3}, {0, 0.9, -1.75}, {0, 0.82, -2.1}},
          {0.2, 0.14, 0.095, 0.06, 0.04}, hips, {{{kX, -15, 15}, {kY, -25, 25}}}, false);
  return b.build();
}

Skeleton make_bird() {
  SkeletonBuilder b("bird", 0.03);
  const int body = b.ellipsoid({0, 0.5, 0}, {0.13, 0.13, 0.22}, -1, {0, 0.5, 0});
  const int neck = b.chain({{0, 0.58, 0.16}, {0, 0.72, 0.25}}, {0.07, 0.06}, body,
                           {{{kX, -20, 20}, {kY, -25, 25}}}, false);
  const int head = b.ellipsoid({0, 0.78, 0.28}, {0.075, 0.075, 0.085}, neck, {0, 0.72, 0.25},
                               {{kX, -25, 25}, {kY, -40, 40}});
  b.chain({{0, 0.77, 0.34}, {0, 0.75, 0.45}}, {0.036, 0.016}, head, {}, false);
  b.mirrored_ellipsoid({0.27, 0.58, 0}, {0.17, 0.04, 0.11}, body, {0.1, 0.58, 0},
                       {{kZ, -35, 35}, {kX, -12, 12}});
  b.mirrored_ellipsoid({0.58, 0.58, -0.03}, {0.17, 0.035, 0.085}, b.last_left(), {0.42, 0.58, -0.01},
                       {{kZ, -30, 30}, {kY, -12, 12}});
  b.chain({{0.06, 0.41, 0.02}, {0.08, 0.23, 0.07}, {0.08, 0.06, 0.0}, {0.08, 0.035, 0.1}},
          {0.035, 0.027, 0.023, 0.021}, body,
          {{{-kX, -25, 30}, {kZ, -8, 12}}, {{kX, -10, 40}}, {{-kX, -20, 20}}}, true);
  b.ellipsoid({0, 0.52, -0.3}, {0.1, 0.035, 0.13}, body, {0, 0.5, -0.18}, {{kX, -20, 20}, {kY, -15, 15}});
  return b.build();
}

double part_thickness(const Part& part) {
  return part.ellipsoid ? part.radii.minCoeff() : std::min(part.ra, part.rb);
}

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
      const double a = std::pow(part.radii.x(), p), b = std::pow(part.radii.y(), p),
                   c = std::pow(part.radii.z(), p);
      area += 4 * kPi * std::pow((a * b + a * c + b * c) / 3, 1 / p);
    } else {
      const double mean_radius = 0.5 * (part.ra + part.rb);
      area += 2 * kPi * mean_radius * (part.b - part.a).norm() + 2 * kPi * mean_radius * mean_radius;
    }
  }
  return area;
}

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
      const Matrix3d parent_stretch =
          part_axis_scaling(rest[p], proportions.along[static_cast<std::size_t>(rest[p].group)],
                            proportions.radial[static_cast<std::size_t>(rest[p].group)]);
      part.pivot = skeleton.parts[p].pivot + parent_stretch * (old_part.pivot - rest[p].pivot);
    }
    const auto map = [&](const Vector3d& x) -> Vector3d {
      return part.pivot + stretch * (x - old_part.pivot);
    };
    part.a = map(old_part.a);
    if (old_part.ellipsoid) {
      part.radii =
          (stretch * old_part.radii.asDiagonal()).colwise().norm().transpose();  // axis-aligned stretch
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

}  // namespace pr::synthetic_detail

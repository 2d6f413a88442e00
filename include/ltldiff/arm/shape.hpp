// ltldiff/arm/shape.hpp — the convex primitives of the arm world (box, cylinder, capsule), each
// placed in its owner's frame, and the geometric questions the world asks of them without a
// collision library: extent along a direction, lowest and highest points, point containment,
// and the footprint on the table plane.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/frame.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

enum class shape_kind : std::uint8_t { box, cylinder, capsule };

// A primitive centred at `pose` (in the owner's frame). A box has full edge lengths `size`
// along its local axes; a cylinder and a capsule have `radius` and `length` along their local
// z (a capsule's length is that of its core segment, so its ends reach radius beyond it) — the
// conventions of FCL's Box, Cylinder and Capsule, which the collision model builds from them.
// Invariant: sizes are finite and > 0.
struct shape {
  shape_kind kind = shape_kind::box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box only
  double radius = 0;                               // cylinder, capsule
  double length = 0;                               // cylinder, capsule
  frame<> pose;

  [[nodiscard]] static shape box(double x, double y, double z, const frame<>& at = {}) {
    check(x > 0 && y > 0 && z > 0 && std::isfinite(x + y + z), "box edges");
    shape s;
    s.kind = shape_kind::box;
    s.size = Eigen::Vector3d(x, y, z);
    s.pose = at;
    return s;
  }
  [[nodiscard]] static shape cylinder(double radius, double length, const frame<>& at = {}) {
    return round(shape_kind::cylinder, radius, length, at);
  }
  [[nodiscard]] static shape capsule(double radius, double length, const frame<>& at = {}) {
    return round(shape_kind::capsule, radius, length, at);
  }
  // The capsule of radius r around the segment from a to b (a ≠ b), both in the owner's frame.
  [[nodiscard]] static shape capsule_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                             double radius) {
    const Eigen::Vector3d d = b - a;
    const double n = d.norm();
    check(n > 0 && std::isfinite(n), "capsule segment");
    frame<> at;
    at.rotation = rotation_from_z(d / n);
    at.translation = (a + b) / 2;
    return capsule(radius, n, at);
  }

 private:
  // The rotation taking z to the direction u. Where u points up (u_z ≥ 0: every capsule of the
  // Panda's model), bit for bit Eigen's Quaternion::FromTwoVectors(UnitZ, u); where it points
  // down, the half turn about x followed by the short turn from -z to u, which stays accurate
  // near -z where 1 + u_z cancels (and needs no JacobiSVD, whose instantiation in
  // FromTwoVectors cost seconds of compile time in every translation unit of the arm world).
  static Eigen::Matrix3d rotation_from_z(const Eigen::Vector3d& u) {
    const Eigen::Vector3d v = u.normalized();
    const double c = v.z();
    if (c < 0) {
      const double s = std::sqrt((1 - c) * 2), inverse = 1 / s;
      return Eigen::Quaterniond(s * 0.5, v.y() * inverse, -v.x() * inverse, 0.0)
                 .toRotationMatrix() *
             Eigen::Vector3d(1, -1, -1).asDiagonal();
    }
    const double s = std::sqrt((1 + c) * 2), inverse = 1 / s;
    return Eigen::Quaterniond(s * 0.5, -v.y() * inverse, v.x() * inverse, 0.0).toRotationMatrix();
  }
  static void check(bool ok, const char* what) {
    if (!ok) throw error::create(std::string("ltldiff::arm::shape: ") + what + " must be > 0");
  }
  static shape round(shape_kind kind, double radius, double length, const frame<>& at) {
    check(radius > 0 && std::isfinite(radius), "radius");
    check(length > 0 && std::isfinite(length), "length");
    shape s;
    s.kind = kind;
    s.radius = radius;
    s.length = length;
    s.pose = at;
    return s;
  }
};

// True if the shape keeps the invariant (finite sizes > 0, a finite pose with a rotation):
// what the factories make; a default-constructed shape (a zero box) does not.
[[nodiscard]] inline bool valid(const shape& s) {
  const bool sizes = s.kind == shape_kind::box
                         ? (s.size.array() > 0).all() && s.size.allFinite()
                         : s.radius > 0 && s.length > 0 && std::isfinite(s.radius + s.length);
  const Eigen::Matrix3d& r = s.pose.rotation;
  return sizes && r.allFinite() && s.pose.translation.allFinite() &&
         (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 && r.determinant() > 0;
}

// Half the shape's width along the unit direction `u` (world), when the shape's own frame is
// `world` (owner pose · shape pose): its support function h(u) = max over the shape of x·u,
// measured from its centre.
[[nodiscard]] inline double half_extent(const shape& s, const frame<>& world,
                                        const Eigen::Vector3d& u) {
  const Eigen::Vector3d local = world.rotation.transpose() * u;  // u in the shape's axes
  switch (s.kind) {
    case shape_kind::box:
      return 0.5 * local.cwiseAbs().dot(s.size);
    case shape_kind::cylinder:
      return s.radius * std::sqrt(std::max(0.0, 1 - local.z() * local.z())) +
             0.5 * s.length * std::abs(local.z());
    case shape_kind::capsule:
      return s.radius * local.norm() + 0.5 * s.length * std::abs(local.z());
  }
  return 0;
}

// True if the world point lies inside the shape grown by `margin` (m, may be negative).
[[nodiscard]] inline bool contains(const shape& s, const frame<>& world, const Eigen::Vector3d& p,
                                   double margin = 0) {
  const Eigen::Vector3d x = world.rotation.transpose() * (p - world.translation);
  switch (s.kind) {
    case shape_kind::box:
      return ((x.cwiseAbs() - s.size / 2).array() <= margin).all();
    case shape_kind::cylinder:
      return std::hypot(x.x(), x.y()) <= s.radius + margin &&
             std::abs(x.z()) <= s.length / 2 + margin;
    case shape_kind::capsule: {
      const double z = std::clamp(x.z(), -s.length / 2, s.length / 2);
      return (x - Eigen::Vector3d(0, 0, z)).norm() <= s.radius + margin;
    }
  }
  return false;
}

// The width a gripper closing along the unit direction `u` (world) meets, its fingers `pad`
// wide along the unit direction `across` (⊥ u) and centred on the point p: for a box, the
// extent along u of the part of the box within the pads' slab |across · (x − p)| ≤ pad / 2 (0 if
// the slab misses the box) — so a long bar turned a little is still about its own thickness
// between the fingers, not its projected length; for round shapes, their whole width along u.
[[nodiscard]] inline double closing_width(const shape& s, const frame<>& world,
                                          const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                                          const Eigen::Vector3d& across, double pad) {
  if (s.kind != shape_kind::box) return 2 * half_extent(s, world, u);
  const Eigen::Vector3d h = s.size / 2, t = world.rotation.transpose() * across;
  const double centre = t.dot(world.rotation.transpose() * (p - world.translation)), r = pad / 2;
  if (std::abs(centre) > h.dot(t.cwiseAbs()) + r) return 0;
  // max d · x over the box within the slab, by LP duality: the least over λ of
  // Σ h_k |d_k − λ t_k| + λ · centre + |λ| · r, a convex broken line whose minimum lies at a
  // break (λ = 0 or d_k / t_k).
  const auto support = [&](const Eigen::Vector3d& d) {
    const auto dual = [&](double l) {
      return h.dot((d - l * t).cwiseAbs()) + l * centre + std::abs(l) * r;
    };
    double best = dual(0);
    for (int k = 0; k < 3; ++k)
      if (std::abs(t[k]) > 1e-12) best = std::min(best, dual(d[k] / t[k]));
    return best;
  };
  const Eigen::Vector3d d = world.rotation.transpose() * u;
  return support(d) + support(-d);
}

// The shape's outline in an orthographic view onto the plane spanned by the orthonormal world
// directions u and v, as a convex polygon in (u, v) coordinates, counter-clockwise: exact for
// boxes; round outlines are sampled with `round_vertices` points per circle, which lie on the
// circle (so the polygon sits inside the true outline by at most r (1 − cos(π / n)), 0.5% of r
// at n = 32).
[[nodiscard]] inline std::vector<Eigen::Vector2d> outline(const shape& s, const frame<>& world,
                                                          const Eigen::Vector3d& u,
                                                          const Eigen::Vector3d& v,
                                                          int round_vertices = 32) {
  if (round_vertices < 3)
    throw error::create("ltldiff::arm::outline: round outlines need at least 3 vertices");
  std::vector<Eigen::Vector3d> points;
  if (s.kind == shape_kind::box) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5,
                                   (k & 4) ? 0.5 : -0.5);
      points.push_back(world.apply(corner.cwiseProduct(s.size)));
    }
  } else {
    // A cylinder's outline is that of its two end circles; a capsule's that of two spheres,
    // whose shadows are circles of its radius around the projected segment ends.
    const Eigen::Vector3d axis = world.rotation.col(2);
    for (const double end : {-0.5, 0.5}) {
      const Eigen::Vector3d c = world.translation + end * s.length * axis;
      for (int k = 0; k < round_vertices; ++k) {
        const double a = 2 * std::numbers::pi * k / round_vertices;
        const Eigen::Vector3d dir = std::cos(a) * u + std::sin(a) * v;
        if (s.kind == shape_kind::capsule) {
          points.push_back(c + s.radius * dir);
        } else {
          // The end circle's rim point furthest along dir: dir with its axis part removed.
          const Eigen::Vector3d in_plane = dir - dir.dot(axis) * axis;
          const double n = in_plane.norm();
          points.push_back(n > 1e-12 ? Eigen::Vector3d(c + s.radius * in_plane / n) : c);
        }
      }
    }
  }
  // Convex hull of the projections (Andrew's monotone chain).
  std::vector<Eigen::Vector2d> p;
  p.reserve(points.size());
  for (const Eigen::Vector3d& q : points) p.emplace_back(q.dot(u), q.dot(v));
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  return hull;
}

// The outline seen from above: the footprint on the table plane, in world (x, y).
[[nodiscard]] inline std::vector<Eigen::Vector2d> footprint(const shape& s, const frame<>& world,
                                                            int round_vertices = 32) {
  return outline(s, world, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), round_vertices);
}

// True if two convex polygons (counter-clockwise) overlap by more than `margin` (m) along every
// separating-axis candidate: touching outlines, or overlaps thinner than the margin, do not.
[[nodiscard]] inline bool overlap(const std::vector<Eigen::Vector2d>& a,
                                  const std::vector<Eigen::Vector2d>& b, double margin = 0) {
  const auto separated_by_edges_of = [margin](const std::vector<Eigen::Vector2d>& p,
                                              const std::vector<Eigen::Vector2d>& q) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d e = p[(i + 1) % p.size()] - p[i];
      const double n = e.norm();
      if (n == 0) continue;
      const Eigen::Vector2d normal(e.y() / n, -e.x() / n);
      constexpr double inf = std::numeric_limits<double>::infinity();
      double pmin = inf, pmax = -inf, qmin = inf, qmax = -inf;
      for (const auto& v : p)
        pmin = std::min(pmin, v.dot(normal)), pmax = std::max(pmax, v.dot(normal));
      for (const auto& v : q)
        qmin = std::min(qmin, v.dot(normal)), qmax = std::max(qmax, v.dot(normal));
      if (std::min(pmax, qmax) - std::max(pmin, qmin) <= margin) return true;
    }
    return false;
  };
  if (a.empty() || b.empty()) return false;
  return !separated_by_edges_of(a, b) && !separated_by_edges_of(b, a);
}

}  // namespace ltldiff::arm

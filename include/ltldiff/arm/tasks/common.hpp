// ltldiff/arm/tasks/common.hpp — what the eleven task definitions share: RoboFactory's one-sided
// randomisation, object proxies, the "X on Y" test, and the proposition building blocks
// (held, has held, heights, distances) as margins.
#pragma once

#include <cmath>
#include <cstddef>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ltldiff/arm/detail/uniform.hpp"
#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/margin.hpp"
#include "ltldiff/arm/panda.hpp"
#include "ltldiff/arm/script.hpp"
#include "ltldiff/arm/shape.hpp"
#include "ltldiff/arm/task.hpp"
#include "ltldiff/arm/world.hpp"

namespace ltldiff::arm::tasks {

inline constexpr double pi = std::numbers::pi;
inline constexpr double degree = pi / 180;

// RoboFactory's randomisation: p0 + s · U[0, 1) (s < 0 gives (p0 + s, p0]).
[[nodiscard]] inline double draw(std::mt19937_64& engine, double p0, double s) {
  return p0 + s * detail::unit_draw(engine);
}
// A uniform yaw in [0, 2π) (the small cubes' random_quaternions).
[[nodiscard]] inline double draw_yaw(std::mt19937_64& engine) {
  return 2 * pi * detail::unit_draw(engine);
}

[[nodiscard]] inline frame<> pose_at(double x, double y, double z, double yaw = 0) {
  return frame<>::offset(x, y, z) * frame<>::rotation_z(yaw);
}

// An arm base with the rest pose, joint 4 changed where the task's config does.
[[nodiscard]] inline arm_base base_at(double x, double y, double yaw, double j4 = -5 * pi / 8) {
  arm_base b{x, y, yaw, panda_rest_pose()};
  b.q[3] = j4;
  return b;
}

// A box proxy whose origin is `origin_height` above its bottom face (RoboFactory's mesh origins
// sit at the centre for cubes, at the bottom for the meat).
[[nodiscard]] inline object_spec box_object(std::string name, const Eigen::Vector3d& size,
                                            const frame<>& pose, double origin_height) {
  return {std::move(name),
          {shape::box(size.x(), size.y(), size.z(),
                      frame<>::offset(0, 0, size.z() / 2 - origin_height))},
          pose};
}
// The meat (Pick Meat, Place Food, the camera tasks): a box 0.10 × 0.05 × 0.03 m (length along
// its x) with its origin at its bottom, where RoboFactory's mesh origin lies (it spawns at z = 0).
[[nodiscard]] inline object_spec meat_object(double x, double y, double yaw) {
  return box_object("meat", {0.10, 0.05, 0.03}, pose_at(x, y, 0, yaw), 0);
}
// The shoe (Pass Shoe, Long Pipeline Delivery): a box 0.22 × 0.06 × 0.07 m with its origin at its
// centre (RoboFactory's origin sits 0.042 above the table, about half the mesh's height).
[[nodiscard]] inline object_spec shoe_object(double x, double y, double yaw) {
  return box_object("shoe", {0.22, 0.06, 0.07}, pose_at(x, y, 0.035, yaw), 0.035);
}

// RoboFactory's cube: half-size 0.02, origin at the centre.
[[nodiscard]] inline object_spec cube(std::string name, double x, double y, double yaw) {
  return box_object(std::move(name), Eigen::Vector3d::Constant(0.04), pose_at(x, y, 0.02, yaw),
                    0.02);
}

// ---- propositions ---------------------------------------------------------------------------

// Agent i holds object j (the grasp model's verdict: arm/margin.hpp's grasp_margin).
[[nodiscard]] inline margin held(const margin_context& c, std::size_t i, std::size_t j) {
  return grasp_margin(c, i, j);
}
// Agent i has held object j at some step (the world's latch), or holds it now.
[[nodiscard]] inline margin has_held(const margin_context& c, std::size_t i, std::size_t j) {
  const margin now = grasp_margin(c, i, j);
  if ((c.state().object(j).ever_held_by >> i) & 1)
    return max(now, c.constant(2 * c.state().options().release_slack));
  return now;
}
// No agent holds object j: min over agents of −held, so > 0 exactly when nobody holds it.
[[nodiscard]] inline margin held_by_none(const margin_context& c, std::size_t j) {
  margin m = -grasp_margin(c, 0, j);
  for (std::size_t i = 1; i < c.state().arms(); ++i) m = min(m, -grasp_margin(c, i, j));
  return m;
}
// The object's origin above height z (m).
[[nodiscard]] inline margin height_above(const margin_context& c, std::size_t j, double z) {
  return coordinate(c.object_point(j), 2) - z;
}
// The horizontal distance from a to b below r.
[[nodiscard]] inline margin xy_within(const tracked_point& a, const tracked_point& b, double r) {
  return r - xy_distance(a, b);
}
// RoboFactory's "X on Y" for cubes of half-size 0.02 (robofactory-tasks.md, summary):
// ‖xy(X − Y)‖ ≤ 0.02·√2 + 0.005 and |z_X − z_Y − 0.04| ≤ 0.005, as the smaller margin.
inline constexpr double on_top_xy = 0.02 * std::numbers::sqrt2 + 0.005;
[[nodiscard]] inline margin on_top_xy_margin(const margin_context& c, std::size_t x,
                                             std::size_t y) {
  return xy_within(c.object_point(x), c.object_point(y), on_top_xy);
}
[[nodiscard]] inline margin on_top_z_margin(const margin_context& c, std::size_t x, std::size_t y) {
  const margin dz = coordinate(c.object_point(x), 2) - coordinate(c.object_point(y), 2);
  return 0.005 - abs(dz - 0.04);
}
[[nodiscard]] inline margin on_top(const margin_context& c, std::size_t x, std::size_t y) {
  return min(on_top_xy_margin(c, x, y), on_top_z_margin(c, x, y));
}
[[nodiscard]] inline bool on_top(const world& w, std::size_t x, std::size_t y) {
  const Eigen::Vector3d d = w.object(x).pose.translation - w.object(y).pose.translation;
  return std::hypot(d.x(), d.y()) <= on_top_xy && std::abs(d.z() - 0.04) <= 0.005;
}
[[nodiscard]] inline double xy_distance(const world& w, std::size_t j, const Eigen::Vector2d& p) {
  return (w.object(j).pose.translation.head<2>() - p).norm();
}
// Object j's tilt — the angle (rad) between its local z axis and world z — below `angle`, as
// angle − tilt: tilt = atan2(‖xy(u − o)‖, z(u − o)) for its origin o and the point u one metre
// up its local z, so the gradient follows the holders' joints while it is
// carried (zero while it rests). Like abs, it has a kink at zero tilt.
[[nodiscard]] inline margin tilt_below(const margin_context& c, std::size_t j, double angle) {
  const tracked_point o = c.object_point(j), u = c.object_point(j, Eigen::Vector3d::UnitZ());
  const margin s = xy_distance(u, o);                       // sin(tilt)
  const margin k = coordinate(u, 2) - coordinate(o, 2);     // cos(tilt)
  const double r2 = s.value * s.value + k.value * k.value;  // 1, up to rounding
  const margin tilt{std::atan2(s.value, k.value),
                    (k.value * s.gradient - s.value * k.gradient) / r2};
  return angle - tilt;
}

// ---- scripted solutions ---------------------------------------------------------------------

// A top-down grasp of object j at a point given in its frame, closing across its local x or y
// (`across_y`: the closing axis is the object's y, e.g. the meat's 0.05 width), the half turn
// taken that keeps the wrist nearest its current heading.
[[nodiscard]] inline frame<> grasp_from_above(const world& w, std::size_t agent, std::size_t j,
                                              const Eigen::Vector3d& local, bool across_y) {
  const frame<>& pose = w.object(j).pose;
  const double yaw = yaw_of(pose.rotation) + (across_y ? pi / 2 : 0);
  return top_down(pose.apply(local), nearest_closing_yaw(w, agent, yaw, true));
}
// RoboFactory's OBB grasp of a cube: top-down at its centre, closing along the horizontal face
// normal nearest the current closing axis.
[[nodiscard]] inline frame<> cube_grasp(const world& w, std::size_t agent, std::size_t j) {
  const frame<>& pose = w.object(j).pose;
  return top_down(pose.translation, nearest_closing_yaw(w, agent, yaw_of(pose.rotation)));
}
[[nodiscard]] inline frame<> shifted(frame<> f, const Eigen::Vector3d& by) {
  f.translation += by;
  return f;
}
[[nodiscard]] inline frame<> raised(const frame<>& f, double dz) {
  return shifted(f, Eigen::Vector3d(0, 0, dz));
}

// The TCP pose with rotation `rotation` that brings the point `local` of object j (its origin
// by default) to `at` (world), the object keeping its present pose in the agent's TCP frame —
// exact while the agent holds it, since a held object moves rigidly with the TCP.
[[nodiscard]] inline frame<> placing(const world& w, std::size_t agent, std::size_t j,
                                     const Eigen::Vector3d& at, const Eigen::Matrix3d& rotation,
                                     const Eigen::Vector3d& local = Eigen::Vector3d::Zero()) {
  const Eigen::Vector3d in_tcp = w.arm(agent).tcp.inverse().apply(w.object(j).pose.apply(local));
  frame<> f;
  f.rotation = rotation;
  f.translation = at - rotation * in_tcp;
  return f;
}

// The same, keeping the TCP's present rotation.
[[nodiscard]] inline frame<> placing(const world& w, std::size_t agent, std::size_t j,
                                     const Eigen::Vector3d& at,
                                     const Eigen::Vector3d& local = Eigen::Vector3d::Zero()) {
  return placing(w, agent, j, at, w.arm(agent).tcp.rotation, local);
}

// The TCP pose that carries object j's origin (where it is held) to the table point xy,
// keeping its height.
[[nodiscard]] inline frame<> carry_to(const world& w, std::size_t agent, std::size_t j,
                                      const Eigen::Vector2d& xy) {
  const double z = w.object(j).pose.translation.z();
  return placing(w, agent, j, Eigen::Vector3d(xy.x(), xy.y(), z));
}

// Agent i's base position on the table.
[[nodiscard]] inline Eigen::Vector2d base_xy(const world& w, std::size_t agent) {
  return w.arm(agent).base.translation.head<2>();
}

// TCP poses that one scripted step remembers for a later one ("move back to the lifted pose"):
// the steps of one solution() share it through a std::shared_ptr, made fresh per solution().
// An agent whose pose was never remembered (its step dropped by a script_edit) reads as its
// present TCP, so the later move stays plannable and does nothing.
class pose_memory {
 public:
  // The pose the agent's planned commands end at, so a step may remember right after planning
  // a move, whether the executor plays it at once or later.
  void remember(const executor& x, std::size_t agent) { poses_[agent] = x.planned_tcp(agent); }
  [[nodiscard]] frame<> recall(const executor& x, std::size_t agent) const {
    const auto it = poses_.find(agent);
    return it == poses_.end() ? x.planned_tcp(agent) : it->second;
  }

 private:
  std::map<std::size_t, frame<>> poses_;
};

// The TCP pose f turned by `angle` (rad) about the horizontal axis through its origin across the
// line from the agent's base, so that its approach axis (TCP z) leans away from the base. For a
// top-down pose the wrist, 0.21 m up the approach axis, draws back toward the base, and the TCP
// reaches about 0.21 · sin(angle) further out than top-down: for targets at the edge of reach.
[[nodiscard]] inline frame<> leaning_out(const world& w, std::size_t agent, frame<> f,
                                         double angle) {
  Eigen::Vector3d out = f.translation - w.arm(agent).base.translation;
  out.z() = 0;
  if (out.norm() == 0) return f;
  const Eigen::Vector3d axis = Eigen::Vector3d(0, 0, -1).cross(out.normalized());
  f.rotation = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * f.rotation;
  return f;
}

// Makes the first of the candidate moves that plans — RoboFactory's solutions try variants of a
// pose (yaws about the functional axis, an extra grasp yaw) and keep the first plannable one.
// A candidate that does not plan leaves the world untouched (executor::move plans before it
// moves); if none plans, the last one's plan_error propagates.
inline void move_first_plannable(executor& x,
                                 const std::vector<std::vector<tcp_target>>& candidates) {
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    try {
      x.move(candidates[k]);
      return;
    } catch (const plan_error&) {
      if (k + 1 == candidates.size()) throw;
    }
  }
}

}  // namespace ltldiff::arm::tasks

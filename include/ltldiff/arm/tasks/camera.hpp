// ltldiff/arm/tasks/camera.hpp — what Camera Alignment and Take Photo share: the pedestal,
// camera and meat proxies, the camera's lens axis and its two side grasps, the meat's grasp,
// and the proposition "camera aligned with object" as a margin.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/margin.hpp"
#include "ltldiff/arm/script.hpp"
#include "ltldiff/arm/shape.hpp"
#include "ltldiff/arm/tasks/common.hpp"
#include "ltldiff/arm/world.hpp"

namespace ltldiff::arm::tasks::camera {

// Object indices, in the order of objects().
inline constexpr std::size_t pedestal = 0, body = 1, meat = 2;

// Camera proxy (robofactory-tasks.md §13; the mesh is not available): a box, long axis along
// its local x; origin at its base, as RoboFactory's (z = 0.089, about the pedestal's top).
inline constexpr double length = 0.28, width = 0.076, height = 0.07;
// Yaw of the camera's q = (0.718, 0.012, 0.015, 0.696) and of the meat's q = (0.014, 0.065,
// 0.052, 0.996): their tilts are dropped (objects rest level).
inline constexpr double yaw = 88.24 * degree;
inline constexpr double meat_yaw = 177.99 * degree;
// The meat's centre in its frame (meat_object: origin at its bottom), where it is grasped.
inline const Eigen::Vector3d meat_centre(0, 0, 0.015);

// The lens (an assumption: RoboFactory's camera has no lens frame in its code): the centre of
// the camera's local −y face at mid-height, looking along local −y, which the yaw turns to
// world +x (toward panda-2 and the meat).
inline const Eigen::Vector3d lens_centre(0, -width / 2, height / 2);
inline const Eigen::Vector3d lens_direction(0, -1, 0);
// "Aligned": the meat's centre in front of the lens and within this distance of its axis.
// 0.05 rather than 0.1: with the lifted camera's lens at 0.275 m, an aligned meat's origin is
// then above 0.21 m, so alignment cannot precede "meat.z > 0.2" (Camera Alignment's p1), while
// the meat, lifted no faster than the camera, stays 0.11 m below the axis until then.
inline constexpr double aligned_radius = 0.05;

// Side grasps: closing across the 0.076 m width, the TCP `grasp_depth` below the top and
// `grasp_inset` in from the end, the approach tilted by `grasp_tilt` about the closing axis so
// that the hand leans outward, past the end (see grasp()). Straight top-down, the far end of the
// pedestal range is out of reach (52 of 100 Camera Alignment seeds plan) and panda-0's hand and
// flange stand where panda-3 presses the shutter in Take Photo.
inline constexpr double grasp_inset = 0.03, grasp_depth = 0.03, grasp_tilt = 45 * degree;

// The pedestal (fixed, a 0.12 m cube whose top is at z = 0.09) at (x, y), the camera resting on
// it at the same xy (two-handed), and the meat at (meat_x, meat_y) on the table.
[[nodiscard]] inline std::vector<object_spec> objects(double x, double y, double meat_x,
                                                      double meat_y) {
  object_spec stand =
      box_object("pedestal", Eigen::Vector3d::Constant(0.12), pose_at(x, y, 0.03), 0.06);
  stand.fixed = true;
  object_spec cam = box_object("camera", {length, width, height}, pose_at(x, y, 0.089, yaw), 0);
  cam.holders_needed = 2;
  return {stand, cam, meat_object(meat_x, meat_y, meat_yaw)};
}

// ---- margins --------------------------------------------------------------------------------

// "Camera aligned with object": with d the meat's centre relative to the lens centre and a the
// lens axis, min(d · a, r − ‖d − (d · a) a‖): in front of the lens and within r of its axis.
// Both points move with their holders, so the gradient reaches every holder.
[[nodiscard]] inline margin aligned(const margin_context& c, double r = aligned_radius) {
  const tracked_point lens = c.object_point(body, lens_centre);
  const tracked_point axis = c.object_point(body, lens_centre + lens_direction) - lens;
  const tracked_point d = c.object_point(meat, meat_centre) - lens;
  const margin forward = dot(d, axis);
  tracked_point off = d;  // d − (d · a) a
  off.value -= forward.value * axis.value;
  off.jacobian -= axis.value * forward.gradient + forward.value * axis.jacobian;
  return min(forward, r - distance(off, c.fixed(Eigen::Vector3d::Zero())));
}

// ---- scripted solutions ---------------------------------------------------------------------

// The lens centre and axis in the world, for the camera at `pose`.
[[nodiscard]] inline Eigen::Vector3d lens(const frame<>& pose) {
  return pose.apply(lens_centre);
}
[[nodiscard]] inline Eigen::Vector3d lens_axis(const frame<>& pose) {
  return pose.rotation * lens_direction;
}
// The point at world x of the lens axis of the camera at `pose` (the axis runs along world x
// within 1.8°).
[[nodiscard]] inline Eigen::Vector3d on_lens_axis(const frame<>& pose, double x) {
  const Eigen::Vector3d o = lens(pose), a = lens_axis(pose);
  return o + (x - o.x()) / a.x() * a;
}
[[nodiscard]] inline Eigen::Vector3d on_lens_axis(const world& w, double x) {
  return on_lens_axis(w.object(body).pose, x);
}

// The camera's pose once panda-0's planned commands are played: it moves rigidly with its
// holders, which lift it in lock-step. A move planned together with the camera's lift (the
// scripted schedule plays them at once) aims at the lens axis the lift will leave, one planned
// after it at the axis as it is.
[[nodiscard]] inline frame<> planned_pose(const executor& x) {
  const frame<>& now = x.state().object(body).pose;
  if (!x.state().holds(0, body)) return now;
  return x.planned_tcp(0) * x.tcp(0).inverse() * now;
}

// The grasp of the camera's end toward local −x (end = −1, ≈ world −y, panda-0's) or +x (end =
// +1, panda-1's): the TCP `grasp_inset` in from the end on the long axis, `grasp_depth` below the
// top; closing along the camera's local ±y (the half turn nearest the agent's current closing
// axis); approach z turned from straight down by `grasp_tilt` toward the camera's middle, so the
// hand and wrist lean out past the end (clear of the shutter and of panda-3's finger).
[[nodiscard]] inline frame<> grasp(const world& w, std::size_t agent, int end) {
  const frame<>& pose = w.object(body).pose;
  const Eigen::Vector3d out = double(end) * pose.rotation.col(0);  // horizontal, outward
  const double closing_yaw = nearest_closing_yaw(w, agent, yaw_of(pose.rotation) + pi / 2, true);
  frame<> f;
  f.rotation.col(1) = Eigen::Vector3d(std::cos(closing_yaw), std::sin(closing_yaw), 0);
  f.rotation.col(2) = -std::cos(grasp_tilt) * Eigen::Vector3d::UnitZ() - std::sin(grasp_tilt) * out;
  f.rotation.col(0) = f.rotation.col(1).cross(f.rotation.col(2));
  f.translation = pose.apply(
      Eigen::Vector3d(double(end) * (length / 2 - grasp_inset), 0, height - grasp_depth));
  return f;
}

// The meat grasped top-down at its centre, closing across its 0.05 m width.
[[nodiscard]] inline frame<> meat_grasp(const world& w, std::size_t agent) {
  return grasp_from_above(w, agent, meat, meat_centre, true);
}

}  // namespace ltldiff::arm::tasks::camera

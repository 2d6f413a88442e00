// ltldiff/arm/detail/carry.hpp — where hands that hold an object put it (world::carry) and how
// far each grip is from slipping, shared by the world and the margins' Jacobians.
//
// Hand k holds the object at its TCP p_k, the grasp point c_k in the object's frame. The first
// hand sets the rotation R₀ it implies; the object may turn in that hand's fingers about their
// closing axis n (the pads' friction holds a pivot there, as two hands lifting a long bar
// unevenly tilt it), by the angle α that brings the second grasp point level with its hand:
// R = Rot(û, α) R₀, with â along R₀ (c₁ − c₀), v the unit n × â and û = â × v. The origin puts the
// grasp points' mean at the hands' mean: t = p̄ − R c̄. One hand: R₀ and its TCP, rigidly.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ltldiff/arm/frame.hpp"

namespace ltldiff::arm::detail {

struct carry_geometry {
  frame<> pose;  // where the hands put the object
  // For the tilt's derivative (zero when there is none): û, v, D = p₁ − p₀, and
  // 1 / (|a| cos α), so dα = (v · dD + (v × D) · ω₀) / (|a| cos α), ω₀ the first hand's turn.
  Eigen::Vector3d u = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(),
                  d = Eigen::Vector3d::Zero();
  double tilt_rate = 0;
  Eigen::Vector3d mean_grasp = Eigen::Vector3d::Zero();  // c̄, object frame
};

// tcps[k] is hand k's TCP frame, object_in_tcp[k] the object's frame in it when it took hold.
[[nodiscard]] inline carry_geometry carried_pose(std::span<const frame<>> tcps,
                                                 std::span<const frame<>> object_in_tcp) {
  carry_geometry g;
  const std::size_t n = tcps.size();
  Eigen::Vector3d p_mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    g.mean_grasp += object_in_tcp[k].inverse().translation;
    p_mean += tcps[k].translation;
  }
  g.mean_grasp /= double(n);
  p_mean /= double(n);
  const Eigen::Matrix3d r0 = tcps[0].rotation * object_in_tcp[0].rotation;
  Eigen::Matrix3d r = r0;
  if (n >= 2) {
    const Eigen::Vector3d c0 = object_in_tcp[0].inverse().translation,
                          c1 = object_in_tcp[1].inverse().translation;
    const Eigen::Vector3d a = r0 * (c1 - c0), closing = tcps[0].rotation.col(1);
    const double length = a.norm();
    const Eigen::Vector3d cross = closing.cross(a);
    // No pivot when the fingers close along the line between the grasps.
    if (length > 1e-9 && cross.norm() > 1e-6 * length) {
      g.v = cross.normalized();
      g.u = (a / length).cross(g.v);
      g.d = tcps[1].translation - tcps[0].translation;
      const double s = (g.d - a).dot(g.v) / length;  // sin α
      const double alpha = std::asin(std::clamp(s, -1.0, 1.0));
      if (std::abs(s) < 1) g.tilt_rate = 1 / (length * std::cos(alpha));
      r = Eigen::AngleAxisd(alpha, g.u).toRotationMatrix() * r0;
    }
  }
  g.pose.rotation = r;
  g.pose.translation = p_mean - r * g.mean_grasp;
  return g;
}

// How far hand k's grip has moved from the pose g puts the object at: the distance of its TCP
// from its grasp point there, and the turn of the rotation it implies from the object's, less
// the part about its own closing axis (the pivot). The object slips from every hand once some
// grip's distance exceeds slip_distance / 2 (for two hands: the grasp points pulled apart by
// slip_distance) or its turn slip_angle.
struct grip_drift {
  Eigen::Vector3d offset;  // TCP − where the pose puts the grasp point
  Eigen::Vector3d turn;    // rotation vector, implied rotation against the object's, less pivot
  double pivot = 0;        // the part about the closing axis n taken out (turn = e − pivot · n)
};

[[nodiscard]] inline grip_drift drift(const carry_geometry& g, const frame<>& tcp,
                                      const frame<>& object_in_tcp) {
  grip_drift d;
  d.offset = tcp.translation - g.pose.apply(object_in_tcp.inverse().translation);
  const Eigen::Vector3d e =
      rotation_error(Eigen::Matrix3d(tcp.rotation * object_in_tcp.rotation), g.pose.rotation);
  const Eigen::Vector3d n = tcp.rotation.col(1);
  d.pivot = e.dot(n);
  d.turn = e - d.pivot * n;
  return d;
}

}  // namespace ltldiff::arm::detail

// ltldiff/arm/arm_model.hpp — one arm as the world uses it: its kinematic chain, a parallel
// gripper, and the convex proxies (capsules and boxes) that stand for its links in collision
// queries; with the Panda's preset and the placement of every proxy from forward kinematics.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/chain.hpp"
#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/kinematics.hpp"
#include "ltldiff/arm/panda.hpp"
#include "ltldiff/arm/shape.hpp"

namespace ltldiff::arm {

// A parallel gripper: two fingers, each `finger` metres from the TCP's y = 0 plane, moving
// along the TCP's ±y (the closing axis), so the opening is 2 · finger. The command g ∈ [−1, 1]
// sets the finger target −0.01 + (g + 1)/2 · 0.05 (ManiSkill's pd_joint_pos mapping: +1 is 0.04,
// fully open; −1 lies past the closed stop, so thin objects are still squeezed).
struct gripper_model {
  double finger_min = 0;      // m, per finger
  double finger_max = 0.04;   // m, per finger: the opening is at most 0.08
  double finger_speed = 0.2;  // m/s, per finger
  double target_low = -0.01;  // finger target at g = −1
  double target_high = 0.04;  // finger target at g = +1
  double pad_width = 0.02;    // m, the fingers' width along the TCP's x: what lies between
                              // them is what they close on

  [[nodiscard]] double finger_target(double g) const {
    return target_low + (g + 1) / 2 * (target_high - target_low);
  }
};

// Which frame a proxy moves with: the base, link frame 1..7 (chain_frames::links[i − 1]), the
// TCP, or a finger (the TCP frame shifted along ±y by the finger position).
enum class part_frame : std::uint8_t { base, link, tcp, left_finger, right_finger };

struct arm_part {
  std::string name;
  part_frame attached = part_frame::base;
  int link = 0;  // for part_frame::link: 1..N
  shape geometry;
  bool touches_table = false;  // the base stands on the table: no arm–table contact for it
};

// Invariant: every link index lies in 1..N.
template <int N = panda_dof>
struct arm_model {
  serial_chain<double, N> chain;
  gripper_model gripper;
  std::vector<arm_part> parts;
};

// The Panda (ManiSkill's panda_v2) with documented proxies (docs/arm.md, "Collision model"):
// capsules from each joint origin to the next — the segment is fixed in the earlier link's frame,
// so each capsule moves with one link — plus capsules along the shoulder, elbow and wrist joint
// axes for the housings, the hand as a box, and each finger as a box whose inner face is at the
// finger position. Radii follow the Panda's published outline (links ~0.06 m in radius, the
// hand 0.20 × 0.06 m across); they cover the meshes without being them.
[[nodiscard]] inline arm_model<panda_dof> panda_model() {
  using v3 = Eigen::Vector3d;
  const auto link = [](const char* name, int index, const v3& a, const v3& b, double r) {
    return arm_part{name, part_frame::link, index, shape::capsule_between(a, b, r), false};
  };
  std::vector<arm_part> parts{
      {"base", part_frame::base, 0, shape::capsule_between(v3(0, 0, 0.06), v3(0, 0, 0.26), 0.08),
       true},
      link("shoulder", 2, v3(0, 0, -0.07), v3(0, 0, 0.07), 0.065),
      link("upper_arm", 2, v3(0, 0, 0), v3(0, -0.316, 0), 0.06),
      link("elbow_offset", 3, v3(0, 0, 0), v3(0.0825, 0, 0), 0.06),
      link("elbow", 4, v3(0, 0, -0.06), v3(0, 0, 0.06), 0.06),
      link("forearm", 4, v3(0, 0, 0), v3(-0.0825, 0.384, 0), 0.055),
      link("wrist", 6, v3(0, 0, -0.05), v3(0, 0, 0.05), 0.055),
      link("wrist_offset", 6, v3(0, 0, 0), v3(0.088, 0, 0), 0.05),
      link("flange", 7, v3(0, 0, -0.04), v3(0, 0, 0.107), 0.045),
      // The hand spans hand z 0.008–0.058 (the TCP is at hand z 0.1034), 0.20 along the closing
      // axis and 0.06 across it.
      {"hand", part_frame::tcp, 0, shape::box(0.06, 0.20, 0.05, frame<>::offset(0, 0, -0.0704)),
       false},
      // Fingers: 0.054 long from hand z 0.0584, so their tips reach 9 mm past the TCP; 0.015
      // thick along the closing axis with the inner face at the finger position; 0.02 wide.
      {"left_finger", part_frame::left_finger, 0,
       shape::box(0.02, 0.015, 0.054, frame<>::offset(0, 0.0075, -0.018)), false},
      {"right_finger", part_frame::right_finger, 0,
       shape::box(0.02, 0.015, 0.054, frame<>::offset(0, -0.0075, -0.018)), false},
  };
  return {panda(), gripper_model{}, std::move(parts)};
}

// The frame each part moves with, in the world, for an arm whose base is `base` (world),
// whose forward kinematics are `frames` (base frame) and whose fingers stand at `finger`.
template <int N>
[[nodiscard]] frame<> part_parent(const arm_part& part, const frame<>& base,
                                  const chain_frames<double, N>& frames, double finger) {
  switch (part.attached) {
    case part_frame::base:
      return base;
    case part_frame::link:
      return base * frames.links[static_cast<std::size_t>(part.link - 1)];
    case part_frame::tcp:
      return base * frames.tcp;
    case part_frame::left_finger:
      return base * frames.tcp * frame<>::offset(0, finger, 0);
    case part_frame::right_finger:
      return base * frames.tcp * frame<>::offset(0, -finger, 0);
  }
  return base;
}

// World poses of every part's shape (parent · shape pose), in the order of model.parts.
template <int N>
void place_parts(const arm_model<N>& model, const frame<>& base,
                 const chain_frames<double, N>& frames, double finger, std::vector<frame<>>& out) {
  out.resize(model.parts.size());
  for (std::size_t i = 0; i < model.parts.size(); ++i)
    out[i] = part_parent(model.parts[i], base, frames, finger) * model.parts[i].geometry.pose;
}

}  // namespace ltldiff::arm

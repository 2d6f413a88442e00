// ltldiff/arm/panda.hpp — the Franka Emika Panda as ManiSkill's `panda` (urdf panda_v2) models
// it: the modified-DH table, flange, hand and TCP, joint and velocity limits, rest pose.
#pragma once

#include <array>
#include <cstddef>
#include <numbers>

#include <Eigen/Core>

#include "ltldiff/arm/chain.hpp"
#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/fwd.hpp"

namespace ltldiff::arm {

inline constexpr int panda_dof = 7;

template <class Scalar = double>
using panda_chain = serial_chain<Scalar, panda_dof>;

// The rest keyframe (0, π/8, 0, −5π/8, 0, 3π/4, π/4) of ManiSkill's Panda, which most
// RoboFactory task configs start from.
template <class Scalar = double>
[[nodiscard]] Eigen::Matrix<Scalar, panda_dof, 1> panda_rest_pose() {
  constexpr double pi = std::numbers::pi;
  Eigen::Matrix<Scalar, panda_dof, 1> q;
  q << Scalar(0), Scalar(pi / 8), Scalar(0), Scalar(-5 * pi / 8), Scalar(0), Scalar(3 * pi / 4),
      Scalar(pi / 4);
  return q;
}

// Numbers from the URDF joint origins of panda_v2 (robofactory-tasks.md §1), which equal the
// standard modified-DH table: a = (0, 0, 0, 0.0825, −0.0825, 0, 0.088),
// d = (0.333, 0, 0.316, 0, 0.384, 0, 0), α = (0, −π/2, π/2, π/2, −π/2, π/2, π/2), no θ offsets.
// Flange (panda_link8) 0.107 along link 7's z; the hand turned −π/4 about the flange z; the TCP
// (panda_hand_tcp) 0.1034 along the hand's z. Position limits in rad, velocity limits in rad/s.
template <class Scalar = double>
[[nodiscard]] panda_chain<Scalar> panda() {
  constexpr double h = std::numbers::pi / 2;
  constexpr std::array<std::array<double, 6>, panda_dof> table{{
      // a, alpha, d, lower, upper, velocity
      {0, 0, 0.333, -2.8973, 2.8973, 2.175},
      {0, -h, 0, -1.7628, 1.7628, 2.175},
      {0, h, 0.316, -2.8973, 2.8973, 2.175},
      {0.0825, h, 0, -3.0718, -0.0698, 2.175},
      {-0.0825, -h, 0.384, -2.8973, 2.8973, 2.61},
      {0, h, 0, -0.0175, 3.7525, 2.61},
      {0.088, h, 0, -2.8973, 2.8973, 2.61},
  }};
  std::array<mdh_joint<Scalar>, panda_dof> joints;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const auto& r = table[i];
    joints[i] = {Scalar(r[0]), Scalar(r[1]), Scalar(r[2]), Scalar(0),
                 Scalar(r[3]), Scalar(r[4]), Scalar(r[5])};
  }
  const frame<Scalar> flange = frame<Scalar>::offset(0, 0, Scalar(0.107));
  const frame<Scalar> tcp = frame<Scalar>::rotation_z(Scalar(-std::numbers::pi / 4)) *
                            frame<Scalar>::offset(0, 0, Scalar(0.1034));
  return panda_chain<Scalar>(joints, flange, tcp, panda_rest_pose<Scalar>());
}

}  // namespace ltldiff::arm

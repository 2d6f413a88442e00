// Test helpers that drive a world: joint targets by IK, stepping until arrival, straight moves.
#pragma once

#include <numbers>
#include <vector>

#include <catch2/catch.hpp>

#include "ltldiff/arm/ik.hpp"
#include "ltldiff/arm/world.hpp"

namespace ltldiff::arm::test {

using Eigen::Vector3d;

// The arm of StackCube and PickMeat: at (−0.615, 0), facing +x; its rest TCP is above (0, 0).
inline arm_base front_arm() {
  return {-0.615, 0, 0, panda_rest_pose()};
}

// Joint targets that put arm i's TCP at `p` (world), pointing down as at rest.
inline joint_vector reach(const world& w, std::size_t i, const Vector3d& p) {
  const arm_state& a = w.arm(i);
  frame<> target = a.base * tcp_pose(w.model().chain, panda_rest_pose());
  target.translation = p;
  const ik_solver<double, 7> ik(w.model().chain);
  const ik_result<double, 7> r = ik.solve(a.base.inverse() * target, a.q);
  REQUIRE(r.converged);
  return r.q;
}

// Steps every arm toward its joint targets with its gripper command until all have arrived.
inline void drive(world& w, const std::vector<joint_vector>& q, const std::vector<double>& g,
                  int steps = 60) {
  std::vector<double> act(w.arms() * action_size);
  for (int n = 0; n < steps; ++n) {
    for (std::size_t i = 0; i < w.arms(); ++i) {
      for (int k = 0; k < 7; ++k) act[i * action_size + std::size_t(k)] = q[i][k];
      act[i * action_size + 7] = g[i];
    }
    w.step(act);
  }
}

// Moves every arm's TCP along a straight line to its target in `steps` steps (IK at each
// waypoint), as the planner's screw motions do, holding each gripper command.
inline void move_linear(world& w, const std::vector<Vector3d>& to, const std::vector<double>& g,
                        int steps = 40) {
  std::vector<Vector3d> from;
  for (std::size_t i = 0; i < w.arms(); ++i) from.push_back(w.arm(i).tcp.translation);
  for (int n = 1; n <= steps; ++n) {
    std::vector<joint_vector> q;
    for (std::size_t i = 0; i < w.arms(); ++i)
      q.push_back(reach(w, i, from[i] + (to[i] - from[i]) * double(n) / steps));
    drive(w, q, g, 1);
  }
  std::vector<joint_vector> hold;
  for (std::size_t i = 0; i < w.arms(); ++i) hold.push_back(w.arm(i).q);
  drive(w, hold, g, 5);
}

// Two arms facing each other across y, 1.5 m apart (LiftBarrier's and PassShoe's bases).
inline std::vector<arm_base> facing() {
  constexpr double pi = std::numbers::pi;
  return {{0, -0.75, pi / 2, panda_rest_pose()}, {0, 0.75, -pi / 2, panda_rest_pose()}};
}

// f(world) on a copy of w with joint j of arm i moved by d (carried objects follow): the
// finite differences of margins over joints.
template <class F>
double at_joint(const world& w, F f, std::size_t i, int j, double d) {
  world copy = w;
  joint_vector q = w.arm(i).q;
  q[j] += d;
  copy.place_arm(i, q);
  return f(copy);
}

// f moved by `by` (world), orientation kept.
inline frame<> shifted_copy(frame<> f, const Vector3d& by) {
  f.translation += by;
  return f;
}

}  // namespace ltldiff::arm::test

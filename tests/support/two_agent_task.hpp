// tests/support/two_agent_task.hpp — a toy two-agent point-robot task shared by the tests and
// the two-agent example program: agent 0 drives from the origin to region A, agent 1 to region B,
// each along a straight line that arrives at a random step and then waits. The specification is
// "agent 0 reaches A before agent 1 enters B": !in_b U in_a. Each agent's demonstrations are
// independent of the other's, so per-agent policies reproduce the timings independently and
// satisfy the ordering only by chance; the regressor's guidance is what coordinates them.
#pragma once

#include <cstddef>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/trajectory.hpp"

namespace toy {

inline constexpr int horizon = 8;
using trajectory = Eigen::Matrix<float, horizon, 2>;  // one row (x, y) per step
inline constexpr std::size_t agents = 2;
inline constexpr const char* formula_text = "!in_b U in_a";

inline const Eigen::Vector2f start{0.0f, 0.0f};
inline const Eigen::Vector2f goal_a{1.0f, 1.0f};
inline const Eigen::Vector2f goal_b{-1.0f, 1.0f};
inline constexpr float radius = 0.3f;

// A demonstration: the straight line to `goal`, arriving at step `arrive`, then waiting.
inline trajectory drive(const Eigen::Vector2f& goal, int arrive) {
  trajectory t;
  for (int h = 0; h < horizon; ++h) {
    const float s = h >= arrive ? 1.0f : float(h) / float(arrive);
    t.row(h) = (start + s * (goal - start)).transpose();
  }
  return t;
}

// Joint demonstrations (2·16 × count): arrival steps uniform on 2 … 7, independently.
template <class Engine>
Eigen::MatrixXf demonstrations(std::size_t count, Engine& engine) {
  std::uniform_int_distribution<int> arrive(2, horizon - 1);
  Eigen::MatrixXf joint(2 * horizon * 2, static_cast<Eigen::Index>(count));
  for (Eigen::Index j = 0; j < joint.cols(); ++j) {
    const trajectory a = drive(goal_a, arrive(engine)), b = drive(goal_b, arrive(engine));
    joint.col(j) << a.reshaped(), b.reshaped();
  }
  return joint;
}

inline ltldiff::trajectory::joint_layout layout() {
  return ltldiff::trajectory::joint_layout::of<trajectory>(agents);
}

inline std::vector<ltldiff::trajectory::predicate<float>> predicates() {
  namespace tj = ltldiff::trajectory;
  return {tj::ball<float>("in_a", layout(), 0, {goal_a.x(), goal_a.y()}, radius),
          tj::ball<float>("in_b", layout(), 1, {goal_b.x(), goal_b.y()}, radius)};
}

}  // namespace toy

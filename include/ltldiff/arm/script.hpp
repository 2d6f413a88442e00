// ltldiff/arm/script.hpp — RoboFactory's planner primitives on the kinematic world: straight-line
// TCP moves planned through IK and timed within a joint speed, gripper close and open, hold.
// A primitive plans per-step commands into its agents' queues. With `barrier` on (RoboFactory's
// solutions) it also plays them: the next primitive starts when it ends. With it off the caller
// steps the world (advance) and may plan for one agent while another is still moving — how the
// LTLf demonstration generator runs concurrent phases. Both drive the world through this one
// executor.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <functional>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/ik.hpp"
#include "ltldiff/arm/kinematics.hpp"
#include "ltldiff/arm/world.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

// The TCP pose pointing straight down (z = −world z) with the closing axis (TCP y) at
// `closing_yaw` in the table plane: RoboFactory's top-down grasp frame.
[[nodiscard]] inline frame<> top_down(const Eigen::Vector3d& position, double closing_yaw) {
  frame<> f;
  const Eigen::Vector3d y(std::cos(closing_yaw), std::sin(closing_yaw), 0), z(0, 0, -1);
  f.rotation.col(0) = y.cross(z);
  f.rotation.col(1) = y;
  f.rotation.col(2) = z;
  f.translation = position;
  return f;
}

// Of the closing yaws `base + k·π/2` (k = 0..3: the horizontal face normals of a box turned by
// `base`), the one nearest the heading of the agent's current closing axis — RoboFactory's OBB
// grasp keeps the wrist from turning. With `half_turns_only`, only base and base + π (for
// objects that fit the gripper one way only).
[[nodiscard]] inline double nearest_closing_yaw(const world& w, std::size_t agent, double base,
                                                bool half_turns_only = false) {
  const Eigen::Vector3d y = w.arm(agent).tcp.rotation.col(1);
  const double heading = std::atan2(y.y(), y.x());
  double best = base, best_gap = 10;
  for (int k = 0; k < 4; k += half_turns_only ? 2 : 1) {
    const double yaw = base + k * std::numbers::pi / 2;
    const double gap = std::abs(std::remainder(yaw - heading, 2 * std::numbers::pi));
    if (gap < best_gap) best = yaw, best_gap = gap;
  }
  return best;
}

// The yaw (rad) of a rotation's x axis in the table plane.
[[nodiscard]] inline double yaw_of(const Eigen::Matrix3d& r) {
  return std::atan2(r(1, 0), r(0, 0));
}

struct tcp_target {
  std::size_t agent = 0;
  frame<> pose;  // world
};

struct script_options {
  double joint_speed = 0.9;        // rad/s on every joint (RoboFactory's planner limit)
  double waypoint_spacing = 0.01;  // m between IK waypoints along a straight TCP path
  double waypoint_angle = 0.05;    // rad between them in orientation
  int gripper_steps = 20;          // steps of one close or open
  double gripper_rate = 0.1;       // change of the gripper command per step
  long max_steps = 0;              // > 0: a run that would take more steps stops there
  // Time scaling of a move along its path: 0 constant joint speed (RoboFactory's), 1 minimum
  // jerk (10τ³ − 15τ⁴ + 6τ⁵), blends between. Its peak speed is 1 + 0.875·smoothness times the
  // mean, so a smoother move takes longer to stay within joint_speed.
  double smoothness = 0;
  double approach_scale = 1;      // times a script's approach clearances (clearance())
  double placement_fraction = 0;  // of a placement tolerance, aimed off its centre
  bool barrier = true;            // every primitive plays to its end before returning
};

// The fraction of a move's path reached at time fraction tau ∈ [0, 1].
[[nodiscard]] inline double time_scaling(double tau, double smoothness) noexcept {
  const double minimum_jerk = tau * tau * tau * (10 + tau * (-15 + 6 * tau));
  return (1 - smoothness) * tau + smoothness * minimum_jerk;
}

// A planned move the executor cannot make: an IK waypoint that does not converge. Names the
// agent, the waypoint and how close IK came.
class plan_error : public error {
 public:
  using error::error;
  [[nodiscard]] static plan_error create(const std::string& message) { return plan_error(message); }
};

// The step limit of script_options::max_steps was reached.
class step_limit : public error {
 public:
  using error::error;
  [[nodiscard]] static step_limit create(long limit) {
    return step_limit("ltldiff::arm::executor: the run reached its limit of " +
                      std::to_string(limit) + " steps");
  }
};

// Called after every world step with the world and the action it took.
using step_observer = std::function<void(const world&, std::span<const double> action)>;

// Invariant: q_ and g_ hold each agent's current joint targets and gripper command, queue_ its
// planned commands after them; an agent with an empty queue holds its targets (its measured
// joints and its last gripper command at the start).
class executor {
 public:
  executor(world& w, script_options options = {}, step_observer observe = {})
      : world_(&w), observe_(std::move(observe)), ik_(w.model().chain) {
    set_options(options);
    for (std::size_t i = 0; i < w.arms(); ++i) {
      q_.push_back(w.arm(i).q);
      g_.push_back(w.arm(i).command);
    }
    queue_.resize(w.arms());
  }

  [[nodiscard]] const world& state() const noexcept { return *world_; }
  [[nodiscard]] const script_options& options() const noexcept { return options_; }
  // Applies to the primitives planned from now on (the generator's per-primitive parameters).
  void set_options(const script_options& o) {
    if (!(o.joint_speed > 0) || !(o.waypoint_spacing > 0) || !(o.waypoint_angle > 0) ||
        o.gripper_steps < 1 || !(o.gripper_rate > 0))
      throw error::create("ltldiff::arm::executor: speeds, spacings and gripper steps must be > 0");
    if (!(o.smoothness >= 0 && o.smoothness <= 1))
      throw error::create("ltldiff::arm::executor: smoothness must lie in [0, 1]");
    if (!(o.approach_scale >= 0.5 && o.approach_scale <= 2))
      throw error::create("ltldiff::arm::executor: approach_scale must lie in [0.5, 2]");
    if (!(o.placement_fraction >= 0 && o.placement_fraction <= 0.5))
      throw error::create("ltldiff::arm::executor: placement_fraction must lie in [0, 0.5]");
    options_ = o;
  }

  // Agent i has no planned commands left.
  [[nodiscard]] bool idle(std::size_t i) const { return queue_.at(i).empty(); }
  [[nodiscard]] bool idle() const noexcept {
    for (const auto& q : queue_)
      if (!q.empty()) return false;
    return true;
  }
  // One world step: every agent takes its next planned command, or holds.
  void advance() {
    for (std::size_t i = 0; i < queue_.size(); ++i)
      if (!queue_[i].empty()) {
        q_[i] = queue_[i].front().q, g_[i] = queue_[i].front().g;
        queue_[i].pop_front();
      }
    step();
  }
  // Steps until every queue is empty.
  void drain() {
    while (!idle()) advance();
  }

  // Each named agent's TCP along a straight line (position) and a slerp (orientation) to its
  // target, through IK waypoints no further apart than the spacings, timed so that no joint
  // exceeds joint_speed; all named agents start and arrive together (each path spread over the
  // longest one's duration). Throws plan_error before moving if a waypoint has no IK solution.
  void move(std::span<const tcp_target> targets) {
    std::vector<std::vector<joint_vector>> paths;
    std::vector<double> lengths;
    for (const tcp_target& t : targets) {
      check_agent(t.agent);
      paths.push_back(plan_line(t.agent, t.pose));
      double length = 0;  // the largest joint change, summed over the path
      for (std::size_t k = 1; k < paths.back().size(); ++k)
        length += (paths.back()[k] - paths.back()[k - 1]).cwiseAbs().maxCoeff();
      lengths.push_back(length);
    }
    std::vector<std::size_t> named;
    for (const tcp_target& t : targets) named.push_back(t.agent);
    align(named);
    const double per_step = options_.joint_speed * world_->options().dt;
    const double longest = lengths.empty() ? 0 : *std::max_element(lengths.begin(), lengths.end());
    const double peak = 1 + 0.875 * options_.smoothness;
    const long steps = std::max(1L, long(std::ceil(longest * peak / per_step - 1e-9)));
    for (long n = 1; n <= steps; ++n) {
      const double s = time_scaling(double(n) / double(steps), options_.smoothness);
      for (std::size_t m = 0; m < targets.size(); ++m) {
        const std::size_t i = targets[m].agent;
        queue_[i].push_back({along(paths[m], lengths[m] * s), planned_g(i)});
      }
    }
    if (targets.empty()) queue_hold(all_agents(), 1);
    finish();
  }
  void move(std::initializer_list<tcp_target> targets) {
    move(std::span<const tcp_target>(targets.begin(), targets.size()));
  }

  // The named grippers' commands move toward −1 (close) or +1 (open) by gripper_rate a step,
  // for gripper_steps steps; every arm holds its joints.
  void close(std::span<const std::size_t> agents) { grip(agents, -1); }
  void open(std::span<const std::size_t> agents) { grip(agents, +1); }
  void close(std::initializer_list<std::size_t> agents) { close({agents.begin(), agents.size()}); }
  void open(std::initializer_list<std::size_t> agents) { open({agents.begin(), agents.size()}); }

  // The named arms (every arm: with the barrier off, this delays every agent's later
  // primitives too) hold their targets for n steps.
  void hold(std::span<const std::size_t> agents, long n) {
    for (std::size_t i : agents) check_agent(i);
    queue_hold(std::vector<std::size_t>(agents.begin(), agents.end()), n);
    finish();
  }
  void hold(std::initializer_list<std::size_t> agents, long n) {
    hold(std::span<const std::size_t>(agents.begin(), agents.size()), n);
  }
  void hold(long n) {
    queue_hold(all_agents(), n);
    finish();
  }

  // A script's approach clearance (m) as this primitive's parameters scale it.
  [[nodiscard]] double clearance(double d) const noexcept { return d * options_.approach_scale; }
  // Where a placement aims within a tolerance of `radius` around its target: placement_fraction
  // of the radius along `toward` (a table-plane direction, e.g. to the placing arm's base).
  [[nodiscard]] Eigen::Vector2d placement_offset(double radius,
                                                 const Eigen::Vector2d& toward) const {
    const double n = toward.norm();
    return n > 0 ? Eigen::Vector2d(toward * (radius * options_.placement_fraction / n))
                 : Eigen::Vector2d::Zero();
  }

  // Agent i's TCP now (world).
  [[nodiscard]] const frame<>& tcp(std::size_t i) const { return world_->arm(i).tcp; }
  // Agent i's TCP (world) at the joint targets its planned commands end at: tcp(i) once they
  // are played (the world reaches targets within the speed limits step by step).
  [[nodiscard]] frame<> planned_tcp(std::size_t i) const {
    check_agent(i);
    return world_->arm(i).base * tcp_pose(world_->model().chain, planned_q(i));
  }

 private:
  void check_agent(std::size_t i) const {
    if (i >= world_->arms())
      throw error::create("ltldiff::arm::executor: no agent " + std::to_string(i) + " (" +
                          std::to_string(world_->arms()) + " agents)");
  }

  struct command {
    joint_vector q;
    double g;
  };

  // The joint targets and gripper command an agent will have when its queue is played.
  [[nodiscard]] const joint_vector& planned_q(std::size_t i) const {
    return queue_[i].empty() ? q_[i] : queue_[i].back().q;
  }
  [[nodiscard]] double planned_g(std::size_t i) const {
    return queue_[i].empty() ? g_[i] : queue_[i].back().g;
  }
  [[nodiscard]] std::vector<std::size_t> all_agents() const {
    std::vector<std::size_t> all(queue_.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    return all;
  }
  void queue_hold(const std::vector<std::size_t>& agents, long n) {
    for (std::size_t i : agents) {
      const command c{planned_q(i), planned_g(i)};
      for (long k = 0; k < n; ++k) queue_[i].push_back(c);
    }
  }
  // The named agents' queues padded with holds to the longest, so that a primitive for several
  // agents starts for all of them at once (with the barrier off one may still be moving).
  void align(const std::vector<std::size_t>& agents) {
    std::size_t longest = 0;
    for (std::size_t i : agents) longest = std::max(longest, queue_[i].size());
    for (std::size_t i : agents) queue_hold({i}, long(longest - queue_[i].size()));
  }

  // A primitive's commands are queued; with a barrier they are played now.
  void finish() {
    if (options_.barrier) drain();
  }

  void grip(std::span<const std::size_t> agents, double to) {
    for (std::size_t i : agents) check_agent(i);
    align({agents.begin(), agents.end()});
    for (std::size_t i : agents) {
      const joint_vector q = planned_q(i);
      double g = planned_g(i);
      for (int k = 0; k < options_.gripper_steps; ++k) {
        g = to < g ? std::max(to, g - options_.gripper_rate)
                   : std::min(to, g + options_.gripper_rate);
        queue_[i].push_back({q, g});
      }
    }
    finish();
  }

  void step() {
    const long limit = options_.max_steps;
    if (limit > 0 && world_->steps() >= limit) throw step_limit::create(limit);
    action_.resize(world_->arms() * action_size);
    for (std::size_t i = 0; i < world_->arms(); ++i) {
      for (int k = 0; k < panda_dof; ++k) action_[i * action_size + std::size_t(k)] = q_[i][k];
      action_[i * action_size + panda_dof] = g_[i];
    }
    world_->step(action_);
    if (observe_) observe_(*world_, action_);
  }

  // Joint waypoints from the agent's current command to the target, the first being the
  // current joint targets.
  std::vector<joint_vector> plan_line(std::size_t i, const frame<>& target) {
    const frame<>& base = world_->arm(i).base;
    const frame<> from = base * tcp_pose(world_->model().chain, planned_q(i));
    const Eigen::Quaterniond qa(from.rotation), qb(target.rotation);
    const double distance = (target.translation - from.translation).norm();
    const double angle = qa.angularDistance(qb);
    const int n = std::max(1, int(std::ceil(std::max(distance / options_.waypoint_spacing,
                                                     angle / options_.waypoint_angle))));
    std::vector<joint_vector> path{planned_q(i)};
    for (int k = 1; k <= n; ++k) {
      const double s = double(k) / n;
      frame<> w;
      w.translation = from.translation + s * (target.translation - from.translation);
      w.rotation = qa.slerp(s, qb).toRotationMatrix();
      const ik_result<double, panda_dof> r = ik_.solve(base.inverse() * w, path.back());
      if (!r.converged)
        throw plan_error::create(
            "ltldiff::arm::executor: " + world::agent_name(i) + " cannot reach waypoint " +
            std::to_string(k) + " of " + std::to_string(n) + " toward (" +
            std::to_string(target.translation.x()) + ", " + std::to_string(target.translation.y()) +
            ", " + std::to_string(target.translation.z()) + "): IK stopped " +
            std::to_string(r.position_error) + " m away");
      path.push_back(r.q);
    }
    return path;
  }

  // The point at joint-path length s along a polyline of waypoints.
  static joint_vector along(const std::vector<joint_vector>& path, double s) {
    for (std::size_t k = 1; k < path.size(); ++k) {
      const double d = (path[k] - path[k - 1]).cwiseAbs().maxCoeff();
      if (s <= d && d > 0) return path[k - 1] + (s / d) * (path[k] - path[k - 1]);
      s -= d;
    }
    return path.back();
  }

  world* world_;
  script_options options_;
  step_observer observe_;
  ik_solver<double, panda_dof> ik_;
  std::vector<joint_vector> q_;
  std::vector<double> g_;
  std::vector<std::deque<command>> queue_;
  std::vector<double> action_;
};

}  // namespace ltldiff::arm

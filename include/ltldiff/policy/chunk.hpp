// ltldiff/policy/chunk.hpp — how a chunk policy sees and acts (RoboFactory's diffusion-policy
// settings): it observes the agent's last `observation_steps` states, predicts `horizon`
// actions from the current step on, and the controller executes the first `execute` of them
// before observing again.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>

#include "ltldiff/arm/world.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::policy {

namespace detail {

template <class T, class Q>
void shift_joints(std::span<T> chunk, const Q* q, int sign) {
  constexpr auto n = std::size_t(arm::action_size), dof = std::size_t(arm::panda_dof);
  for (std::size_t h = 0; h + n <= chunk.size(); h += n)
    for (std::size_t j = 0; j < dof; ++j) chunk[h + j] += T(sign) * T(q[j]);
}

}  // namespace detail

struct chunk_options {
  std::size_t horizon = 8;            // actions per chunk
  std::size_t observation_steps = 3;  // states observed: the current one and the ones before
  std::size_t execute = 6;            // actions executed per decision, 1 … horizon
  // The chunk's joint targets as offsets from the joints at the decision (the gripper command
  // stays absolute): the policy learns motions, not places, and its error scales with the
  // chunk's motion rather than with the joints' whole range (docs/policy.md, "Actions").
  bool relative_joints = false;

  // Numbers in one agent's chunk: horizon × arm::action_size, step-major (h · 8 + entry).
  [[nodiscard]] std::size_t chunk_size() const noexcept {
    return horizon * std::size_t(arm::action_size);
  }

  // ltldiff::error naming the setting that is out of range.
  void check() const {
    const auto bad = [](const std::string& what) {
      return error::create("ltldiff::policy::chunk_options: " + what);
    };
    if (horizon < 1 || horizon > 256)
      throw bad("horizon must be 1 … 256, not " + std::to_string(horizon));
    if (observation_steps < 1 || observation_steps > 64)
      throw bad("observation_steps must be 1 … 64, not " + std::to_string(observation_steps));
    if (execute < 1 || execute > horizon)
      throw bad("execute must be 1 … horizon (" + std::to_string(horizon) + "), not " +
                std::to_string(execute));
  }

  bool operator==(const chunk_options&) const = default;
};

// The chunk's frame: world actions (step-major, 8 per step) to the policy's, and back, for a
// decision taken at joints q (arm::panda_dof numbers).
template <class T, class Q>
void to_policy_frame(const chunk_options& c, std::span<T> chunk, const Q* q) {
  if (c.relative_joints) detail::shift_joints(chunk, q, -1);
}
template <class T, class Q>
void to_world_frame(const chunk_options& c, std::span<T> chunk, const Q* q) {
  if (c.relative_joints) detail::shift_joints(chunk, q, +1);
}

// What agent i's policy observes of one state (docs/policy.md, "Observations"): its own
// world::observation(i), then for every other agent j in order its opening and TCP position
// (entries 7–10 of j's observation) — what RoboFactory's global camera shows of the other arms,
// without which two arms cannot time a joint grasp or lift. obs(j) gives agent j's observation
// (O numbers).
inline constexpr std::size_t other_agent_entries = 4;
inline constexpr std::size_t other_agent_first = 7;

[[nodiscard]] constexpr std::size_t observed_size(std::size_t observation, std::size_t agents) {
  return observation + (agents - 1) * other_agent_entries;
}

template <class Obs>
void observe_state(std::size_t i, std::size_t agents, std::size_t observation, Obs&& obs,
                   float* out) {
  const float* own = obs(i);
  out = std::copy(own, own + observation, out);
  for (std::size_t j = 0; j < agents; ++j)
    if (j != i) {
      const float* other = obs(j) + other_agent_first;
      out = std::copy(other, other + other_agent_entries, out);
    }
}

}  // namespace ltldiff::policy

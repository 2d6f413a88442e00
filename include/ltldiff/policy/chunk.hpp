// ltldiff/policy/chunk.hpp — how a chunk policy sees and acts (RoboFactory's diffusion-policy
// settings): it observes the agent's last `observation_steps` states, predicts `horizon`
// actions from the current step on, and the controller executes the first `execute` of them
// before observing again.
#pragma once

#include <cstddef>
#include <string>

#include "ltldiff/arm/world.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::policy {

struct chunk_options {
  std::size_t horizon = 8;            // actions per chunk
  std::size_t observation_steps = 3;  // states observed: the current one and the ones before
  std::size_t execute = 6;            // actions executed per decision, 1 … horizon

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

}  // namespace ltldiff::policy

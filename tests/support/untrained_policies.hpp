// tests/support/untrained_policies.hpp — seeded, untrained chunk policies for a task, sized for
// its agents' observations: what tests of files and rollouts and the rollout benchmark run on.
#pragma once

#include <cstddef>
#include <random>

#include <Eigen/Core>

#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/policy/chunk_policy.hpp"

namespace ltldiff::support {

// One denoiser per agent of `t` from `config` (its trajectory and observation sizes set from
// `chunk`), weights drawn from one engine seeded with `seed`, agent after agent; `normalise(a,
// seen)` then sets agent a's normalisers (`seen`: the entries of one observed state).
template <class Normalise>
[[nodiscard]] policy::policy_set untrained_policies(const arm::task& t,
                                                    const policy::chunk_options& chunk,
                                                    std::size_t schedule_steps,
                                                    diffusion::denoiser_config config,
                                                    std::uint64_t seed, Normalise normalise) {
  std::mt19937_64 scene_engine(1);
  const arm::world w(t.make_scene(scene_engine));
  const auto seen =
      Eigen::Index(policy::observed_size(std::size_t(w.observation_size()), t.agents));
  policy::policy_set p;
  p.task = t.name;
  p.chunk = chunk;
  p.schedule_steps = schedule_steps;
  config.trajectory_size = chunk.chunk_size();
  config.observation_size = std::size_t(seen) * chunk.observation_steps;
  std::mt19937_64 engine(seed);
  for (std::size_t i = 0; i < t.agents; ++i) {
    policy::agent_policy a{diffusion::denoiser<float>(config, engine), {}, {}};
    normalise(a, seen);
    p.agents.push_back(std::move(a));
  }
  return p;
}

}  // namespace ltldiff::support

// ltldiff/policy/chunk_policy.hpp — one agent's action-chunk policy (a denoiser π_θ over a chunk
// of normalised actions, conditioned on its normalised observation history and, for LTLDiff, on
// z_φ) and the set of them for a task's agents, with its safetensors file: every network, the
// normalisation statistics and the chunk settings, so a set is rebuilt from the file alone.
#pragma once

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/world.hpp"
#include "ltldiff/diffusion/denoiser.hpp"
#include "ltldiff/diffusion/io.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/nn/metadata.hpp"
#include "ltldiff/nn/safetensors.hpp"
#include "ltldiff/policy/chunk.hpp"
#include "ltldiff/policy/normalizer.hpp"

namespace ltldiff::policy {

// Invariant: network's trajectory size is chunk.chunk_size() (of the policy set) and its
// observation size observation_steps × observation.size(); action.size() is arm::action_size.
struct agent_policy {
  diffusion::denoiser<float> network;
  normalizer observation;  // per entry of world::observation(i)
  normalizer action;       // per entry of an action (7 joint targets, the gripper command)

  [[nodiscard]] bool conditioned() const noexcept { return network.conditioned(); }
};

// The policies of a task's agents, agent i acting for world arm i.
struct policy_set {
  std::string task;  // the task's name, checked when the set is used on a task
  chunk_options chunk;
  std::size_t schedule_steps = 100;  // the squared-cosine schedule the networks were trained on
  std::vector<agent_policy> agents;

  [[nodiscard]] bool conditioned() const noexcept {
    return !agents.empty() && agents.front().conditioned();
  }
  // One step of agent i's normalised chunk (arm::action_size numbers at `step`) as the world
  // action `out`, for a decision taken at the agent's joints q.
  void decode(std::size_t i, const float* step, const double* q, double* out) const {
    Eigen::MatrixXf a = Eigen::Map<const Eigen::VectorXf>(step, arm::action_size);
    agents[i].action.invert(a);
    for (int d = 0; d < arm::action_size; ++d) out[d] = double(a(d, 0));
    to_world_frame(chunk, std::span(out, std::size_t(arm::action_size)), q);
  }
  // A chunk of world actions (horizon steps, step-major) as agent i's normalised chunk `out`,
  // for a decision taken at the agent's joints q.
  void encode(std::size_t i, const double* actions, const double* q, float* out) const {
    Eigen::MatrixXf x(Eigen::Index(chunk.chunk_size()), 1);
    for (Eigen::Index k = 0; k < x.rows(); ++k) x(k, 0) = float(actions[k]);
    to_policy_frame(chunk, std::span(x.data(), std::size_t(x.size())), q);
    agents[i].action.apply(x);
    std::copy(x.data(), x.data() + x.size(), out);
  }
  [[nodiscard]] std::vector<const diffusion::denoiser<float>*> networks() const {
    std::vector<const diffusion::denoiser<float>*> out;
    for (const agent_policy& a : agents) out.push_back(&a.network);
    return out;
  }
};

namespace detail {

inline std::string agent_prefix(std::size_t i) {
  return "pi" + std::to_string(i) + ".";
}

inline void put(nn::safetensors& st, const std::string& name, const normalizer& n) {
  st.put_vector(name + ".offset", n.offset);
  st.put_vector(name + ".scale", n.scale);
}

inline normalizer get_normalizer(const nn::safetensors& st, const std::string& name,
                                 Eigen::Index size) {
  normalizer n{st.get_vector<float>(name + ".offset", size),
               st.get_vector<float>(name + ".scale", size)};
  if (!(n.scale.array() > 0).all() || !n.scale.allFinite() || !n.offset.allFinite())
    throw format_error::create(st.source(), name + ".scale",
                               "a scale is not finite and positive, or an offset not finite");
  return n;
}

}  // namespace detail

[[nodiscard]] inline nn::safetensors to_safetensors(const policy_set& p) {
  nn::safetensors st;
  auto& m = st.metadata();
  m["policy.task"] = p.task;
  m["policy.agents"] = std::to_string(p.agents.size());
  m["policy.horizon"] = std::to_string(p.chunk.horizon);
  m["policy.observation_steps"] = std::to_string(p.chunk.observation_steps);
  m["policy.execute"] = std::to_string(p.chunk.execute);
  m["policy.relative_joints"] = p.chunk.relative_joints ? "true" : "false";
  m["policy.schedule_steps"] = std::to_string(p.schedule_steps);
  for (std::size_t i = 0; i < p.agents.size(); ++i) {
    const std::string prefix = detail::agent_prefix(i);
    diffusion::put(st, p.agents[i].network, prefix);
    detail::put(st, prefix + "observation", p.agents[i].observation);
    detail::put(st, prefix + "action", p.agents[i].action);
  }
  return st;
}

// Rebuilds a set from its tensors: every size checked against the others (format_error naming
// the tensor or field).
[[nodiscard]] inline policy_set from_safetensors(const nn::safetensors& st) {
  const auto count = [&](const std::string& key) {
    return nn::metadata_count(st, key, nn::metadata_field(st, key, "policy set"));
  };
  policy_set p;
  p.task = nn::metadata_field(st, "policy.task", "policy set");
  p.chunk.horizon = count("policy.horizon");
  p.chunk.observation_steps = count("policy.observation_steps");
  p.chunk.execute = count("policy.execute");
  const std::string relative = nn::metadata_field(st, "policy.relative_joints", "policy set");
  if (relative != "true" && relative != "false")
    throw format_error::create(st.source(), "policy.relative_joints",
                               "must be true or false, not '" + relative + "'");
  p.chunk.relative_joints = relative == "true";
  p.schedule_steps = count("policy.schedule_steps");
  try {
    p.chunk.check();
  } catch (const error& e) {
    throw format_error::create(st.source(), "", e.what());
  }
  const std::size_t agents = count("policy.agents");
  if (agents == 0 || agents > 64)
    throw format_error::create(st.source(), "", "policy.agents must be 1 … 64");
  for (std::size_t i = 0; i < agents; ++i) {
    const std::string prefix = detail::agent_prefix(i);
    diffusion::denoiser<float> net = diffusion::get_denoiser<float>(st, prefix);
    const std::size_t o = net.config().observation_size;
    if (net.config().trajectory_size != p.chunk.chunk_size() || o % p.chunk.observation_steps != 0)
      throw format_error::create(st.source(), prefix + "trajectory_size",
                                 "the denoiser's sizes do not match the chunk settings (horizon " +
                                     std::to_string(p.chunk.horizon) + ", observation_steps " +
                                     std::to_string(p.chunk.observation_steps) + ")");
    const auto entries = static_cast<Eigen::Index>(o / p.chunk.observation_steps);
    normalizer obs = detail::get_normalizer(st, prefix + "observation", entries);
    normalizer act = detail::get_normalizer(st, prefix + "action", arm::action_size);
    p.agents.push_back({std::move(net), std::move(obs), std::move(act)});
  }
  if (p.agents.front().conditioned() != p.agents.back().conditioned())
    throw format_error::create(st.source(), "",
                               "some agents' policies are conditioned on z, others not");
  return p;
}

inline void save(const policy_set& p, const std::filesystem::path& file) {
  nn::write_safetensors(file, to_safetensors(p));
}
[[nodiscard]] inline policy_set load_policy_set(const std::filesystem::path& file) {
  return from_safetensors(nn::read_safetensors(file));
}

}  // namespace ltldiff::policy

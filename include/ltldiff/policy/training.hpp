// ltldiff/policy/training.hpp — chunk policies trained from a demonstration folder
// (docs/demonstrations.md's format): one training window per agent and recorded step (the
// observation history up to that step, the chunk of actions from it), normalisation fitted on
// the folder, one denoiser per agent trained by ε-prediction. Same folder, options and seed:
// the same weights, bit for bit.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <optional>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/dataset.hpp"
#include "ltldiff/diffusion/denoiser.hpp"
#include "ltldiff/diffusion/schedule.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/embedding.hpp"
#include "ltldiff/policy/chunk.hpp"
#include "ltldiff/policy/chunk_policy.hpp"
#include "ltldiff/policy/normalizer.hpp"

namespace ltldiff::policy {

struct policy_training {
  chunk_options chunk;
  bool conditioned = false;  // LTLDiff's policies: z_φ of each episode's formula as an input
  std::size_t schedule_steps = 100;
  std::vector<std::size_t> hidden{256, 256, 256};
  std::size_t time_size = 64;
  diffusion::train_options train{.steps = 4000,
                                 .batch = 256,
                                 .learning_rate = 1e-3,
                                 .weight_decay = 1e-6,
                                 .clip_norm = 1.0,
                                 .ema_decay = 0.995};
  // Smallest scale an observation entry is divided by (its units: m, rad, quaternion, flag).
  // Entries are centred and divided by their standard deviation only where it exceeds this:
  // the small spreads of 50 scenes, magnified, made policies brittle (docs/policy.md).
  float observation_floor = 3.0f;
  float action_floor = 1e-3f;  // smallest half-range of an action entry
};

// One agent's raw training windows: column j is window j (episodes in order, steps in order).
struct agent_windows {
  Eigen::MatrixXf states;     // O × (every recorded state): for fitting the normaliser
  Eigen::MatrixXf histories;  // S·O × M: states t − S + 1 … t, oldest first (the first repeated
                              // before the episode's start)
  Eigen::MatrixXf chunks;      // 8H × M: actions t … t + H − 1, step-major (the last repeated
                               // past the episode's end), in the policy's frame (to_policy_frame
                               // at step t's joints)
  Eigen::MatrixXf embeddings;  // 128 × M, the episode's z_φ; 0 × M unless asked for
};

// The windows of agent `agent` over the episodes (with their manifest entries).
[[nodiscard]] inline agent_windows make_windows(const std::vector<arm::demo_arrays>& episodes,
                                                const std::vector<arm::demo_entry>& entries,
                                                std::size_t agent, const chunk_options& c,
                                                bool with_embedding) {
  c.check();
  if (episodes.empty()) throw error::create("ltldiff::policy: no episodes to train on");
  const std::size_t raw = episodes.front().observation, S = c.observation_steps, H = c.horizon;
  const std::size_t O = observed_size(raw, episodes.front().agents);
  constexpr std::size_t A = arm::action_size;
  std::size_t states = 0, windows = 0;
  for (const arm::demo_arrays& e : episodes) {
    if (e.observation != raw || e.agents != episodes.front().agents || agent >= e.agents ||
        e.steps == 0 || raw < other_agent_first + other_agent_entries)
      throw error::create("ltldiff::policy: episode with " + std::to_string(e.steps) + " steps, " +
                          std::to_string(e.agents) + " agents and " +
                          std::to_string(e.observation) +
                          " observation entries cannot give windows for agent " +
                          std::to_string(agent) + " (" + std::to_string(raw) + " entries)");
    states += e.steps + 1;
    windows += e.steps;
  }
  agent_windows w;
  const auto I = [](std::size_t v) { return static_cast<Eigen::Index>(v); };
  w.states.resize(I(O), I(states));
  w.histories.resize(I(S * O), I(windows));
  w.chunks.resize(I(H * A), I(windows));
  w.embeddings.resize(with_embedding ? I(ltlf::paper_embedding_dim) : 0, I(windows));
  std::size_t s = 0, m = 0;
  for (std::size_t k = 0; k < episodes.size(); ++k) {
    const arm::demo_arrays& e = episodes[k];
    const std::size_t n = e.agents;
    Eigen::VectorXf seen(I(O));
    const auto state = [&](std::size_t t) -> const Eigen::VectorXf& {
      observe_state(
          agent, n, raw, [&](std::size_t j) { return e.obs.data() + (t * n + j) * raw; },
          seen.data());
      return seen;
    };
    const auto action = [&](std::size_t t) {
      return Eigen::Map<const Eigen::Matrix<double, A, 1>>(e.action.data() + (t * n + agent) * A)
          .cast<float>();
    };
    Eigen::VectorXf z;
    if (with_embedding) {
      const std::vector<double>& v = entries.at(k).embedding;
      if (v.size() != ltlf::paper_embedding_dim)
        throw error::create("ltldiff::policy: episode " + entries.at(k).dir + " has " +
                            std::to_string(v.size()) + " embedding numbers, not " +
                            std::to_string(ltlf::paper_embedding_dim));
      z = Eigen::Map<const Eigen::VectorXd>(v.data(), I(v.size())).cast<float>();
    }
    for (std::size_t t = 0; t <= e.steps; ++t) w.states.col(I(s++)) = state(t);
    for (std::size_t t = 0; t < e.steps; ++t, ++m) {
      for (std::size_t j = 0; j < S; ++j)
        w.histories.col(I(m)).segment(I(j * O), I(O)) = state(t + j >= S - 1 ? t + j - (S - 1) : 0);
      for (std::size_t h = 0; h < H; ++h)
        w.chunks.col(I(m)).segment(I(h * A), I(A)) = action(std::min(t + h, e.steps - 1));
      // The agent's joints at step t: the first entries of its own observation.
      to_policy_frame(c, std::span(w.chunks.col(I(m)).data(), H * A),
                      e.obs.data() + (t * n + agent) * raw);
      if (with_embedding) w.embeddings.col(I(m)) = z;
    }
  }
  return w;
}

// Trains the policies of every agent of the dataset in `dir`. `log`, if given, gets a line per
// agent, and the trainer's progress lines (o.train.log_every) go to o.train.log, or if that is
// null to `log`; without `log` nothing is written (as train_guide). Agent i's weights come from an
// engine seeded with (seed, i) alone, so `jobs` agents trained at a time on their own threads give
// the same bits; with several jobs each agent's lines are buffered and written, in agent order,
// when all are done — the same text on the same streams as one job writes, and no stream written
// from two threads.
[[nodiscard]] inline policy_set train_policies(const std::filesystem::path& dir,
                                               const policy_training& o, std::uint64_t seed,
                                               std::ostream* log = nullptr, unsigned jobs = 1) {
  o.chunk.check();
  const arm::dataset_manifest m = arm::read_manifest(dir);
  if (m.episodes.empty())
    throw error::create((dir / "manifest.json").string() + ": the dataset has no episodes");
  std::vector<arm::demo_arrays> episodes;
  for (std::size_t k = 0; k < m.episodes.size(); ++k)
    episodes.push_back(arm::read_episode(dir, m, k));
  const diffusion::noise_schedule schedule =
      diffusion::noise_schedule::squared_cosine(o.schedule_steps);
  // progress: this agent's own lines; trainer_log: its trainer's.
  const auto train_agent = [&](std::size_t i, std::ostream* progress, std::ostream* trainer_log) {
    agent_windows w = make_windows(episodes, m.episodes, i, o.chunk, o.conditioned);
    normalizer obs = normalizer::moments(w.states, o.observation_floor);
    // Each action entry's range over every step of every chunk (8 × H·M, the same numbers).
    normalizer act = normalizer::range(
        Eigen::Map<const Eigen::MatrixXf>(w.chunks.data(), Eigen::Index(arm::action_size),
                                          w.chunks.size() / Eigen::Index(arm::action_size)),
        o.action_floor);
    obs.apply(w.histories);
    act.apply(w.chunks);
    diffusion::denoiser_config c;
    c.trajectory_size = o.chunk.chunk_size();
    c.embedding_size = o.conditioned ? ltlf::paper_embedding_dim : 0;
    c.observation_size = std::size_t(w.histories.rows());
    c.time_size = o.time_size;
    c.hidden = o.hidden;
    std::seed_seq sequence{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(i)};
    std::mt19937_64 engine(sequence);
    diffusion::denoiser<float> net(c, engine);
    diffusion::denoiser_dataset<float> data;
    data.trajectories = std::move(w.chunks);
    if (o.conditioned) {
      data.conditions.resize(w.embeddings.rows() + w.histories.rows(), w.histories.cols());
      data.conditions << w.embeddings, w.histories;
    } else {
      data.conditions = std::move(w.histories);
    }
    if (progress != nullptr)
      *progress << "training " << arm::world::agent_name(i) << "'s policy on "
                << data.trajectories.cols() << " windows of " << m.episodes.size() << " episodes\n"
                << std::flush;
    diffusion::train_options t = o.train;
    t.log = trainer_log;
    (void)diffusion::train(net, schedule, data, t, engine);
    return agent_policy{std::move(net), std::move(obs), std::move(act)};
  };
  policy_set p;
  p.task = m.task;
  p.chunk = o.chunk;
  p.schedule_steps = o.schedule_steps;
  std::ostream* const trainer_log = log == nullptr ? nullptr : o.train.log ? o.train.log : log;
  if (jobs <= 1 || m.agents == 1) {
    for (std::size_t i = 0; i < m.agents; ++i) p.agents.push_back(train_agent(i, log, trainer_log));
    return p;
  }
  // Per agent one buffer per stream (one when both are the same stream).
  struct buffered {
    std::ostringstream own, trainer;
  };
  const bool one_stream = trainer_log == log;
  std::vector<std::optional<agent_policy>> trained(m.agents);
  std::vector<buffered> lines(m.agents);
  std::vector<std::exception_ptr> errors(m.agents);
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i; (i = next++) < m.agents;) try {
        std::ostream* own = log != nullptr ? &lines[i].own : nullptr;
        std::ostream* trainer = trainer_log == nullptr ? nullptr
                                : one_stream           ? own
                                                       : &lines[i].trainer;
        trained[i].emplace(train_agent(i, own, trainer));
      } catch (...) {
        errors[i] = std::current_exception();
      }
  };
  std::vector<std::thread> threads;
  for (unsigned j = 0; j < std::min<std::size_t>(jobs, m.agents); ++j) threads.emplace_back(work);
  for (std::thread& th : threads) th.join();
  for (std::size_t i = 0; i < m.agents; ++i) {
    if (errors[i]) std::rethrow_exception(errors[i]);
    if (log != nullptr) *log << lines[i].own.str() << std::flush;
    if (trainer_log != nullptr && !one_stream) *trainer_log << lines[i].trainer.str() << std::flush;
    p.agents.push_back(std::move(*trained[i]));
  }
  return p;
}

}  // namespace ltldiff::policy

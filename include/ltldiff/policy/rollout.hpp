// ltldiff/policy/rollout.hpp — chunk policies acting in the arm world: a batch of seeded
// episodes run together, one sampler call per decision for every episode still running (each
// with its own observations and noise engine), the first `execute` actions of each joint chunk
// played, the task's success check after every executed chunk (as RoboFactory checks), until
// success or the step cap. Each episode's proposition trace, collisions and steps are recorded.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/task.hpp"
#include "ltldiff/arm/world.hpp"
#include "ltldiff/diffusion/ltlmag.hpp"
#include "ltldiff/diffusion/regressor.hpp"
#include "ltldiff/diffusion/reverse_plan.hpp"
#include "ltldiff/diffusion/schedule.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/embedding.hpp"
#include "ltldiff/ltlf/evaluate.hpp"
#include "ltldiff/policy/chunk_policy.hpp"

namespace ltldiff::policy {

struct rollout_options {
  std::size_t sampling_steps = 10;  // DDIM steps per decision (leading spacing)
  double eta = 0;                   // DDIM's η: 0 deterministic given the initial noise
  double clip = 1;     // clip x̂₀ to the normalised action box [−clip, clip]; 0: off
  long max_steps = 0;  // step cap; 0: the task's
  diffusion::guidance_schedule guidance{};  // ξ, when a regressor guides
};

struct episode_result {
  std::uint64_t seed = 0;
  bool success = false;    // the task's check passed (after an executed chunk)
  bool satisfied = false;  // the task's formula (X read as WX) on the executed trace
  long steps = 0;
  long collision_steps = 0;
  long decisions = 0;
  arm::episode episode;  // trace, margins, TCP paths, actions, collisions
};

// The engine episode `seed` draws its sampling noise from; the scene's is std::mt19937_64(seed),
// as for the scripted solution.
[[nodiscard]] inline std::mt19937_64 sampling_engine(std::uint64_t seed) {
  std::seed_seq s{std::uint32_t(seed), std::uint32_t(seed >> 32), 0x5eedu};
  return std::mt19937_64(s);
}

// Runs one episode per seed of task `t` with the policies `p` (and the regressor `g`, if not
// null, guiding as LTLMAG does). z: z_φ given to conditioned policies and to the regressor,
// 128 × 1 for every episode or 128 × seeds.size() (one per episode); 0 rows if neither reads
// it. progress(done, running, step) is called after every decision. The results depend only on
// the arguments: the same seeds give the same episodes bit for bit.
template <class Progress>
[[nodiscard]] std::vector<episode_result> run_episodes(const arm::task& t, const policy_set& p,
                                                       const diffusion::regressor<float>* g,
                                                       const Eigen::MatrixXf& z,
                                                       std::span<const std::uint64_t> seeds,
                                                       const rollout_options& o,
                                                       Progress&& progress) {
  if (p.task != t.name)
    throw error::create("ltldiff::policy: the policies were trained on '" + p.task + "', not on '" +
                        t.name + "'");
  if (p.agents.size() != t.agents)
    throw dimension_error::create("ltldiff::policy: run_episodes", "agents (the task's)", t.agents,
                                  p.agents.size());
  const chunk_options& c = p.chunk;
  c.check();
  if ((p.conditioned() || g != nullptr) &&
      (z.rows() != Eigen::Index(ltlf::paper_embedding_dim) ||
       (z.cols() != 1 && z.cols() != Eigen::Index(seeds.size()))))
    throw dimension_error::create(
        "ltldiff::policy: run_episodes", "z (128 × 1, or 128 × one per episode)",
        {Eigen::Index(ltlf::paper_embedding_dim), 1}, {z.rows(), z.cols()});
  const diffusion::noise_schedule schedule =
      diffusion::noise_schedule::squared_cosine(p.schedule_steps);
  diffusion::sampler_options so;
  so.clip_sample = o.clip;
  so.guidance = o.guidance;
  const diffusion::basic_ltlmag_sampler<float> sampler(
      p.networks(), g, diffusion::ddim_plan(schedule, o.sampling_steps, o.eta), so, c.chunk_size());
  const long cap = o.max_steps > 0 ? o.max_steps : t.max_steps;
  const std::size_t E = seeds.size(), A = t.agents, S = c.observation_steps;
  constexpr auto act = Eigen::Index(arm::action_size);

  struct running {
    arm::world world;
    arm::episode_recorder recorder;
    std::deque<Eigen::VectorXf> history;  // per agent S observations, oldest first, flattened
    std::mt19937_64 engine;
    bool done = false;
  };
  std::vector<running> eps;
  eps.reserve(E);
  for (const std::uint64_t seed : seeds) {
    std::mt19937_64 scene_engine(seed);
    eps.push_back({arm::world(t.make_scene(scene_engine)),
                   arm::episode_recorder(t),
                   {},
                   sampling_engine(seed)});
    eps.back().recorder.record(eps.back().world);
  }
  const Eigen::Index O = eps.empty() ? 0 : eps.front().world.observation_size();
  for (const agent_policy& a : p.agents)
    if (a.observation.size() != O || a.network.config().observation_size != S * std::size_t(O))
      throw dimension_error::create("ltldiff::policy: run_episodes",
                                    "observation entries (the world's, as trained)", std::size_t(O),
                                    std::size_t(a.observation.size()));
  // The network input of one agent: its last S observations, normalised.
  const auto observe = [&](running& r) {
    Eigen::VectorXf now(Eigen::Index(A) * O);
    for (std::size_t i = 0; i < A; ++i) {
      const Eigen::VectorXd raw = r.world.observation(i);
      Eigen::MatrixXf v = raw.cast<float>();
      p.agents[i].observation.apply(v);
      now.segment(Eigen::Index(i) * O, O) = v;
    }
    if (r.history.empty())
      r.history.assign(S, now);
    else {
      r.history.pop_front();
      r.history.push_back(now);
    }
  };
  for (running& r : eps) observe(r);

  std::vector<episode_result> out(E);
  std::vector<std::size_t> active(E);
  for (std::size_t e = 0; e < E; ++e) active[e] = e;
  long decisions = 0;
  while (!active.empty()) {
    const auto B = Eigen::Index(active.size());
    // Per sample: agent n's history in rows n·S·O … (n+1)·S·O − 1, oldest first.
    Eigen::MatrixXf obs(Eigen::Index(A * S) * O, B);
    Eigen::MatrixXf zs = z.cols() <= 1 ? z : Eigen::MatrixXf(z.rows(), B);
    std::vector<std::mt19937_64> engines;
    engines.reserve(active.size());
    for (Eigen::Index b = 0; b < B; ++b) {
      running& r = eps[active[std::size_t(b)]];
      for (std::size_t i = 0; i < A; ++i)
        for (std::size_t j = 0; j < S; ++j)
          obs.col(b).segment(Eigen::Index(i * S + j) * O, O) =
              r.history[j].segment(Eigen::Index(i) * O, O);
      if (z.cols() > 1) zs.col(b) = z.col(Eigen::Index(active[std::size_t(b)]));
      engines.push_back(std::move(r.engine));
    }
    const Eigen::MatrixXf zin = zs.rows() == 0 ? Eigen::MatrixXf(0, 1) : zs;
    Eigen::MatrixXf chunks = sampler.sample(std::span(engines), zin, obs);
    ++decisions;
    for (Eigen::Index b = 0; b < B; ++b) {
      running& r = eps[active[std::size_t(b)]];
      r.engine = std::move(engines[std::size_t(b)]);
      Eigen::VectorXd action(Eigen::Index(A) * act);
      for (std::size_t h = 0; h < c.execute && r.world.steps() < cap; ++h) {
        for (std::size_t i = 0; i < A; ++i) {
          Eigen::MatrixXf a =
              chunks.col(b).segment(Eigen::Index(i * c.chunk_size() + h * std::size_t(act)), act);
          p.agents[i].action.invert(a);
          action.segment(Eigen::Index(i) * act, act) = a.cast<double>();
        }
        r.world.step(action);
        r.recorder.record(r.world,
                          std::span<const double>(action.data(), std::size_t(action.size())));
        observe(r);
      }
      const bool success = t.success(r.world);
      if (success || r.world.steps() >= cap) {
        r.done = true;
        episode_result& res = out[active[std::size_t(b)]];
        res.seed = seeds[active[std::size_t(b)]];
        res.success = success;
        res.steps = r.world.steps();
        res.decisions = decisions;
        res.episode = std::move(r.recorder.result());
        res.episode.seed = res.seed;
        res.episode.steps = res.steps;
        res.episode.success = success;
        res.collision_steps = res.episode.collision_steps;
        ltlf::formula_store store;
        res.satisfied =
            ltlf::holds(store, arm::task_formula(store, t), arm::to_trace(t, res.episode));
        res.episode.satisfied = res.satisfied;
      }
    }
    std::erase_if(active, [&](std::size_t e) { return eps[e].done; });
    progress(E - active.size(), active.size(), decisions);
  }
  return out;
}

}  // namespace ltldiff::policy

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
#include "ltldiff/policy/guidance.hpp"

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

// Runs one episode per seed of task `t` with the policies `p`, guided by `g` (LTLMAG with g_φ)
// if it is not null. Episode e is asked for formula fs.formulas[formula[e]] (`formula` has one
// index per episode, or one for all): its z_φ goes to conditioned policies and to g_φ, its DFA
// state after the history to g_φ, and its satisfaction is reported. progress(done, running,
// decisions) is called after every decision. The results depend only on the arguments: the same
// seeds give the same episodes bit for bit.
template <class Progress>
[[nodiscard]] std::vector<episode_result> run_episodes(
    const arm::task& t, const policy_set& p, const chunk_guide* g, const task_formulas& fs,
    std::span<const std::size_t> formula, std::span<const std::uint64_t> seeds,
    const rollout_options& o, Progress&& progress) {
  if (p.task != t.name)
    throw error::create("ltldiff::policy: the policies were trained on '" + p.task + "', not on '" +
                        t.name + "'");
  if (p.agents.size() != t.agents)
    throw dimension_error::create("ltldiff::policy: run_episodes", "agents (the task's)", t.agents,
                                  p.agents.size());
  const chunk_options& c = p.chunk;
  c.check();
  if (formula.size() != 1 && formula.size() != seeds.size())
    throw dimension_error::create("ltldiff::policy: run_episodes",
                                  "formula indices (one, or one per episode)", seeds.size(),
                                  formula.size());
  for (const std::size_t f : formula)
    if (f >= fs.formulas.size())
      throw error::create("ltldiff::policy: run_episodes: no formula " + std::to_string(f) +
                          " (the task has " + std::to_string(fs.formulas.size()) + ")");
  const auto formula_of = [&](std::size_t e) -> const arm::compiled_formula& {
    return fs.formulas[formula[formula.size() == 1 ? 0 : e]];
  };
  const diffusion::noise_schedule schedule =
      diffusion::noise_schedule::squared_cosine(p.schedule_steps);
  diffusion::sampler_options so;
  so.clip_sample = o.clip;
  so.guidance = o.guidance;
  const diffusion::basic_ltlmag_sampler<float> sampler(
      p.networks(), g != nullptr ? &g->regressor : nullptr,
      diffusion::ddim_plan(schedule, o.sampling_steps, o.eta), so, c.chunk_size());
  const long cap = o.max_steps > 0 ? o.max_steps : t.max_steps;
  const std::size_t E = seeds.size(), A = t.agents, S = c.observation_steps;
  const std::size_t P = t.propositions.size();
  constexpr auto act = Eigen::Index(arm::action_size);

  struct running {
    arm::world world;
    arm::episode_recorder recorder;
    std::deque<Eigen::VectorXf> history;  // S joint observations (normalised), oldest first
    std::mt19937_64 engine;
    std::size_t dfa_state = 0;  // of the episode's formula, after the states recorded so far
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
  }
  const Eigen::Index raw = eps.empty() ? 0 : eps.front().world.observation_size();
  const auto O = Eigen::Index(observed_size(std::size_t(raw), A));
  for (const agent_policy& a : p.agents)
    if (a.observation.size() != O || a.network.config().observation_size != S * std::size_t(O))
      throw dimension_error::create("ltldiff::policy: run_episodes",
                                    "observation entries (the world's, as trained)", std::size_t(O),
                                    std::size_t(a.observation.size()));
  if (g != nullptr && (g->layout.agents != A || g->layout.observation != std::size_t(raw) ||
                       g->regressor.config().joint_size != A * c.chunk_size()))
    throw error::create(
        "ltldiff::policy: run_episodes: the guide was trained for another task "
        "or other policies (its agents, observation or chunk size differ)");
  // Records the world's state: the trace, the DFA state, the observation history.
  const auto record = [&](running& r, std::size_t e, std::span<const double> action) {
    r.recorder.record(r.world, action);
    const arm::episode& rec = r.recorder.result();
    const std::size_t s = rec.trace.front().size() - 1;
    std::uint64_t letter = 0;
    for (std::size_t k = 0; k < P; ++k)
      if (rec.trace[k][s]) letter |= std::uint64_t{1} << k;
    r.dfa_state = formula_of(e).automaton.next(r.dfa_state, letter);
    std::vector<Eigen::VectorXf> own(A);
    for (std::size_t j = 0; j < A; ++j) {
      const Eigen::VectorXd o = r.world.observation(j);
      own[j] = o.cast<float>();
    }
    Eigen::VectorXf now(Eigen::Index(A) * O);
    for (std::size_t i = 0; i < A; ++i) {
      Eigen::MatrixXf v(O, 1);
      observe_state(
          i, A, std::size_t(raw), [&](std::size_t j) { return own[j].data(); }, v.data());
      p.agents[i].observation.apply(v);
      now.segment(Eigen::Index(i) * O, O) = v;
    }
    if (r.history.empty()) {
      r.history.assign(S, now);
    } else {
      r.history.pop_front();
      r.history.push_back(now);
    }
  };
  for (std::size_t e = 0; e < E; ++e) record(eps[e], e, {});

  std::vector<episode_result> out(E);
  std::vector<std::size_t> active(E);
  for (std::size_t e = 0; e < E; ++e) active[e] = e;
  const Eigen::Index nz = p.conditioned() ? Eigen::Index(ltlf::paper_embedding_dim) : 0;
  long decisions = 0;
  while (!active.empty()) {
    const auto B = Eigen::Index(active.size());
    // Per sample: agent n's history in rows n·S·O … (n+1)·S·O − 1, oldest first.
    Eigen::MatrixXf obs(Eigen::Index(A * S) * O, B), zs(nz, B);
    Eigen::MatrixXf guide(g != nullptr ? Eigen::Index(g->layout.size()) : 0, B);
    std::vector<std::mt19937_64> engines;
    engines.reserve(active.size());
    for (Eigen::Index b = 0; b < B; ++b) {
      const std::size_t e = active[std::size_t(b)];
      running& r = eps[e];
      for (std::size_t i = 0; i < A; ++i)
        for (std::size_t j = 0; j < S; ++j)
          obs.col(b).segment(Eigen::Index(i * S + j) * O, O) =
              r.history[j].segment(Eigen::Index(i) * O, O);
      const std::vector<double>& z = formula_of(e).embedding;
      for (Eigen::Index k = 0; k < nz; ++k) zs(k, b) = float(z[std::size_t(k)]);
      if (g != nullptr) g->layout.fill(guide.col(b), z, p, r.world, r.dfa_state);
      engines.push_back(std::move(r.engine));
    }
    const Eigen::MatrixXf chunks = sampler.sample(std::span(engines), zs, obs, guide);
    ++decisions;
    for (Eigen::Index b = 0; b < B; ++b) {
      const std::size_t e = active[std::size_t(b)];
      running& r = eps[e];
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
        record(r, e, std::span<const double>(action.data(), std::size_t(action.size())));
      }
      const bool success = t.success(r.world);
      if (success || r.world.steps() >= cap) {
        r.done = true;
        episode_result& res = out[e];
        res.seed = seeds[e];
        res.success = success;
        res.steps = r.world.steps();
        res.decisions = decisions;
        res.satisfied = formula_of(e).automaton.accepting(r.dfa_state);
        res.episode = std::move(r.recorder.result());
        res.episode.seed = res.seed;
        res.episode.steps = res.steps;
        res.episode.success = success;
        res.episode.satisfied = res.satisfied;
        res.collision_steps = res.episode.collision_steps;
      }
    }
    std::erase_if(active, [&](std::size_t e) { return eps[e].done; });
    progress(E - active.size(), active.size(), decisions);
  }
  return out;
}

}  // namespace ltldiff::policy

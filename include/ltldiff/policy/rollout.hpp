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
#include <limits>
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
#include "ltldiff/ltlf/monitor.hpp"
#include "ltldiff/policy/chunk_policy.hpp"
#include "ltldiff/policy/guidance.hpp"

namespace ltldiff::policy {

struct rollout_options {
  std::size_t sampling_steps = 10;  // DDIM steps per decision (leading spacing)
  double eta = 0;                   // DDIM's η: 0 deterministic given the initial noise
  double clip = 1;     // clip x̂₀ to the normalised action box [−clip, clip]; 0: off
  long max_steps = 0;  // step cap; 0: the task's
  diffusion::guidance_schedule guidance{};  // ξ, when a regressor guides
  // The shield (docs/policy.md, "Shielded rollouts"): K > 0 samples K joint chunks per decision
  // and episode in the same batch, rolls each through a copy of the world, drops those after
  // which the monitor's verdict on the episode's formula is violated, and executes the one with
  // the highest smooth robustness of history ‖ chunk (weak reading at the chunk's end). 0: off.
  std::size_t shield_candidates = 0;
  guidance_options shield_scoring{};  // τ and bottom of that robustness
};

struct episode_result {
  std::uint64_t seed = 0;
  bool success = false;    // the task's check passed (after an executed chunk)
  bool satisfied = false;  // the task's formula (X read as WX) on the executed trace
  long steps = 0;
  long collision_steps = 0;
  long decisions = 0;
  long shield_fallbacks = 0;  // shielded decisions where every candidate was violated
  arm::episode episode;       // trace, margins, TCP paths, actions, collisions
};

// The engine episode `seed` draws its sampling noise from; the scene's is std::mt19937_64(seed),
// as for the scripted solution.
[[nodiscard]] inline std::mt19937_64 sampling_engine(std::uint64_t seed) {
  std::seed_seq s{std::uint32_t(seed), std::uint32_t(seed >> 32), 0x5eedu};
  return std::mt19937_64(s);
}

namespace detail {

// The shield's pick among K candidate joint chunks (columns of `candidates`) for an episode in
// world state `w` with its recorded history `rec` and DFA state `state`: the index of the
// highest-scoring candidate after which the monitor's verdict is not violated, or −1 − the
// index of the highest-scoring one if every candidate is violated. `history` is scratch.
[[nodiscard]] inline Eigen::Index shield_choice(const arm::task& t, const arm::episode& rec,
                                                const arm::world& w, std::size_t state,
                                                const ltlf::dfa_monitor& monitor,
                                                const ltlf::dfa& automaton, chunk_scorer& scorer,
                                                const Eigen::Ref<const Eigen::MatrixXf>& candidates,
                                                std::vector<double>& history) {
  const std::size_t P = t.propositions.size(), past = rec.trace.front().size();
  history.resize(past * P);
  for (std::size_t s = 0; s < past; ++s)
    for (std::size_t k = 0; k < P; ++k) history[s * P + k] = rec.margins[k][s];
  scorer.set_history(history);
  Eigen::Index best = -1, best_any = 0;
  double best_score = -std::numeric_limits<double>::infinity(), best_any_score = best_score;
  for (Eigen::Index k = 0; k < candidates.cols(); ++k) {
    const double rho =
        scorer.score(w, std::span(candidates.col(k).data(), std::size_t(candidates.rows())), {});
    const std::span<const double> signal = scorer.signal();
    std::size_t q = state;
    bool violated = false;
    for (std::size_t s = past; s * P < signal.size() && !violated; ++s) {
      std::uint64_t letter = 0;
      for (std::size_t j = 0; j < P; ++j)
        if (signal[s * P + j] > 0) letter |= std::uint64_t{1} << j;
      q = automaton.next(q, letter);
      violated = monitor.at(q) == ltlf::verdict::violated;
    }
    if (rho > best_any_score) best_any_score = rho, best_any = k;
    if (!violated && rho > best_score) best_score = rho, best = k;
  }
  return best >= 0 ? best : -1 - best_any;
}

}  // namespace detail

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
    long shield_fallbacks = 0;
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
  // The shield's candidates per episode (1 without it), its monitors and scorers per formula.
  const std::size_t K = std::max<std::size_t>(1, o.shield_candidates);
  std::vector<ltlf::dfa_monitor> monitors;
  std::vector<chunk_scorer> scorers;
  if (o.shield_candidates > 0)
    for (const arm::compiled_formula& f : fs.formulas) {
      monitors.emplace_back(f.automaton);
      scorers.emplace_back(t, p, f, o.shield_scoring);
    }
  std::vector<double> history;
  long decisions = 0;
  while (!active.empty()) {
    const auto B = Eigen::Index(active.size() * K);
    // Per sample (episode b's candidate k in column b·K + k): agent n's history in rows
    // n·S·O … (n+1)·S·O − 1, oldest first.
    Eigen::MatrixXf obs(Eigen::Index(A * S) * O, B), zs(nz, B);
    Eigen::MatrixXf guide(g != nullptr ? Eigen::Index(g->layout.size()) : 0, B);
    std::vector<std::mt19937_64> engines;
    engines.reserve(std::size_t(B));
    for (std::size_t b = 0; b < active.size(); ++b) {
      const std::size_t e = active[b];
      running& r = eps[e];
      const auto c0 = Eigen::Index(b * K);
      for (std::size_t i = 0; i < A; ++i)
        for (std::size_t j = 0; j < S; ++j)
          obs.col(c0).segment(Eigen::Index(i * S + j) * O, O) =
              r.history[j].segment(Eigen::Index(i) * O, O);
      const std::vector<double>& z = formula_of(e).embedding;
      for (Eigen::Index k = 0; k < nz; ++k) zs(k, c0) = float(z[std::size_t(k)]);
      if (g != nullptr) g->layout.fill(guide.col(c0), z, p, r.world, r.dfa_state);
      for (Eigen::Index k = 1; k < Eigen::Index(K); ++k) {
        obs.col(c0 + k) = obs.col(c0);
        zs.col(c0 + k) = zs.col(c0);
        guide.col(c0 + k) = guide.col(c0);
      }
      if (K == 1) {
        engines.push_back(std::move(r.engine));
      } else {
        for (std::size_t k = 0; k < K; ++k) {
          const std::uint64_t draw = r.engine();
          std::seed_seq seq{std::uint32_t(draw), std::uint32_t(draw >> 32), std::uint32_t(k)};
          engines.emplace_back(seq);
        }
      }
    }
    const Eigen::MatrixXf chunks = sampler.sample(std::span(engines), zs, obs, guide);
    ++decisions;
    for (std::size_t b = 0; b < active.size(); ++b) {
      const std::size_t e = active[b];
      running& r = eps[e];
      Eigen::Index chosen = Eigen::Index(b * K);
      if (K == 1) {
        r.engine = std::move(engines[b]);
      } else {
        const std::size_t f = formula[formula.size() == 1 ? 0 : e];
        chosen = detail::shield_choice(
            t, r.recorder.result(), r.world, r.dfa_state, monitors[f], fs.formulas[f].automaton,
            scorers[f], chunks.middleCols(Eigen::Index(b * K), Eigen::Index(K)), history);
        if (chosen < 0) {
          ++r.shield_fallbacks;
          chosen = -chosen - 1;
        }
        chosen += Eigen::Index(b * K);
      }
      Eigen::VectorXd action(Eigen::Index(A) * act);
      std::vector<arm::joint_vector> decided(A);  // the joints the chunk was decided at
      for (std::size_t i = 0; i < A; ++i) decided[i] = r.world.arm(i).q;
      for (std::size_t h = 0; h < c.execute && r.world.steps() < cap; ++h) {
        for (std::size_t i = 0; i < A; ++i)
          p.decode(i, chunks.col(chosen).data() + i * c.chunk_size() + h * std::size_t(act),
                   decided[i].data(), action.data() + Eigen::Index(i) * act);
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
        res.shield_fallbacks = r.shield_fallbacks;
      }
    }
    std::erase_if(active, [&](std::size_t e) { return eps[e].done; });
    progress(E - active.size(), active.size(), decisions);
  }
  return out;
}

}  // namespace ltldiff::policy

// ltldiff/arm/demo.hpp — demonstration generation (paper §3.4): the LTLf-guided generator (phases
// from the formula's DFA, an online monitor on the proposition trace, concurrent segments,
// motion parameters modulated by z_φ) and RoboFactory's baseline (the fixed schedule, every
// primitive a barrier, kept on the success check alone). docs/demonstrations.md.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "ltldiff/arm/dataset.hpp"
#include "ltldiff/arm/modulation.hpp"
#include "ltldiff/arm/phases.hpp"
#include "ltldiff/arm/script.hpp"
#include "ltldiff/arm/task.hpp"
#include "ltldiff/arm/world.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/dfa.hpp"
#include "ltldiff/ltlf/embedding.hpp"
#include "ltldiff/ltlf/evaluate.hpp"
#include "ltldiff/ltlf/monitor.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "ltldiff/ltlf/program.hpp"

namespace ltldiff::arm {

enum class generator { ltlf, baseline };

[[nodiscard]] inline const char* to_string(generator g) noexcept {
  return g == generator::ltlf ? "ltlf" : "baseline";
}

struct demo_options {
  int max_attempts = 5;  // per scene; then the scene is given up
  long guard_wait = 40;  // steps a segment may wait for its needs or its last milestone
  bool modulate = true;  // LTLf generator: motion parameters from z_φ
  bool jitter = true;    // per-attempt parameter jitter (both generators)
};

// A formula compiled for generation: its WX reading's DFA over the task's propositions, the
// embedding of the formula as written, the reading printed.
struct compiled_formula {
  std::string variant;
  std::string written;
  std::string enforced;
  std::vector<double> embedding;
  ltlf::formula_store store;
  ltlf::formula phi;  // enforced, in `store`
  ltlf::dfa automaton;
  std::vector<bool> in_formula;  // per task proposition: does the formula mention it?

  compiled_formula(const task& t, const task_variant& v)
      : variant(v.name),
        written(v.formula),
        phi(ltlf::weak_next_reading(store, ltlf::parse(store, v.formula))),
        automaton(ltlf::to_dfa(store, phi, t.proposition_names())) {
    enforced = ltlf::to_string(store, phi);
    const std::vector<std::string> used = ltlf::program(store, phi).atoms();
    for (const std::string& p : t.proposition_names())
      in_formula.push_back(std::find(used.begin(), used.end(), p) != used.end());
    embedding = ltlf::embed<double>(store, ltlf::parse(store, v.formula), t.proposition_names());
  }
};

// One generated demonstration: kept or not, with its arrays and verdicts.
struct demo {
  bool kept = false;
  int attempts = 0;
  std::string failure;  // the last failed attempt's reason
  std::uint64_t seed = 0;
  std::string variant;
  bool success = false, satisfied = false;
  long steps = 0;
  std::vector<demo_phase> phases;
  demo_arrays arrays;
  std::vector<motion_parameters> parameters;  // per segment, as used
};

namespace detail {

// The demonstration's scene seed and the attempt's jitter engine.
[[nodiscard]] inline std::mt19937_64 attempt_engine(std::uint64_t seed, int attempt) {
  std::seed_seq s{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(attempt), 0x6c74u};
  return std::mt19937_64(s);
}

[[nodiscard]] inline ltlf::trace props_trace(const task& t, const demo_arrays& a) {
  ltlf::trace tr(t.proposition_names(), a.steps + 1);
  for (std::size_t s = 0; s <= a.steps; ++s)
    for (std::size_t k = 0; k < a.propositions; ++k)
      tr.set(k, s, a.props[s * a.propositions + k] != 0);
  return tr;
}

class attempt_failed : public error {
 public:
  using error::error;
  [[nodiscard]] static attempt_failed create(const std::string& m) { return attempt_failed(m); }
};

// One LTLf-guided attempt on the scene of `seed`; throws attempt_failed, plan_error or
// step_limit when it fails.
inline void ltlf_attempt(const task& t, const compiled_formula& f, std::uint64_t seed,
                         std::mt19937_64& engine, const demo_options& o, demo& d) {
  std::mt19937_64 scene_engine(seed);
  world w(t.make_scene(scene_engine));
  demo_recorder rec(t);
  rec.record(w);
  ltlf::dfa_monitor monitor(f.automaton);
  std::optional<long> violated;
  if (monitor.step(rec.last_letter()) == ltlf::verdict::violated) violated = 0;
  const solution_structure s = t.structure();
  const phase_plan plan = derive_phases(t, s, f.automaton, rec.last_letter());
  const detail::resolved_structure r(t, s);

  // Per segment: nominal parameters, modulated by z_φ where its milestones set one of the
  // formula's propositions, then jittered (one draw per attempt).
  const jitter j = o.jitter ? draw_jitter(engine) : jitter{};
  script_options base;
  base.max_steps = t.max_steps;
  base.barrier = false;
  std::vector<script_options> options;
  d.parameters.clear();
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    bool touches = false;
    for (const auto& m : r.milestones_of(i))
      for (const literal& l : m) touches = touches || f.in_formula[l.proposition];
    const motion_parameters p =
        jittered(o.modulate ? modulate(f.embedding, touches) : motion_parameters{}, j);
    d.parameters.push_back(p);
    options.push_back(with_parameters(base, p));
  }

  executor x(w, base, [&](const world& now, std::span<const double> action) {
    rec.record(now, action);
    if (monitor.step(rec.last_letter()) == ltlf::verdict::violated && !violated)
      violated = now.steps();
  });
  const auto check = [&](const std::string& during) {
    if (violated)
      throw attempt_failed::create(
          "step " + std::to_string(*violated) + " (" + during +
          "): the proposition trace entered the formula's rejecting states");
  };
  check("the start");
  d.phases.clear();
  for (std::size_t k = 0; k < plan.phases.size(); ++k) {
    const phase& p = plan.phases[k];
    d.phases.push_back({p.name, w.steps()});
    struct progress {
      std::size_t segment, next = 0;
      long waited = 0;
      bool ended = false;
    };
    std::vector<progress> runs;
    for (std::size_t i : p.segments) runs.push_back({i});
    for (;;) {
      bool all_ended = true;
      for (progress& g : runs) {
        if (g.ended) continue;
        const segment& seg = s.segments[g.segment];
        bool idle = true;
        for (std::size_t a : seg.agents) idle = idle && x.idle(a);
        if (!idle) {
          all_ended = false;
          continue;
        }
        const std::uint64_t letter = rec.last_letter();
        const bool may_start = g.next > 0 || detail::holds(letter, r.needs_of(g.segment));
        if (may_start && g.next < seg.steps.size()) {
          if (g.next == 0) g.waited = 0;  // the wait for its needs is over
          x.set_options(options[g.segment]);
          seg.steps[g.next++].run(x);
          all_ended = false;
          continue;
        }
        const bool reached = r.milestones_of(g.segment).empty() ||
                             detail::holds(letter, r.milestones_of(g.segment).back());
        if (may_start && reached) {
          g.ended = true;
          continue;
        }
        all_ended = false;
        if (++g.waited > o.guard_wait) {
          const auto& wanted = may_start ? seg.milestones.back() : seg.needs;
          std::string literals;
          for (const std::string& l : wanted) literals += (literals.empty() ? "" : ", ") + l;
          throw attempt_failed::create(
              "phase " + std::to_string(k + 1) + " (" + p.name + "): segment '" + seg.name + "' " +
              (may_start ? "played its primitives but its last milestone ("
                         : "waited for its needs (") +
              literals + ") did not hold within " + std::to_string(o.guard_wait) + " steps");
        }
      }
      if (all_ended) break;
      x.advance();
      check("phase " + std::to_string(k + 1));
    }
  }
  // Hold until the monitor accepts (a pending eventuality may need the final letter a while).
  for (long k = 0; monitor.current() != ltlf::verdict::satisfied &&
                   monitor.current() != ltlf::verdict::presumably_satisfied;
       ++k) {
    if (k >= o.guard_wait)
      throw attempt_failed::create("the formula was not satisfied within " +
                                   std::to_string(o.guard_wait) + " steps of the last phase");
    x.advance();
    check("after the last phase");
  }
  d.steps = w.steps();
  d.success = t.success(w);
  d.arrays = rec.take();
  d.satisfied = ltlf::holds(f.store, f.phi, props_trace(t, d.arrays));
  if (!d.success)
    throw attempt_failed::create("the task's success check failed on the final state");
  if (!d.satisfied)  // the monitor accepted; the evaluator is the independent check
    throw attempt_failed::create("the recorded trace does not satisfy the formula");
}

// One baseline attempt: RoboFactory's schedule through the barrier executor (the code path of
// run_script), with the attempt's jitter; throws plan_error or step_limit.
inline void baseline_attempt(const task& t, const compiled_formula& f, std::uint64_t seed,
                             std::mt19937_64& engine, const demo_options& o, demo& d) {
  std::mt19937_64 scene_engine(seed);
  world w(t.make_scene(scene_engine));
  demo_recorder rec(t);
  rec.record(w);
  const motion_parameters p = jittered({}, o.jitter ? draw_jitter(engine) : jitter{});
  d.parameters.assign(1, p);
  script_options options = with_parameters({}, p);
  options.max_steps = t.max_steps;
  executor x(w, options,
             [&](const world& now, std::span<const double> action) { rec.record(now, action); });
  d.phases.clear();
  for (script_step& step : scripted_solution(t)) {
    d.phases.push_back({step.name, w.steps()});
    step.run(x);
  }
  d.steps = w.steps();
  d.success = t.success(w);
  d.arrays = rec.take();
  d.satisfied = ltlf::holds(f.store, f.phi, props_trace(t, d.arrays));
  if (!d.success)
    throw attempt_failed::create("the task's success check failed on the final state");
}

}  // namespace detail

// Generates one demonstration on the scene of `seed`: up to max_attempts attempts with fresh
// jitter each; kept is the first attempt that passes (LTLf: the monitor never rejected, every
// phase ended in time, the formula holds on the trace and the success check passes; baseline:
// the success check passes). Deterministic in (task, formula, seed, options).
[[nodiscard]] inline demo generate_demo(const task& t, const compiled_formula& f, generator g,
                                        std::uint64_t seed, const demo_options& o = {}) {
  demo d;
  d.seed = seed;
  d.variant = f.variant;
  if (o.max_attempts < 1)
    throw error::create("ltldiff::arm::generate_demo: max_attempts must be at least 1");
  // Without jitter every attempt would be the same run: one is enough.
  const int attempts = o.jitter ? o.max_attempts : 1;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    ++d.attempts;
    std::mt19937_64 jitter = detail::attempt_engine(seed, attempt);
    try {
      if (g == generator::ltlf)
        detail::ltlf_attempt(t, f, seed, jitter, o, d);
      else
        detail::baseline_attempt(t, f, seed, jitter, o, d);
      d.kept = true;
      d.failure.clear();
      return d;
    } catch (const phase_error&) {
      throw;  // the formula admits no order of the segments: no attempt can help
    } catch (const error& e) {
      d.failure = e.what();
    }
  }
  d.arrays = {};
  d.phases.clear();
  d.parameters.clear();
  d.steps = 0;
  d.success = d.satisfied = false;
  return d;
}

// The largest joint speed of a recorded episode (rad/s): max over steps, agents and joints of
// |Δq| / dt.
[[nodiscard]] inline double peak_joint_speed(const demo_arrays& a, double dt) {
  double peak = 0;
  const std::size_t row = a.agents * 8;
  for (std::size_t s = 0; s < a.steps; ++s)
    for (std::size_t i = 0; i < a.agents; ++i)
      for (std::size_t j = 0; j < 7; ++j) {
        const std::size_t k = s * row + i * 8 + j;
        peak = std::max(peak, std::abs(a.qpos[k + row] - a.qpos[k]) / dt);
      }
  return peak;
}

// The manifest entry of a kept demonstration made for formula f (its folder set by the writer).
[[nodiscard]] inline demo_entry entry_of(demo&& d, const compiled_formula& f) {
  demo_entry e;
  e.steps = d.steps;
  e.seed = d.seed;
  e.variant = f.variant;
  e.formula = f.enforced;
  e.embedding = f.embedding;
  e.success = d.success;
  e.satisfied = d.satisfied;
  e.attempts = d.attempts;
  e.phases = std::move(d.phases);
  return e;
}

// ---- many demonstrations ---------------------------------------------------------------------

// Demonstration scenes come from seeds 10^9 + 10^6·S + i (dataset seed S, index i); the
// experiments evaluate on seeds below 10^9, so the two never meet (docs/demonstrations.md).
inline constexpr std::uint64_t demo_seed_base = 1'000'000'000, demo_seed_stride = 1'000'000;

[[nodiscard]] inline std::uint64_t demo_seed(std::uint64_t dataset_seed, std::size_t index) {
  if (dataset_seed >= 1'000'000'000'000ull || index >= demo_seed_stride)
    throw error::create("ltldiff::arm::demo_seed: dataset seed " + std::to_string(dataset_seed) +
                        " or index " + std::to_string(index) +
                        " out of range (seed < 10^12, index < 10^6)");
  return demo_seed_base + dataset_seed * demo_seed_stride + index;
}

struct generation_request {
  generator kind = generator::ltlf;
  std::size_t demos = 0;
  std::uint64_t seed = 0;
  unsigned jobs = 1;
  demo_options options;
  std::size_t max_scenes = 0;  // scenes tried before giving up; 0: 2·demos + 20
};

struct generation_progress {
  std::size_t kept = 0, scenes = 0;
  long attempts = 0;  // over every scene tried, given up or kept
  double seconds = 0;
};

// The formulas a generator draws from: LTLf every one of the task's (demo i gets formula
// i mod count), the baseline the paper's alone.
[[nodiscard]] inline std::vector<task_variant> generator_formulas(const task& t, generator g) {
  std::vector<task_variant> all = t.formulas();
  if (g == generator::baseline) all.resize(1);
  return all;
}

// The manifest's variants for a generator: name and enforced formula.
[[nodiscard]] inline std::vector<dataset_variant> dataset_variants(const task& t, generator g) {
  std::vector<dataset_variant> out;
  for (const task_variant& v : generator_formulas(t, g))
    out.push_back({v.name, compiled_formula(t, v).enforced});
  return out;
}

// Generates `demos` kept demonstrations on scenes i = 0, 1, ... of the request's seed, spread
// over `jobs` threads, and hands each kept one to `keep` in index order, with the formula it
// was made for. The result does not depend on `jobs`. Throws ltldiff::error when max_scenes
// scenes give fewer demonstrations, phase_error when a formula admits no order of segments.
template <class Keep, class Progress>
generation_progress generate_demos(const task& t, const generation_request& q, Keep&& keep,
                                   Progress&& progress) {
  const std::vector<task_variant> formulas = generator_formulas(t, q.kind);
  const std::size_t max_scenes = q.max_scenes ? q.max_scenes : 2 * q.demos + 20;
  const unsigned jobs = std::max(1u, q.jobs);
  (void)demo_seed(q.seed, max_scenes - 1);  // the whole seed range, before any work
  // Each thread has its own formulas (stores and DFAs are not shared across threads), compiled
  // here, so that a formula that cannot be compiled throws on the calling thread.
  std::vector<std::vector<compiled_formula>> compiled(jobs);
  for (auto& mine : compiled)
    for (const task_variant& v : formulas) mine.emplace_back(t, v);
  const auto start = std::chrono::steady_clock::now();
  generation_progress p;
  const std::size_t batch = std::max<std::size_t>(4 * jobs, 8);
  while (p.kept < q.demos) {
    if (p.scenes >= max_scenes)
      throw error::create("ltldiff::arm::generate_demos: " + t.name + ": only " +
                          std::to_string(p.kept) + " of " + std::to_string(q.demos) +
                          " demonstrations from " + std::to_string(p.scenes) + " scenes");
    const std::size_t first = p.scenes, count = std::min(batch, max_scenes - first);
    std::vector<demo> results(count);
    std::vector<std::exception_ptr> errors(count);
    std::atomic<std::size_t> next{0};
    const auto work = [&](unsigned j) {
      for (std::size_t k; (k = next++) < count;) {
        const std::size_t i = first + k;
        try {
          results[k] = generate_demo(t, compiled[j][i % formulas.size()], q.kind,
                                     demo_seed(q.seed, i), q.options);
        } catch (...) {
          errors[k] = std::current_exception();
        }
      }
    };
    if (jobs == 1) {
      work(0);
    } else {
      std::vector<std::thread> threads;
      const unsigned used = unsigned(std::min<std::size_t>(jobs, count));
      for (unsigned j = 0; j < used; ++j) threads.emplace_back(work, j);
      for (std::thread& th : threads) th.join();
    }
    for (std::size_t k = 0; k < count && p.kept < q.demos; ++k) {
      if (errors[k]) std::rethrow_exception(errors[k]);
      ++p.scenes;
      p.attempts += results[k].attempts;
      if (!results[k].kept) continue;
      ++p.kept;
      keep(std::move(results[k]), compiled[0][(first + k) % formulas.size()]);
    }
    p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress(p);
  }
  return p;
}

}  // namespace ltldiff::arm

// ltldiff/arm/task.hpp — a RoboFactory task in the kinematic world: its scene and randomisation,
// success check, the paper's propositions as margins on the world state, its LTLf formula, and
// its scripted solution as a list of primitives; and the run of that solution into an episode
// (steps, success, the proposition trace and its verdict, collisions, TCP paths, actions).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/margin.hpp"
#include "ltldiff/arm/script.hpp"
#include "ltldiff/arm/world.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/evaluate.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/trace.hpp"
#include "ltldiff/ltlf/transform.hpp"

namespace ltldiff::arm {

// One of the paper's atomic propositions p1..pn as a predicate on the world state: true where
// its margin is > 0. A function of the state only (poses, openings, holds, the world's
// ever-held latches) — never of the formula, the step or the other propositions.
struct proposition {
  std::string name;        // "p1"
  std::string text;        // the paper's wording ("meat grasped")
  std::string definition;  // the physical test, as docs/tasks.md and `task show` state it
  std::function<margin(const margin_context&)> evaluate;
};

// One primitive of a scripted solution (RoboFactory's move / close / open calls), run against
// the executor when its turn comes, so targets are computed from the world at that moment.
struct script_step {
  std::string name;  // "panda-0 close", "both lift +0.2"
  std::function<void(executor&)> run;
};

// A sub-task of one or more agents: primitives run in order (targets computed as each starts),
// with what the demonstration generator uses to place it on the formula's DFA — the
// propositions that must hold when it starts (needs) and the ones its primitives make hold or fail,
// in the order they do (docs/demonstrations.md). A literal is a proposition's name, negated with a
// leading '!': "p1", "!p3".
struct segment {
  std::string name;                                  // "panda-0 grasps the meat"
  std::vector<std::size_t> agents;                   // the arms its primitives move
  std::vector<std::string> needs;                    // literals that hold when it may start
  std::vector<std::vector<std::string>> milestones;  // literals it makes hold, in order
  std::vector<script_step> steps;
};

// A task's solution: its segments (each agent's in the order it performs them: its own part of
// the solution is fixed) and RoboFactory's fixed schedule — rounds of segments run together,
// primitive by primitive, each primitive a barrier for every arm. `derived` names propositions
// that are Boolean functions of others ("p3" = "p1 & p2"), recomputed after every milestone.
struct solution_structure {
  std::vector<segment> segments;
  std::vector<std::vector<std::size_t>> schedule;
  std::vector<std::pair<std::string, std::string>> derived;
};

namespace detail {

// Plans the callable's primitives without playing them, then plays them together.
template <class Plan>
void run_together(executor& x, Plan&& plan) {
  struct restore {  // the barrier comes back even if a primitive cannot be planned
    executor& x;
    bool barrier;
    ~restore() {
      script_options o = x.options();
      o.barrier = barrier;
      x.set_options(o);
    }
  } guard{x, x.options().barrier};
  script_options o = x.options();
  o.barrier = false;
  x.set_options(o);
  plan();
  x.drain();
}

}  // namespace detail

// RoboFactory's scripted solution from a structure: for each round of the schedule, the k-th
// primitives of its segments planned together and played to the end of the longest (agents
// that finish first hold), k = 0, 1, ...; every primitive is a barrier for all arms.
[[nodiscard]] inline std::vector<script_step> scripted_steps(const solution_structure& s) {
  std::vector<script_step> out;
  for (const std::vector<std::size_t>& round : s.schedule) {
    std::size_t longest = 0;
    for (std::size_t i : round) longest = std::max(longest, s.segments.at(i).steps.size());
    for (std::size_t k = 0; k < longest; ++k) {
      std::vector<script_step> parts;
      for (std::size_t i : round)
        if (k < s.segments[i].steps.size()) parts.push_back(s.segments[i].steps[k]);
      if (parts.size() == 1) {
        out.push_back(std::move(parts.front()));
        continue;
      }
      script_step joint;
      for (const script_step& p : parts) joint.name += (joint.name.empty() ? "" : " + ") + p.name;
      joint.run = [parts](executor& x) {
        detail::run_together(x, [&] {
          for (const script_step& p : parts) p.run(x);
        });
      };
      out.push_back(std::move(joint));
    }
  }
  return out;
}

// A formula for the task over its propositions and primitives: the paper's (named "paper") or
// a documented variant (another order of sub-goals, an added constraint), in ltldiff syntax.
struct task_variant {
  std::string name;
  std::string formula;
  std::string description;
};

struct task {
  std::string name;   // "pick_meat": the CLI's and data/specs/' name
  std::string title;  // "Pick Meat": the spec's task field
  std::size_t agents = 1;
  long max_steps = 500;
  std::string formula;                 // the paper's formula, as data/specs/<name>.json has it
  std::vector<task_variant> variants;  // beside the paper's (docs/demonstrations.md)
  std::string success_text;
  std::vector<proposition> propositions;
  // The scene, randomised from the engine (one-sided ranges, robofactory-tasks.md §0).
  std::function<scene(std::mt19937_64&)> make_scene;
  // RoboFactory's success check on the final state.
  std::function<bool(const world&)> success;
  // A fresh solution structure (its steps may share state with each other).
  std::function<solution_structure()> structure;
  std::string notes;  // what differs from RoboFactory's scene and why

  // The paper's formula first, then the variants.
  [[nodiscard]] std::vector<task_variant> formulas() const {
    std::vector<task_variant> all{{"paper", formula, "the paper's formula"}};
    all.insert(all.end(), variants.begin(), variants.end());
    return all;
  }
  [[nodiscard]] std::vector<std::string> proposition_names() const {
    std::vector<std::string> names;
    for (const proposition& p : propositions) names.push_back(p.name);
    return names;
  }
};

// RoboFactory's scripted solution: the structure's schedule, primitive by primitive.
[[nodiscard]] inline std::vector<script_step> scripted_solution(const task& t) {
  return scripted_steps(t.structure());
}

// Which primitives of the solution run: all, all but one, or all with two swapped (the tests'
// violating variants).
struct script_edit {
  long drop = -1;  // index of a step to leave out
  long swap = -1;  // index of a step to exchange with the next
};

struct episode {
  std::string task;
  std::uint64_t seed = 0;
  long steps = 0;
  bool planned = true;     // every primitive could be planned (IK) within the step limit
  std::string failure;     // why not, if not
  bool success = false;    // the task's check on the final state
  bool satisfied = false;  // the formula, X read as WX, on the recorded trace
  // One row per proposition, one column per state: the start and after every step.
  std::vector<std::vector<bool>> trace;
  std::vector<std::vector<double>> margins;
  long collision_steps = 0;             // steps after which some contact counted
  std::vector<std::string> collisions;  // each distinct pair, in order of first contact
  std::vector<std::vector<Eigen::Vector3d>> tcp_paths;  // per agent, per state
  std::vector<std::vector<double>> actions;             // per step, 8 per agent
};

// The formula as the project reads it for demonstrations and experiments: every X as WX
// (docs/tasks.md, "Reading the formulas").
template <class Atom>
[[nodiscard]] ltlf::formula task_formula(ltlf::basic_formula_store<Atom>& store, const task& t) {
  return ltlf::weak_next_reading(store, ltlf::parse(store, t.formula));
}

// Records an episode from the states of a run: propositions, collisions and TCPs at each.
class episode_recorder {
 public:
  explicit episode_recorder(const task& t) : task_(&t) {
    e_.task = t.name;
    e_.trace.resize(t.propositions.size());
    e_.margins.resize(t.propositions.size());
  }
  void record(const world& w, std::span<const double> action = {}) {
    const margin_context c(w);
    for (std::size_t k = 0; k < task_->propositions.size(); ++k) {
      const margin m = task_->propositions[k].evaluate(c);
      e_.trace[k].push_back(m.holds());
      e_.margins[k].push_back(m.value);
    }
    e_.tcp_paths.resize(w.arms());
    for (std::size_t i = 0; i < w.arms(); ++i) e_.tcp_paths[i].push_back(w.arm(i).tcp.translation);
    if (!action.empty()) e_.actions.emplace_back(action.begin(), action.end());
    const std::vector<collision_pair> hits = w.collisions();
    if (!hits.empty()) ++e_.collision_steps;
    for (const collision_pair& p : hits) {
      std::string name = w.describe(p);
      if (seen_.insert(name).second) e_.collisions.push_back(std::move(name));
    }
  }
  [[nodiscard]] episode& result() noexcept { return e_; }

 private:
  const task* task_;
  episode e_;
  std::set<std::string> seen_;
};

// The proposition trace of an episode as an ltlf::trace (one step per recorded state).
[[nodiscard]] inline ltlf::trace to_trace(const task& t, const episode& e) {
  const std::size_t length = e.trace.empty() ? 1 : e.trace.front().size();
  ltlf::trace tr(t.proposition_names(), length);
  for (std::size_t k = 0; k < e.trace.size(); ++k)
    for (std::size_t s = 0; s < e.trace[k].size(); ++s) tr.set(k, s, e.trace[k][s]);
  return tr;
}

// Runs the task's scripted solution on the scene of `seed` (edited as asked) and records it.
// A primitive that cannot be planned, or a run past the task's step cap, ends the episode with
// planned = false and the reason in `failure` (success and satisfied are then false).
[[nodiscard]] inline episode run_script(const task& t, std::uint64_t seed,
                                        const script_edit& edit = {}, script_options options = {}) {
  std::mt19937_64 engine(seed);
  world w(t.make_scene(engine));
  episode_recorder rec(t);
  rec.record(w);
  options.max_steps = t.max_steps;
  executor x(w, options, [&rec](const world& s, std::span<const double> a) { rec.record(s, a); });
  std::vector<script_step> steps = scripted_solution(t);
  if (edit.swap >= 0 && std::size_t(edit.swap) + 1 < steps.size())
    std::swap(steps[std::size_t(edit.swap)], steps[std::size_t(edit.swap) + 1]);
  if (edit.drop >= 0 && std::size_t(edit.drop) < steps.size())
    steps.erase(steps.begin() + edit.drop);
  episode& e = rec.result();
  e.seed = seed;
  try {
    for (script_step& s : steps) s.run(x);
  } catch (const plan_error& err) {
    e.planned = false;
    e.failure = err.what();
  } catch (const step_limit& err) {
    e.planned = false;
    e.failure = err.what();
  }
  e.steps = w.steps();
  if (e.planned) {
    e.success = t.success(w);
    ltlf::formula_store store;
    e.satisfied = ltlf::holds(store, task_formula(store, t), to_trace(t, e));
  }
  return std::move(e);
}

}  // namespace ltldiff::arm

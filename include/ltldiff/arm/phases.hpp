// ltldiff/arm/phases.hpp — a task's phases from its formula: the order (and concurrency) of the
// solution's segments that the formula's minimal DFA accepts, found by a breadth-first search
// over rounds of segments run together (docs/demonstrations.md, "Phases").
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "ltldiff/arm/task.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/dfa.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/parse.hpp"

namespace ltldiff::arm {

// No order of the segments satisfies the formula, or the structure is malformed (a literal
// naming no proposition, a segment naming no agent).
class phase_error : public error {
 public:
  using error::error;
  [[nodiscard]] static phase_error create(const std::string& message) {
    return phase_error("ltldiff::arm::phases: " + message);
  }
};

// A proposition set true (or false) by a milestone or required by a segment.
struct literal {
  std::size_t proposition = 0;
  bool value = true;
};

// One phase: segments that run together, started when the previous phase has ended; it ends
// when each of its segments has played its primitives and its last milestone holds (`guard`).
struct phase {
  std::vector<std::size_t> segments;
  std::vector<literal> guard;
  std::string name;  // the segments' names joined by " + "
};

struct phase_plan {
  std::vector<phase> phases;
  // The DFA states the abstract run can be in after each phase (index 0: before the first), for
  // docs and tests; every one of the last is accepting once the final letter is held.
  std::vector<std::vector<std::size_t>> dfa_states;
};

namespace detail {

[[nodiscard]] inline literal parse_literal(const task& t, const std::string& text,
                                           const std::string& where) {
  const bool negated = !text.empty() && text.front() == '!';
  const std::string name = negated ? text.substr(1) : text;
  for (std::size_t k = 0; k < t.propositions.size(); ++k)
    if (t.propositions[k].name == name) return {k, !negated};
  throw phase_error::create(t.name + ": " + where + " names '" + text +
                            "', which is not one of the task's propositions");
}

[[nodiscard]] inline std::uint64_t apply(std::uint64_t letter, const std::vector<literal>& ls) {
  for (const literal& l : ls)
    letter = l.value ? letter | (std::uint64_t{1} << l.proposition)
                     : letter & ~(std::uint64_t{1} << l.proposition);
  return letter;
}

[[nodiscard]] inline bool holds(std::uint64_t letter, const std::vector<literal>& ls) {
  for (const literal& l : ls)
    if (bool((letter >> l.proposition) & 1u) != l.value) return false;
  return true;
}

// A propositional formula's value on a letter (bit k: the task's proposition k).
[[nodiscard]] inline bool propositional_value(const ltlf::formula_store& store, ltlf::formula f,
                                              const std::vector<std::size_t>& column,
                                              std::uint64_t letter) {
  const auto v = [&](int i) { return propositional_value(store, f[i], column, letter); };
  switch (f.kind()) {
    case ltlf::op::true_:
      return true;
    case ltlf::op::false_:
      return false;
    case ltlf::op::atom:
      return (letter >> column.at(f.atom_index())) & 1u;
    case ltlf::op::not_:
      return !v(0);
    case ltlf::op::and_:
      return v(0) && v(1);
    case ltlf::op::or_:
      return v(0) || v(1);
    case ltlf::op::implies:
      return !v(0) || v(1);
    case ltlf::op::equiv:
      return v(0) == v(1);
    default:
      throw phase_error::create("a derived proposition is propositional (no temporal operator)");
  }
}

// The structure with its literals resolved, its derived propositions compiled, and each
// agent's segments in their order.
class resolved_structure {
 public:
  resolved_structure(const task& t, const solution_structure& s) : task_(&t), s_(&s) {
    if (t.propositions.size() > 64)
      throw phase_error::create(t.name + ": more than 64 propositions");
    if (s.segments.size() > 64) throw phase_error::create(t.name + ": more than 64 segments");
    chains_.resize(t.agents);
    for (std::size_t i = 0; i < s.segments.size(); ++i) {
      const segment& g = s.segments[i];
      const std::string where = "segment '" + g.name + "'";
      if (g.agents.empty()) throw phase_error::create(t.name + ": " + where + " names no agent");
      for (std::size_t a : g.agents) {
        if (a >= t.agents)
          throw phase_error::create(t.name + ": " + where + " names agent " + std::to_string(a) +
                                    " of " + std::to_string(t.agents));
        chains_[a].push_back(i);
      }
      std::vector<literal> req;
      for (const std::string& r : g.needs) req.push_back(parse_literal(t, r, where));
      needs_.push_back(std::move(req));
      std::vector<std::vector<literal>> ms;
      for (const auto& m : g.milestones) {
        std::vector<literal> one;
        for (const std::string& l : m) one.push_back(parse_literal(t, l, where));
        ms.push_back(std::move(one));
      }
      milestones_.push_back(std::move(ms));
    }
    for (const auto& [name, text] : s.derived) {
      const literal target = parse_literal(t, name, "a derived proposition");
      const ltlf::formula f = ltlf::parse(store_, text);
      std::vector<std::size_t> column(store_.atoms().size(), 0);
      for (std::size_t a = 0; a < store_.atoms().size(); ++a)
        column[a] = parse_literal(t, store_.atoms()[a], "derived " + name).proposition;
      derived_.push_back({target.proposition, f, std::move(column)});
    }
  }

  [[nodiscard]] const task& owner() const noexcept { return *task_; }
  [[nodiscard]] const solution_structure& structure() const noexcept { return *s_; }
  [[nodiscard]] std::size_t size() const noexcept { return s_->segments.size(); }
  [[nodiscard]] const std::vector<std::size_t>& chain(std::size_t agent) const {
    return chains_[agent];
  }
  [[nodiscard]] const std::vector<literal>& needs_of(std::size_t i) const { return needs_[i]; }
  [[nodiscard]] const std::vector<std::vector<literal>>& milestones_of(std::size_t i) const {
    return milestones_[i];
  }
  // The letter with a milestone's literals applied and the derived propositions recomputed.
  [[nodiscard]] std::uint64_t after(std::uint64_t letter, const std::vector<literal>& m) const {
    letter = apply(letter, m);
    for (const auto& d : derived_)
      letter = apply(letter, {{d.target, propositional_value(store_, d.f, d.column, letter)}});
    return letter;
  }

 private:
  struct derived {
    std::size_t target;
    ltlf::formula f;
    std::vector<std::size_t> column;  // store atom → proposition index
  };
  const task* task_;
  const solution_structure* s_;
  ltlf::formula_store store_;
  std::vector<std::vector<std::size_t>> chains_;
  std::vector<std::vector<literal>> needs_;
  std::vector<std::vector<std::vector<literal>>> milestones_;
  std::vector<derived> derived_;
};

// States from which an accepting state can be reached.
[[nodiscard]] inline std::vector<bool> live_states(const ltlf::dfa& d) {
  std::vector<bool> live(d.size());
  for (std::size_t s = 0; s < d.size(); ++s) live[s] = d.accepting(s);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t s = 0; s < d.size(); ++s)
      for (const auto& e : d.edges(s))
        if (live[e.target] && !live[s]) live[s] = changed = true;
  }
  return live;
}

// Every interleaving, ties allowed, of the segments' milestone lists: each a list of events,
// an event the milestones reached at one step.
using milestone_ref = std::pair<std::size_t, std::size_t>;  // (segment, milestone)
inline void interleavings(const std::vector<std::size_t>& counts, std::vector<std::size_t>& at,
                          const std::vector<std::size_t>& segments,
                          std::vector<std::vector<milestone_ref>>& prefix,
                          std::vector<std::vector<std::vector<milestone_ref>>>& out) {
  std::vector<std::size_t> open;
  for (std::size_t k = 0; k < counts.size(); ++k)
    if (at[k] < counts[k]) open.push_back(k);
  if (open.empty()) {
    out.push_back(prefix);
    return;
  }
  for (std::uint32_t mask = 1; mask < (1u << open.size()); ++mask) {
    std::vector<milestone_ref> event;
    for (std::size_t b = 0; b < open.size(); ++b)
      if (mask >> b & 1u) event.push_back({segments[open[b]], at[open[b]]++});
    prefix.push_back(event);
    interleavings(counts, at, segments, prefix, out);
    prefix.pop_back();
    for (std::size_t b = 0; b < open.size(); ++b)
      if (mask >> b & 1u) --at[open[b]];
  }
}

}  // namespace detail

// The phases of a solution under a formula's DFA (built over the task's propositions in order,
// so bit k of a letter is proposition k), starting from the letter of the start state. A round
// of segments is allowed when each is the next of every agent it moves, its `needs` hold,
// and every interleaving of their milestones — each letter held for any number of steps — stays
// out of the DFA's rejecting sink with one end letter; the plan has the fewest rounds, ties
// going to the larger round and then to the lower segment indices. Throws phase_error when no
// order of the segments ends accepting.
[[nodiscard]] inline phase_plan derive_phases(const task& t, const solution_structure& s,
                                              const ltlf::dfa& automaton,
                                              std::uint64_t start_letter) {
  if (automaton.atoms() != t.proposition_names())
    throw phase_error::create(t.name + ": the DFA must read the task's propositions in order");
  const detail::resolved_structure r(t, s);
  const std::vector<bool> live = detail::live_states(automaton);
  const std::size_t n = automaton.size();

  // Reading `letter` one or more times from each state of `from`: every state passed, or
  // nothing if one is outside the live set.
  const auto hold = [&](const std::vector<std::size_t>& from, std::uint64_t letter,
                        std::vector<std::size_t>& out) {
    std::set<std::size_t> seen;
    for (std::size_t q : from)
      for (std::size_t k = 0, x = q; k < n; ++k) {
        x = automaton.next(x, letter);
        if (!live[x]) return false;
        if (!seen.insert(x).second) break;
      }
    out.assign(seen.begin(), seen.end());
    return true;
  };

  struct node {
    std::vector<std::size_t> states;
    std::uint64_t letter;
    std::uint64_t done;
    std::size_t parent;
    std::vector<std::size_t> round;
  };
  std::vector<node> nodes;
  {
    node root{{}, start_letter, 0, SIZE_MAX, {}};
    if (!hold({0}, start_letter, root.states))
      throw phase_error::create(t.name + ": the start state already violates the formula");
    nodes.push_back(std::move(root));
  }
  std::set<std::tuple<std::vector<std::size_t>, std::uint64_t, std::uint64_t>> visited{
      {nodes[0].states, nodes[0].letter, 0}};
  const std::uint64_t all = r.size() == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << r.size()) - 1;

  const auto accepted = [&](const node& x) {
    if (x.done != all) return false;
    for (std::size_t q : x.states) {
      std::size_t y = q;
      for (std::size_t k = 0; k < n; ++k) y = automaton.next(y, x.letter);
      if (!automaton.accepting(y)) return false;
    }
    return true;
  };

  std::size_t goal = SIZE_MAX;
  for (std::size_t head = 0; head < nodes.size() && goal == SIZE_MAX; ++head) {
    if (accepted(nodes[head])) {
      goal = head;
      break;
    }
    const node here = nodes[head];
    // Segments that may start: next for each of their agents, needs met.
    std::vector<std::size_t> ready;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (here.done >> i & 1u) continue;
      bool next = true;
      for (std::size_t a : s.segments[i].agents)
        for (std::size_t j : r.chain(a)) {
          if (j == i) break;
          if (!(here.done >> j & 1u)) next = false;
        }
      if (next && detail::holds(here.letter, r.needs_of(i))) ready.push_back(i);
    }
    // Rounds: subsets of `ready` with disjoint agents, larger first, then by index.
    std::vector<std::vector<std::size_t>> rounds;
    for (std::uint32_t mask = 1; mask < (1u << ready.size()); ++mask) {
      std::vector<std::size_t> round;
      std::uint64_t agents = 0;
      bool disjoint = true;
      for (std::size_t b = 0; b < ready.size(); ++b)
        if (mask >> b & 1u) {
          round.push_back(ready[b]);
          for (std::size_t a : s.segments[ready[b]].agents) {
            if (agents >> a & 1u) disjoint = false;
            agents |= std::uint64_t{1} << a;
          }
        }
      if (disjoint) rounds.push_back(std::move(round));
    }
    std::stable_sort(rounds.begin(), rounds.end(),
                     [](const auto& a, const auto& b) { return a.size() > b.size(); });
    for (const std::vector<std::size_t>& round : rounds) {
      std::vector<std::size_t> counts, at(round.size(), 0);
      for (std::size_t i : round) counts.push_back(r.milestones_of(i).size());
      std::vector<std::vector<detail::milestone_ref>> prefix;
      std::vector<std::vector<std::vector<detail::milestone_ref>>> orders;
      detail::interleavings(counts, at, round, prefix, orders);
      std::set<std::size_t> states;
      std::uint64_t end_letter = 0;
      bool ok = true, first = true;
      for (const auto& order : orders) {
        std::vector<std::size_t> q = here.states;
        std::uint64_t letter = here.letter;
        for (const auto& event : order) {
          std::vector<literal> literals;
          for (const auto& [seg, m] : event) {
            const auto& ls = r.milestones_of(seg)[m];
            literals.insert(literals.end(), ls.begin(), ls.end());
          }
          letter = r.after(letter, literals);
          std::vector<std::size_t> next;
          if (!hold(q, letter, next)) {
            ok = false;
            break;
          }
          q = std::move(next);
        }
        if (!ok || (!first && letter != end_letter)) {
          ok = false;
          break;
        }
        first = false;
        end_letter = letter;
        states.insert(q.begin(), q.end());
      }
      if (!ok) continue;
      node next{{states.begin(), states.end()}, end_letter, here.done, head, round};
      for (std::size_t i : round) next.done |= std::uint64_t{1} << i;
      if (visited.emplace(next.states, next.letter, next.done).second)
        nodes.push_back(std::move(next));
    }
  }
  if (goal == SIZE_MAX)
    throw phase_error::create(t.name +
                              ": no order of the solution's segments satisfies the formula (every "
                              "order either enters the DFA's rejecting states or ends short of "
                              "acceptance)");
  phase_plan plan;
  std::vector<std::size_t> path;
  for (std::size_t k = goal; k != SIZE_MAX; k = nodes[k].parent) path.push_back(k);
  std::reverse(path.begin(), path.end());
  for (std::size_t k : path) {
    plan.dfa_states.push_back(nodes[k].states);
    if (nodes[k].parent == SIZE_MAX) continue;
    phase p;
    p.segments = nodes[k].round;
    for (std::size_t i : p.segments) {
      p.name += (p.name.empty() ? "" : " + ") + s.segments[i].name;
      if (!r.milestones_of(i).empty()) {
        const auto& last = r.milestones_of(i).back();
        p.guard.insert(p.guard.end(), last.begin(), last.end());
      }
    }
    plan.phases.push_back(std::move(p));
  }
  return plan;
}

}  // namespace ltldiff::arm

// ltldiff/ltlf/lint.hpp — specification checks decided on the minimal DFA: unsatisfiable,
// valid, why (a minimal conflicting set of conjuncts), whether reading X as WX repairs it,
// unused propositions, vacuous subformula occurrences; witnesses for the rest.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ltldiff/ltlf/dfa.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "ltldiff/ltlf/read_trace.hpp"
#include "ltldiff/ltlf/transform.hpp"

namespace ltldiff::ltlf {

struct lint_report {
  bool unsatisfiable = false;
  bool valid = false;
  std::optional<trace> witness;         // a shortest satisfying trace, if any
  std::optional<trace> counterexample;  // a shortest violating trace, if any
  std::vector<std::string> conflict;    // unsatisfiable: a minimal set of top-level conjuncts
  bool weak_next_repairs = false;       // unsatisfiable, but satisfiable with every X read as WX
  std::optional<trace> weak_next_witness;
  std::vector<std::string> unused_propositions;
  struct vacuity {
    std::string occurrence;  // the subformula, printed
    std::size_t index;       // its occurrence number, 1-based, in pre-order
    bool as_true;            // replacing it by true leaves the formula equivalent
    bool as_false;           // ... by false
  };
  std::vector<vacuity> vacuous;

  [[nodiscard]] bool usable() const noexcept { return !unsatisfiable && !valid; }

  // One finding per line.
  [[nodiscard]] std::string to_string() const {
    std::string s;
    if (unsatisfiable) {
      s += "unsatisfiable: no finite trace satisfies it (its minimal DFA accepts nothing)\n";
      if (!conflict.empty()) {
        s += "  conflicting conjuncts:";
        for (const auto& c : conflict) s += " [" + c + "]";
        s += '\n';
      }
      if (weak_next_repairs)
        s += "  reading X as WX makes it satisfiable, e.g. by " +
             ltlf::to_string(*weak_next_witness) + " (strong X is false at the last step)\n";
    } else if (valid) {
      s += "valid: every finite trace satisfies it (it constrains nothing)\n";
    } else {
      s += "satisfiable, e.g. by " + ltlf::to_string(*witness) + "\n";
      s += "not valid, e.g. violated by " + ltlf::to_string(*counterexample) + "\n";
    }
    for (const auto& p : unused_propositions) s += "unused proposition: " + p + "\n";
    for (const auto& v : vacuous)
      s += "vacuous: occurrence " + std::to_string(v.index) + " (" + v.occurrence +
           ") can be replaced by " +
           (v.as_true && v.as_false ? "true or false"
            : v.as_true             ? "true"
                                    : "false") +
           "\n";
    return s;
  }
};

namespace detail {

// f with the occurrence at pre-order position `target` replaced by `by` (one occurrence, not
// every occurrence of a shared node). Recursive: f is at most automaton_max_depth deep.
template <class Atom>
formula replace_occurrence(basic_formula_store<Atom>& store, formula f, std::size_t& position,
                           std::size_t target, formula by) {
  if (position > target) return f;  // replaced already: the rest stays (bounded work on DAGs)
  if (position++ == target) return by;
  if (f.arity() == 0) return f;
  const formula a = replace_occurrence(store, f[0], position, target, by);
  if (f.arity() == 1) return a == f[0] ? f : store.make(f.kind(), a);
  const formula b = replace_occurrence(store, f[1], position, target, by);
  return a == f[0] && b == f[1] ? f : store.make(f.kind(), a, b);
}

}  // namespace detail

// Checks f. `declared` lists the task's propositions (those f never mentions are reported);
// vacuity is checked for at most `max_occurrences` occurrences (pre-order).
template <class Atom>
[[nodiscard]] lint_report lint(basic_formula_store<Atom>& store, formula f,
                               const std::vector<std::string>& declared = {},
                               std::size_t max_occurrences = 400) {
  lint_report r;
  const std::vector<std::string> used = program(store, f).atoms();
  std::vector<std::string> atoms = used;
  for (const auto& d : declared)
    if (std::find(used.begin(), used.end(), d) == used.end()) r.unused_propositions.push_back(d);
  std::sort(atoms.begin(), atoms.end());
  detail::check_automaton_depth(f);        // before the alphabet's own check, as to_dfa orders them
  const alphabet sigma(std::move(atoms));  // shared, so that compare() applies
  const dfa d = to_dfa(store, f, sigma);
  r.witness = d.shortest(true);
  r.counterexample = d.shortest(false);
  r.unsatisfiable = !r.witness;
  r.valid = !r.counterexample;
  if (r.unsatisfiable) {
    // Deletion-based minimal unsatisfiable subset of the top-level conjuncts.
    std::vector<formula> kept = conjuncts(f);
    for (std::size_t i = 0; i < kept.size() && kept.size() > 1;) {
      std::vector<formula> without = kept;
      without.erase(without.begin() + static_cast<long>(i));
      if (to_dfa(store, make_and(store, std::span<const formula>(without)), sigma).empty())
        kept = std::move(without);
      else
        ++i;
    }
    for (formula c : kept) r.conflict.push_back(to_string(store, c));
    r.weak_next_witness = to_dfa(store, weak_next_reading(store, f), sigma).shortest(true);
    r.weak_next_repairs = r.weak_next_witness.has_value();
    return r;
  }
  if (r.valid) return r;
  // Vacuity: an occurrence whose replacement by true or false leaves f equivalent (only the
  // outermost such occurrence of a subtree is reported).
  // Occurrences in pre-order, with the end of each one's subtree, so that inside a vacuous
  // occurrence nothing more is reported.
  std::vector<formula> occurrences, stack{f};
  std::vector<std::size_t> parent_of{SIZE_MAX}, parents;
  while (!stack.empty() && occurrences.size() < max_occurrences) {
    const formula g = stack.back();
    stack.pop_back();
    parents.push_back(parent_of.back());
    parent_of.pop_back();
    occurrences.push_back(g);
    for (int i = g.arity(); i-- > 0;)
      stack.push_back(g[i]), parent_of.push_back(occurrences.size() - 1);
  }
  std::vector<std::size_t> end(occurrences.size());
  for (std::size_t k = occurrences.size(); k-- > 0;) {
    end[k] = std::max(end[k], k + 1);
    if (parents[k] != SIZE_MAX) end[parents[k]] = std::max(end[parents[k]], end[k]);
  }
  // f's own automaton is built once; each replacement is compared with it.
  const auto equivalent = [&](formula g) { return compare(d, to_dfa(store, g, sigma)).equivalent; };
  for (std::size_t k = 1; k < occurrences.size(); ++k) {
    const formula o = occurrences[k];
    if (o.is(op::true_) || o.is(op::false_)) continue;
    if (!r.vacuous.empty() && k < end[r.vacuous.back().index - 1]) continue;  // inside the last one
    lint_report::vacuity v{to_string(store, o), k + 1, false, false};
    for (bool value : {true, false}) {
      std::size_t position = 0;
      const formula g = detail::replace_occurrence(store, f, position, k, store.constant(value));
      (value ? v.as_true : v.as_false) = equivalent(g);
    }
    if (v.as_true || v.as_false) r.vacuous.push_back(v);
  }
  return r;
}

}  // namespace ltldiff::ltlf

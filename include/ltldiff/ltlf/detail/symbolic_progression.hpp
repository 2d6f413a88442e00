// ltldiff/ltlf/detail/symbolic_progression.hpp — one progression step over all letters at once,
// as a multi-terminal decision diagram whose leaves are outcomes (what the rest of the trace
// must satisfy, whether it may end here), and the progression automaton built from it.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/detail/budget.hpp"
#include "ltldiff/ltlf/detail/hash_table.hpp"
#include "ltldiff/ltlf/detail/mtbdd.hpp"
#include "ltldiff/ltlf/detail/progression.hpp"
#include "ltldiff/ltlf/detail/symbolic_dfa.hpp"
#include "ltldiff/ltlf/formula.hpp"

namespace ltldiff::ltlf::detail {

// step(f) is built bottom-up over f by the one-step unfoldings (F a = a | X F a, ...): a
// conjunction or disjunction of subformulas is the apply of their diagrams, combining outcomes
// at the leaves. Successors are kept in progression::reduced() form, so equivalent ones share a
// leaf as the diagram is built. Where the guarded-branch lists of progression::branches()
// pair every branch with every branch, this costs the size of the diagrams.
template <class Atom>
class symbolic_progression {
 public:
  struct outcome {
    formula next;
    bool last;
  };

  // `vars[i]` is the variable of the store's atom i (-1 if absent from the alphabet).
  symbolic_progression(basic_formula_store<Atom>& store, progression<Atom>& prog,
                       std::vector<int> vars, const budget& limits)
      : store_(store), prog_(prog), vars_(std::move(vars)), limits_(limits) {}

  // The step diagram of f (in NNF, as every formula progression produces).
  mtbdd::id step(formula f) {
    if (const std::uint32_t* hit = step_memo_.find(f.id())) return *hit;
    mtbdd::id r = 0;
    const auto self = [&](bool last) { return leaf(f, last); };
    switch (f.kind()) {
      case op::true_:
      case op::false_:
        r = leaf(f, f.is(op::true_));
        break;
      case op::atom:
        r = dd_.make(var_of(f), leaf(prog_.ff(), false), leaf(prog_.tt(), true));
        break;
      case op::not_:
        r = dd_.make(var_of(f[0]), leaf(prog_.tt(), true), leaf(prog_.ff(), false));
        break;
      case op::and_:
        r = apply(true, step(f[0]), step(f[1]));
        break;
      case op::or_:
        r = apply(false, step(f[0]), step(f[1]));
        break;
      case op::next:
        r = leaf(f[0], false);
        break;
      case op::weak_next:
        r = leaf(f[0], true);
        break;
      case op::eventually:
        r = apply(false, step(f[0]), self(false));
        break;
      case op::always:
        r = apply(true, step(f[0]), self(true));
        break;
      case op::until:
      case op::weak_until:
        r = apply(false, step(f[1]), apply(true, step(f[0]), self(f.is(op::weak_until))));
        break;
      case op::release:
        r = apply(true, step(f[1]), apply(false, step(f[0]), self(true)));
        break;
      case op::implies:
      case op::equiv:
        throw error::create("ltlf: progression needs negation normal form");
    }
    step_memo_.insert(f.id(), r);
    return r;
  }

  [[nodiscard]] const outcome& at(mtbdd::id leaf) const { return outcomes_[mtbdd::value(leaf)]; }
  [[nodiscard]] const mtbdd& diagrams() const noexcept { return dd_; }
  [[nodiscard]] progression<Atom>& base() noexcept { return prog_; }

 private:
  [[nodiscard]] std::uint32_t var_of(formula atom) const {
    const int v = vars_.at(atom.atom_index());
    if (v < 0)
      throw error::create("ltlf: atom '" + store_.atom_name(atom) + "' is not in the alphabet");
    return static_cast<std::uint32_t>(v);
  }

  // The leaf of outcome (next, last), next put in reduced form.
  mtbdd::id leaf(formula next, bool last) {
    next = prog_.reduced(next);
    const auto [at, fresh] = outcome_index_.insert(std::uint64_t{next.id()} << 1 | last,
                                                   static_cast<std::uint32_t>(outcomes_.size()));
    if (fresh) outcomes_.push_back({next, last});
    return mtbdd::leaf(at);
  }

  // The conjunction (disjunction) of two step diagrams, outcome by outcome.
  mtbdd::id apply(bool conj, mtbdd::id x, mtbdd::id y) {
    if (x > y) std::swap(x, y);  // both operations commute
    const std::uint64_t key = std::uint64_t{conj} << 56 | std::uint64_t{x} << 28 | y;
    if (const std::uint32_t* hit = apply_memo_.find(key)) return *hit;
    mtbdd::id r;
    if (mtbdd::is_leaf(x) && mtbdd::is_leaf(y)) {
      const outcome a = at(x), b = at(y);  // copies: leaf() may add outcomes
      r = conj ? leaf(prog_.conj({a.next, b.next}), a.last && b.last)
               : leaf(prog_.disj({a.next, b.next}), a.last || b.last);
    } else {
      const std::uint32_t v = std::min(dd_.var(x), dd_.var(y));
      const mtbdd::id lo = apply(conj, dd_.lo(x, v), dd_.lo(y, v));
      const mtbdd::id hi = apply(conj, dd_.hi(x, v), dd_.hi(y, v));
      r = dd_.make(v, lo, hi);
      limits_.nodes(dd_.size(), "decision-diagram nodes in progression steps");
    }
    apply_memo_.insert(key, r);
    return r;
  }

  basic_formula_store<Atom>& store_;
  progression<Atom>& prog_;
  std::vector<int> vars_;
  const budget& limits_;
  mtbdd dd_;
  std::vector<outcome> outcomes_;
  u64_map outcome_index_;  // (next, last) → outcome
  u64_map step_memo_;      // formula → its step diagram
  u64_map apply_memo_;     // (&/|, x, y) → diagram; leaves are memoised by outcome_index_
};

// The automaton of f (in NNF) by progression: a state is a reduced obligation and whether the
// trace may end here, its transitions the step diagram with outcomes replaced by states. Not
// minimal.
template <class Atom>
[[nodiscard]] symbolic_dfa progression_automaton(symbolic_progression<Atom>& steps, formula f,
                                                 const budget& limits) {
  symbolic_dfa a;
  u64_map index;  // (obligation, may end) → state
  std::vector<std::pair<formula, bool>> states;
  const auto state_of = [&](formula g, bool last) {
    const auto [at, fresh] =
        index.insert(std::uint64_t{g.id()} << 1 | last, static_cast<std::uint32_t>(states.size()));
    if (fresh) {
      states.emplace_back(g, last);
      limits.states(states.size(), "an operand's automaton before minimising");
    }
    return at;
  };
  u64_map memo;  // step diagram node → node of a (the outcome → state map is fixed)
  const mtbdd& steps_dd = steps.diagrams();
  const auto remap = [&](const auto& self, mtbdd::id x) -> mtbdd::id {
    if (mtbdd::is_leaf(x)) {
      const auto& o = steps.at(x);
      return mtbdd::leaf(state_of(o.next, o.last));
    }
    if (const std::uint32_t* hit = memo.find(x)) return *hit;
    const mtbdd::id lo = self(self, steps_dd.lo(x)), hi = self(self, steps_dd.hi(x));
    const mtbdd::id r = a.dd.make(steps_dd.var(x), lo, hi);
    memo.insert(x, r);
    return r;
  };
  (void)state_of(steps.base().reduced(f), false);
  for (std::size_t s = 0; s < states.size(); ++s) {
    const mtbdd::id d = steps.step(states[s].first);
    a.delta.push_back(remap(remap, d));
    a.accepting.push_back(states[s].second);
    limits.nodes(a.dd.size() + steps_dd.size(),
                 "decision-diagram nodes in an operand's automaton before minimising");
  }
  return a;
}

}  // namespace ltldiff::ltlf::detail

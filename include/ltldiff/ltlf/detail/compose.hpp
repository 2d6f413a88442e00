// ltldiff/ltlf/detail/compose.hpp — to_dfa's construction: the formula's Boolean skeleton is
// built compositionally (a minimal automaton per operand, products minimised as they go), and
// each temporal operand by progression and signature refinement. Method and figures:
// docs/dfa.md.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "ltldiff/ltlf/detail/budget.hpp"
#include "ltldiff/ltlf/detail/progression.hpp"
#include "ltldiff/ltlf/detail/suffix_automaton.hpp"
#include "ltldiff/ltlf/detail/symbolic_dfa.hpp"
#include "ltldiff/ltlf/detail/symbolic_progression.hpp"
#include "ltldiff/ltlf/formula.hpp"

namespace ltldiff::ltlf::detail {

// Builds the minimal symbolic automaton of a formula. The Boolean skeleton — & and | at the
// top, after pushing outward the temporal operators that distribute over them (G over &, F
// over |, X and WX over both, U and W over | on the right and & on the left, R dually) — is
// built bottom-up: each operand's minimal automaton, then pairwise products, each minimised at
// once (combine()). Operands without such structure are built by progression
// (symbolic_progression.hpp) and minimised.
template <class Atom>
class composer {
 public:
  composer(basic_formula_store<Atom>& store, const std::vector<std::string>& atoms,
           const budget& limits)
      : store_(store),
        vars_(alphabet_vars(store, atoms)),
        prog_(store, vars_),
        steps_(store, prog_, vars_, limits),
        limits_(limits) {}

  [[nodiscard]] symbolic_dfa build(formula f) { return automaton(prog_.nnf(f)); }

 private:
  // Distributing a G body into conjunctive normal form stops at this many clauses.
  static constexpr std::size_t max_clauses = 8;
  // G or F of a Boolean combination is first built by copies of its operand's automaton when
  // that has at most suffix_operand_states, within suffix_attempt_states (measured: an operand
  // of 135 states needed 38,503 sets, minimised to 181 states, where progression had not ended
  // after minutes; one of 3,349 states needed over 10^6 sets, progression 1,881 states).
  static constexpr std::size_t suffix_operand_states = 256;
  static constexpr std::size_t suffix_attempt_states = 200'000;

  symbolic_dfa automaton(formula f) {
    for (const op kind : {op::and_, op::or_}) {
      std::vector<formula> operands;
      split(f, kind, operands);
      if (operands.size() > 1) return combine(operands, kind == op::and_);
    }
    // G or F of an interleaving Boolean combination: neither construction dominates. Copies of the
    // operand's automaton (suffix_automaton.hpp) keep sets of its states where progression
    // keeps DNFs of obligations, far cheaper when the operand's automaton is small; the sets
    // of a large one outgrow any budget. So: copies first, within suffix_attempt_states, for an
    // operand automaton of at most suffix_operand_states; progression next; copies last,
    // within the budget.
    if ((f.is(op::always) || f.is(op::eventually)) && interleaving(f[0])) {
      const symbolic_dfa operand = automaton(f[0]);
      const bool always = f.is(op::always);
      if (operand.size() <= suffix_operand_states) {
        dfa_options attempt = limits_.options();
        attempt.max_states = std::min(attempt.max_states, suffix_attempt_states);
        try {
          return minimise(suffix_automaton(operand, always, limits_.with(attempt)));
        } catch (const budget_error&) {
        }
      }
      try {
        return minimise(progression_automaton(steps_, f, limits_));
      } catch (const budget_error&) {
      }
      return minimise(suffix_automaton(operand, always, limits_));
    }
    return minimise(progression_automaton(steps_, f, limits_));
  }

  // Is g a Boolean combination of at least two operands with unbounded temporal operators
  // (F G U R W)? Under G or F, such operands' pending instances multiply in progression's
  // obligations; one such operand, or only X chains beside propositions (G(a -> F b),
  // G(a -> (X b | X X b))), progression handles with about as many states as the result.
  bool interleaving(formula g) {
    for (const op kind : {op::and_, op::or_}) {
      std::vector<formula> operands;
      split(g, kind, operands);
      if (operands.size() < 2) continue;
      const auto unbounded = [](formula h) {
        for (formula x : subformulas(h))
          if (x.is(op::eventually) || x.is(op::always) || x.is(op::until) || x.is(op::release) ||
              x.is(op::weak_until))
            return true;
        return false;
      };
      return std::count_if(operands.begin(), operands.end(), unbounded) >= 2;
    }
    return false;
  }

  // Appends the operands of f read as a `kind` junction (& or |), f in NNF.
  void split(formula f, op kind, std::vector<formula>& out) {
    if (f.is(kind)) {
      split(f[0], kind, out);
      split(f[1], kind, out);
      return;
    }
    const bool conj = kind == op::and_;
    std::vector<formula> inner;
    const auto lift = [&](auto wrap) {
      if (inner.size() <= 1) return false;
      for (formula h : inner) out.push_back(wrap(h));
      return true;
    };
    const auto unary = [&](formula h) { return store_.make(f.kind(), h); };
    const auto left = [&](formula h) { return store_.make(f.kind(), h, f[1]); };
    const auto right = [&](formula h) { return store_.make(f.kind(), f[0], h); };
    switch (f.kind()) {
      case op::next:
      case op::weak_next:
        split(f[0], kind, inner);
        if (lift(unary)) return;
        break;
      case op::always:
      case op::eventually:
        if (conj == f.is(op::always)) {
          inner = normal_form(f[0], kind);
          if (lift(unary)) return;
        }
        break;
      case op::until:
      case op::weak_until:
        split(conj ? f[0] : f[1], kind, inner);
        if (lift([&](formula h) { return conj ? left(h) : right(h); })) return;
        break;
      case op::release:
        split(conj ? f[1] : f[0], kind, inner);
        if (lift([&](formula h) { return conj ? right(h) : left(h); })) return;
        break;
      default:
        break;
    }
    out.push_back(f);
  }

  // The operands of g as a `kind` junction, distributing the dual connective while the count
  // stays within max_clauses: G(a | (b & c)) becomes G(a | b) & G(a | c).
  std::vector<formula> normal_form(formula g, op kind) {
    const op dual = kind == op::and_ ? op::or_ : op::and_;
    std::vector<formula> parts, out;
    split(g, kind, parts);
    for (formula p : parts) {
      if (p.is(dual)) {
        const std::vector<formula> x = normal_form(p[0], kind), y = normal_form(p[1], kind);
        if (x.size() * y.size() > 1 && out.size() + x.size() * y.size() <= max_clauses) {
          for (formula a : x)
            for (formula b : y) out.push_back(store_.make(dual, a, b));
          continue;
        }
      }
      out.push_back(p);
    }
    return out;
  }

  [[nodiscard]] std::uint64_t atom_mask(formula f) const {
    std::uint64_t m = 0;
    for (formula g : subformulas(f))
      if (g.is(op::atom) && vars_[g.atom_index()] >= 0)
        m |= std::uint64_t{1} << vars_[g.atom_index()];
    return m;
  }

  // The product of the operands' automata (conjunction or disjunction).
  symbolic_dfa combine(const std::vector<formula>& operands, bool conj) {
    struct item {
      symbolic_dfa a;
      std::uint64_t atoms;
    };
    std::vector<item> items;
    for (formula p : operands) {
      symbolic_dfa a = automaton(p);
      if (conj ? accepts_nothing(a) : accepts_everything(a)) return a;  // decides the junction
      if (conj ? accepts_everything(a) : accepts_nothing(a)) continue;  // neutral
      items.push_back({std::move(a), atom_mask(p)});
    }
    if (items.empty()) return constant(conj);
    // Merge the pair with the smallest product bound among pairs that share a proposition (the
    // two smallest if none does), as a Huffman tree: each merge is minimised, and most merges
    // are of small automata, where combining one operand at a time into the growing result
    // would revisit the whole result once per operand.
    while (items.size() > 1) {
      std::size_t bi = 0, bj = 1;
      std::uint64_t best = UINT64_MAX;
      bool best_shares = false;
      for (std::size_t i = 0; i < items.size(); ++i)
        for (std::size_t j = i + 1; j < items.size(); ++j) {
          const bool shares = (items[i].atoms & items[j].atoms) != 0;
          const std::uint64_t bound = std::uint64_t{items[i].a.size()} * items[j].a.size();
          if ((shares && !best_shares) || (shares == best_shares && bound < best))
            bi = i, bj = j, best = bound, best_shares = shares;
        }
      symbolic_dfa merged = minimise(product(items[bi].a, items[bj].a, conj, limits_));
      if (conj ? accepts_nothing(merged) : accepts_everything(merged)) return merged;
      items[bi] = {std::move(merged), items[bi].atoms | items[bj].atoms};
      items.erase(items.begin() + static_cast<std::ptrdiff_t>(bj));
    }
    return std::move(items[0].a);
  }

  // The minimal automaton of true (every non-empty trace) or false.
  static symbolic_dfa constant(bool value) {
    symbolic_dfa a;
    if (value) {
      a.delta = {mtbdd::leaf(1), mtbdd::leaf(1)};
      a.accepting = {0, 1};
    } else {
      a.delta = {mtbdd::leaf(0)};
      a.accepting = {0};
    }
    return a;
  }

  basic_formula_store<Atom>& store_;
  std::vector<int> vars_;
  progression<Atom> prog_;
  symbolic_progression<Atom> steps_;
  const budget& limits_;
};

// to_dfa's construction over the alphabet `atoms` (which holds every atom of f): the minimal
// automaton, numbered canonically (renumbered()).
template <class Atom>
[[nodiscard]] symbolic_dfa build_dfa_compositional(basic_formula_store<Atom>& store, formula f,
                                                   const std::vector<std::string>& atoms,
                                                   const budget& limits) {
  composer<Atom> c(store, atoms, limits);
  return renumbered(c.build(f));
}

}  // namespace ltldiff::ltlf::detail

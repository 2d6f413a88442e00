// ltldiff/ltlf/transform.hpp — rebuilding formulas: bottom-up transforms over the DAG, copies
// between stores, flattening / building n-ary & and | chains, and the weak-next reading.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/formula.hpp"

namespace ltldiff::ltlf {

// The bottom-up fold every transform below is made of. fn(g, a, b) is called once per unique
// subformula g of f, children before parents, with a and b the results already computed for
// g's operands (null beyond g's arity); its result stands for g wherever g is an operand.
// Returns the result for f. Because fn sees the original node and the new operands, it can
// decide what to build without first building g over its new operands (no intermediate nodes).
// Iterative (subformulas() orders the DAG), so formulas of any depth are fine.
template <class Fn>
requires std::is_invocable_r_v<formula, Fn&, formula, formula, formula>
[[nodiscard]] formula transform_operands(formula f, Fn&& fn) {
  const std::vector<formula> nodes = subformulas(f);
  std::unordered_map<std::uint32_t, formula> done;  // node id → result
  done.reserve(nodes.size());
  for (formula g : nodes) {
    const formula a = g.arity() >= 1 ? done.find(g[0].id())->second : formula{};
    const formula b = g.arity() == 2 ? done.find(g[1].id())->second : formula{};
    done.emplace(g.id(), fn(g, a, b));
  }
  return done.find(f.id())->second;
}

// g over new operands (g itself when they are g's own): a for operand 0, b for operand 1.
template <class Atom>
[[nodiscard]] formula with_operands(basic_formula_store<Atom>& store, formula g, formula a,
                                    formula b = {}) {
  switch (g.arity()) {
    case 0:
      return g;
    case 1:
      return a == g[0] ? g : store.make(g.kind(), a);
    default:
      return a == g[0] && b == g[1] ? g : store.make(g.kind(), a, b);
  }
}

// f rebuilt bottom-up with fn applied to every unique subformula after its operands were
// transformed: fn(g') receives g' = g over its transformed operands and returns what replaces
// it (return g' to keep it). Each shared subformula is transformed once. With an fn that
// returns its argument, the result is f itself (the same node). Any depth.
template <class Atom, class Fn>
requires std::is_invocable_r_v<formula, Fn&, formula>
[[nodiscard]] formula transform(basic_formula_store<Atom>& store, formula f, Fn&& fn) {
  return transform_operands(
      f, [&](formula g, formula a, formula b) { return fn(with_operands(store, g, a, b)); });
}

// f built again in `to`: atom_fn(atom) maps each atom value of `from` to a formula of `to`
// (an atom, usually; it may throw to refuse one); constants and operators are copied. Atoms
// are mapped in ascending node id, i.e. in the order the source store created them.
template <class From, class To, class AtomFn>
requires std::is_invocable_r_v<formula, AtomFn&, const From&>
[[nodiscard]] formula copy(const basic_formula_store<From>& from, formula f,
                           basic_formula_store<To>& to, AtomFn&& atom_fn) {
  return transform_operands(f, [&](formula g, formula a, formula b) -> formula {
    switch (g.arity()) {
      case 0:
        if (g.is(op::atom)) return atom_fn(from.atom_of(g));
        return to.constant(g.is(op::true_));
      case 1:
        return to.make(g.kind(), a);
      default:
        return to.make(g.kind(), a, b);
    }
  });
}

// f built again in `to`, each atom becoming the atom of the same name (through both stores'
// atom_traits).
template <class From, class To>
[[nodiscard]] formula copy(const basic_formula_store<From>& from, formula f,
                           basic_formula_store<To>& to) {
  return copy(from, f, to, [&](const From& a) {
    return to.atom(atom_traits<To>::from_string(atom_traits<From>::to_string(a)));
  });
}

// Appends the operands of the `kind` chain at f (kind is op::and_ or op::or_), left to right:
// (a & b) & (c & d) gives a, b, c, d. A formula that is not a `kind` node is its own single
// operand. Shared subformulas count once per occurrence, as in the formula's text.
// Iterative; a left-nested chain, as the parser and junction() build them, needs no stack.
inline void flatten_into(op kind, formula f, std::vector<formula>& out) {
  const std::size_t first = out.size();
  // Right to left, then reversed: walking down the left spine emits each right operand that
  // is a leaf at once; only a right operand that is itself a chain defers the left side.
  std::vector<formula> deferred;
  for (formula g = f;;) {
    while (g.is(kind)) {
      if (!g[1].is(kind)) {
        out.push_back(g[1]);
        g = g[0];
      } else {
        deferred.push_back(g[0]);
        g = g[1];
      }
    }
    out.push_back(g);
    if (deferred.empty()) break;
    g = deferred.back();
    deferred.pop_back();
  }
  std::reverse(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

// The operands of the `kind` chain at f, left to right (see flatten_into).
[[nodiscard]] inline std::vector<formula> flatten(op kind, formula f) {
  std::vector<formula> out;
  flatten_into(kind, f, out);
  return out;
}

// The top-level conjuncts of f: a & (b & c) → a, b, c; f alone if it is not a conjunction.
[[nodiscard]] inline std::vector<formula> conjuncts(formula f) {
  return flatten(op::and_, f);
}
// The top-level disjuncts of f, likewise.
[[nodiscard]] inline std::vector<formula> disjuncts(formula f) {
  return flatten(op::or_, f);
}

// The `kind` chain of xs, left-nested ((x0 & x1) & x2 ...), with no simplification: true for an
// empty & (false for an empty |), x0 alone for one operand. The inverse of flatten() for
// operands that are not themselves `kind` nodes. Throws ltldiff::error unless kind is & or |.
template <class Atom>
[[nodiscard]] formula junction(basic_formula_store<Atom>& store, op kind,
                               std::span<const formula> xs) {
  if (kind != op::and_ && kind != op::or_)
    throw error::create("ltlf: junction() builds '&' or '|' chains, not '" +
                        std::string(symbol(kind)) + "'");
  if (xs.empty()) return store.constant(kind == op::and_);
  formula r = xs[0];
  for (std::size_t i = 1; i < xs.size(); ++i) r = store.make(kind, r, xs[i]);
  return r;
}
template <class Atom>
[[nodiscard]] formula make_and(basic_formula_store<Atom>& store, std::span<const formula> xs) {
  return junction(store, op::and_, xs);
}
template <class Atom>
[[nodiscard]] formula make_or(basic_formula_store<Atom>& store, std::span<const formula> xs) {
  return junction(store, op::or_, xs);
}

// f with every X (nested ones too) read as WX: the reading under which a condition that stays
// true to the end of a trace no longer demands a step after the last. Only new nodes are built.
template <class Atom>
[[nodiscard]] formula weak_next_reading(basic_formula_store<Atom>& store, formula f) {
  return transform_operands(f, [&](formula g, formula a, formula b) {
    return g.is(op::next) ? store.make(op::weak_next, a) : with_operands(store, g, a, b);
  });
}

}  // namespace ltldiff::ltlf

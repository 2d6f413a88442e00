// ltldiff/ltlf/rewrite.hpp — rewriting a formula into the paper's eight operators
// (F G X U & | -> !), used by the embedding. Rules: docs/embedding.md.
#pragma once

#include <string>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/transform.hpp"

namespace ltldiff::ltlf {

// The operators of the paper's embedding, in its one-hot order [F, G, X, U, &, |, ->, !].
inline constexpr op paper_operators[8] = {op::eventually, op::always, op::next,    op::until,
                                          op::and_,       op::or_,    op::implies, op::not_};

// Index of `o` in paper_operators, or -1.
[[nodiscard]] constexpr int paper_operator_index(op o) noexcept {
  for (int i = 0; i < 8; ++i)
    if (paper_operators[i] == o) return i;
  return -1;
}

// An equivalent formula that uses only atoms and the paper's eight operators:
//  1. constants are simplified away bottom-up (a & true = a, F false = false, true U b = F b,
//     false R b = G b, ...: the identities of docs/embedding.md);
//  2. a R b = !(!a U !b), a W b = (a U b) | G a, WX a = !X !a, a <-> b = (a -> b) & (b -> a),
//     where negating a negation removes it (!!x is never built);
//  3. a constant that survives (under X, or the whole formula) becomes p | !p (true) or
//     p & !p (false), p = `fallback_atom` — the task's first proposition. Throws
//     ltldiff::error if one is needed and none was given.
// Formulas already in the eight operators come back unchanged (the same node).
template <class Atom>
[[nodiscard]] formula to_paper_operators(basic_formula_store<Atom>& store, formula f,
                                         formula fallback_atom = {}) {
  const formula tt = store.constant(true), ff = store.constant(false);
  const auto neg = [&](formula x) {
    return x == tt ? ff : x == ff ? tt : x.is(op::not_) ? x[0] : store.make(op::not_, x);
  };
  // Each rule sees the operands already rewritten; only what it returns is built.
  const formula out = transform_operands(f, [&](formula g, formula a, formula b) {
    const bool at = a == tt, af = a == ff, bt = b == tt, bf = b == ff;
    formula r;
    switch (g.kind()) {
      case op::true_:
      case op::false_:
      case op::atom:
        r = g;
        break;
      case op::not_:
        r = at ? ff : af ? tt : store.make(op::not_, a);
        break;
      case op::and_:
        r = af || bf ? ff : at ? b : bt ? a : store.make(op::and_, a, b);
        break;
      case op::or_:
        r = at || bt ? tt : af ? b : bf ? a : store.make(op::or_, a, b);
        break;
      case op::implies:
        r = af || bt ? tt : at ? b : bf ? neg(a) : store.make(op::implies, a, b);
        break;
      case op::equiv:
        r = at   ? b
            : af ? neg(b)
            : bt ? a
            : bf ? neg(a)
                 : store.make(op::and_, store.make(op::implies, a, b),
                              store.make(op::implies, b, a));
        break;
      case op::next:
        r = af ? ff : store.make(op::next, a);
        break;  // X true: "not the last step"
      case op::weak_next:
        r = at ? tt : store.make(op::not_, store.make(op::next, neg(a)));  // WX a = !X !a
        break;
      case op::eventually:
        r = at || af ? a : store.make(op::eventually, a);
        break;
      case op::always:
        r = at || af ? a : store.make(op::always, a);
        break;
      case op::until:  // a U true = true, a U false = false, true U b = F b, false U b = b
        r = bt || bf ? b
            : at     ? store.make(op::eventually, b)
            : af     ? b
                     : store.make(op::until, a, b);
        break;
      case op::release:  // a R true = true, a R false = false, true R b = b, false R b = G b
        r = bt || bf ? b
            : at     ? b
            : af     ? store.make(op::always, b)
                     : neg(store.make(op::until, neg(a), neg(b)));
        break;
      case op::weak_until:  // a W true = true, a W false = G a, true W b = true, false W b = b
        r = bt   ? tt
            : bf ? (at || af ? a : store.make(op::always, a))
            : at ? tt
            : af ? b
                 : store.make(op::or_, store.make(op::until, a, b), store.make(op::always, a));
        break;
    }
    return r;
  });
  // Constants left only under X (or as the whole formula): spell them with a proposition.
  bool has_constant = false;
  for (formula g : subformulas(out)) has_constant |= g.is(op::true_) || g.is(op::false_);
  if (!has_constant) return out;
  if (!fallback_atom || !fallback_atom.is(op::atom))
    throw error::create(
        "ltlf: the formula keeps a constant after simplification and no proposition "
        "was given to spell it with");
  const formula p = fallback_atom;
  const formula spelled_tt = store.make(op::or_, p, store.make(op::not_, p));
  const formula spelled_ff = store.make(op::and_, p, store.make(op::not_, p));
  return transform(store, out, [&](formula g) {
    return g.is(op::true_) ? spelled_tt : g.is(op::false_) ? spelled_ff : g;
  });
}

}  // namespace ltldiff::ltlf

// ltldiff/ltlf/print.hpp — formulas back to text; parse(to_string(f)) == f for every formula.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ltldiff/ltlf/detail/lexer.hpp"
#include "ltldiff/ltlf/formula.hpp"

namespace ltldiff::ltlf {

struct print_options {
  // Parenthesise every compound operand instead of only where precedence requires it.
  bool full_parens = false;
};

// Canonical spelling: `!`, `X`, `WX`, `F`, `G`, `U`, `R`, `W`, `&`, `|`, `->`, `<->`; atoms that
// are not bare identifiers (or are named true/false) are double-quoted with \" and \\ escapes.
// Iterative: formulas of any depth print without recursion.

template <class Atom>
[[nodiscard]] std::string to_string(const basic_formula_store<Atom>& store, formula f,
                                    print_options options = {}) {
  std::string out;
  // A work item prints a formula, or (when `text` is set) emits literal text, with a space on
  // each side when `spaced` (binary operators).
  struct item {
    formula f;
    std::string_view text;
    bool spaced = false;
  };
  std::vector<item> work{{f, {}}};
  const auto needs_parens = [&](formula child, int min_precedence) {
    if (child.arity() == 0) return false;
    return options.full_parens || precedence(child.kind()) < min_precedence;
  };
  // Pushes in reverse: the stack pops "(", operand, ")".
  const auto push_operand = [&](formula child, int min_precedence) {
    if (needs_parens(child, min_precedence)) {
      work.push_back({{}, ")"});
      work.push_back({child, {}});
      work.push_back({{}, "("});
    } else {
      work.push_back({child, {}});
    }
  };
  while (!work.empty()) {
    const item it = work.back();
    work.pop_back();
    if (!it.f) {
      if (it.spaced) out += ' ';
      out += it.text;
      if (it.spaced) out += ' ';
      continue;
    }
    const formula g = it.f;
    const op k = g.kind();
    if (k == op::atom) {
      detail::append_atom(out, store.atom_name(g));
    } else if (g.arity() == 0) {
      out += symbol(k);
    } else if (g.arity() == 1) {
      out += symbol(k);
      // Letter operators need a space before a bare operand ("F a", "X F a"); "!" does not.
      if (k != op::not_ && !needs_parens(g[0], precedence(k))) out += ' ';
      push_operand(g[0], precedence(k));
    } else {
      const int p = precedence(k);
      const bool right = is_right_associative(k);
      push_operand(g[1], right ? p : p + 1);
      work.push_back({{}, symbol(k), true});
      push_operand(g[0], right ? p + 1 : p);
    }
  }
  return out;
}

}  // namespace ltldiff::ltlf

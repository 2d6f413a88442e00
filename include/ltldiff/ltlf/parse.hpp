// ltldiff/ltlf/parse.hpp — parse LTLf text into a formula store (grammar in docs/ltlf.md).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/detail/lexer.hpp"
#include "ltldiff/ltlf/formula.hpp"

namespace ltldiff::ltlf {

// Parses `text` into `store`. Throws ltldiff::parse_error with the byte offset and a caret
// line. The parser keeps its own stacks (operator-precedence, no recursion), so nesting depth
// is limited only by memory: 100,000 nested parentheses or unary operators parse fine.
template <class Atom>
[[nodiscard]] formula parse(basic_formula_store<Atom>& store, std::string_view text) {
  using detail::tok;
  const std::vector<detail::token> tokens = detail::tokenize(text);
  // Pending operators: unary and binary operators, and '(' markers (kind lparen).
  std::vector<const detail::token*> ops;
  std::vector<formula> operands;
  const auto fail = [&](const detail::token& t, std::string_view why) {
    throw parse_error::create(text, t.begin, why);
  };
  const auto describe = [&](const detail::token& t) -> std::string {
    if (t.kind == tok::end) return "end of input";
    // append, not operator+: GCC 12 -O3 reports a false -Wrestrict on "lit" + std::string.
    if (t.kind == tok::atom) return std::string("proposition '").append(t.name).append("'");
    return std::string("'").append(text.substr(t.begin, t.end - t.begin)).append("'");
  };
  const auto apply = [&](const detail::token& t) {
    if (t.kind == tok::unary) {
      operands.back() = store.make(t.oper, operands.back());
    } else {
      const formula rhs = operands.back();
      operands.pop_back();
      operands.back() = store.make(t.oper, operands.back(), rhs);
    }
  };
  // An operand just completed: the unary operators waiting in front of it bind tightest.
  const auto close_operand = [&] {
    while (!ops.empty() && ops.back()->kind == tok::unary) {
      apply(*ops.back());
      ops.pop_back();
    }
  };

  bool want_operand = true;
  for (const detail::token& t : tokens) {
    if (want_operand) {
      switch (t.kind) {
        case tok::unary:
          ops.push_back(&t);
          break;
        case tok::lparen:
          ops.push_back(&t);
          break;
        case tok::atom:
          operands.push_back(store.atom(atom_traits<Atom>::from_string(t.name)));
          close_operand();
          want_operand = false;
          break;
        case tok::constant:
          operands.push_back(store.constant(t.oper == op::true_));
          close_operand();
          want_operand = false;
          break;
        default:
          fail(t, "expected a formula, found " + describe(t));
      }
      continue;
    }
    switch (t.kind) {
      case tok::binary: {
        const int p = precedence(t.oper);
        while (!ops.empty() && ops.back()->kind == tok::binary) {
          const int q = precedence(ops.back()->oper);
          if (q < p || (q == p && is_right_associative(t.oper))) break;
          apply(*ops.back());
          ops.pop_back();
        }
        ops.push_back(&t);
        want_operand = true;
        break;
      }
      case tok::rparen:
        while (!ops.empty() && ops.back()->kind == tok::binary) {
          apply(*ops.back());
          ops.pop_back();
        }
        if (ops.empty()) fail(t, "unmatched ')'");
        ops.pop_back();  // the '('
        close_operand();
        break;
      case tok::end:
        while (!ops.empty() && ops.back()->kind == tok::binary) {
          apply(*ops.back());
          ops.pop_back();
        }
        if (!ops.empty())
          fail(t, "expected ')' to close the '(' at byte " + std::to_string(ops.back()->begin) +
                      ", found end of input");
        break;
      default:
        fail(t, "expected an operator or ')', found " + describe(t));
    }
  }
  return operands.back();
}

}  // namespace ltldiff::ltlf

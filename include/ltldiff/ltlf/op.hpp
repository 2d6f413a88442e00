// ltldiff/ltlf/op.hpp — the LTLf operators, their arity, spelling and precedence.
#pragma once

#include <cstdint>
#include <string_view>

namespace ltldiff::ltlf {

enum class op : std::uint8_t {
  true_,       // constant true
  false_,      // constant false
  atom,        // atomic proposition
  not_,        // !a
  next,        // X a: strong next, false at the last step
  weak_next,   // WX a: weak next, true at the last step
  eventually,  // F a
  always,      // G a
  until,       // a U b: strong until
  release,     // a R b
  weak_until,  // a W b
  and_,        // a & b
  or_,         // a | b
  implies,     // a -> b
  equiv,       // a <-> b
};

inline constexpr int op_count = 15;

[[nodiscard]] constexpr int arity(op o) noexcept {
  switch (o) {
    case op::true_: case op::false_: case op::atom: return 0;
    case op::not_: case op::next: case op::weak_next: case op::eventually: case op::always:
      return 1;
    default: return 2;
  }
}

[[nodiscard]] constexpr bool is_temporal(op o) noexcept {
  switch (o) {
    case op::next: case op::weak_next: case op::eventually: case op::always: case op::until:
    case op::release: case op::weak_until:
      return true;
    default: return false;
  }
}

// The canonical spelling the printer uses (the parser accepts more; see docs/ltlf.md).
[[nodiscard]] constexpr std::string_view symbol(op o) noexcept {
  constexpr std::string_view names[op_count] = {"true", "false", "", "!", "X", "WX", "F", "G",
                                                "U", "R", "W", "&", "|", "->", "<->"};
  return names[static_cast<int>(o)];
}

// Binding strength, loosest first; atoms and constants bind tightest.
[[nodiscard]] constexpr int precedence(op o) noexcept {
  switch (o) {
    case op::equiv: return 1;
    case op::implies: return 2;
    case op::or_: return 3;
    case op::and_: return 4;
    case op::until: case op::release: case op::weak_until: return 5;
    case op::not_: case op::next: case op::weak_next: case op::eventually: case op::always:
      return 6;
    default: return 7;
  }
}

// `->` and the binary temporal operators group to the right; `&`, `|`, `<->` to the left.
[[nodiscard]] constexpr bool is_right_associative(op o) noexcept {
  return o == op::implies || o == op::until || o == op::release || o == op::weak_until;
}

static_assert(arity(op::until) == 2 && arity(op::not_) == 1 && arity(op::atom) == 0);
static_assert(precedence(op::and_) > precedence(op::or_));
static_assert(symbol(op::equiv) == "<->");

}  // namespace ltldiff::ltlf

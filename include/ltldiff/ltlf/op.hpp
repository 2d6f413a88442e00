// ltldiff/ltlf/op.hpp — the LTLf operators and their table: arity, spelling, precedence,
// associativity, temporal or not.
#pragma once

#include <array>
#include <cstddef>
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

// Keep `equiv` last: the count, and so the table's size, follow from it.
inline constexpr int op_count = static_cast<int>(op::equiv) + 1;

// What the parser, the printer and the generic code need to know about one operator. Every
// query below reads this table, so a new operator is one enumerator and one row (and the
// switches over `op`, which have no default, then fail to compile under -Wswitch until each
// evaluator handles it).
struct op_info {
  op kind;
  int arity;
  std::string_view symbol;  // canonical spelling (the parser accepts more; see docs/ltlf.md)
  int precedence;           // binding strength, loosest (1) first; leaves bind tightest (7)
  bool right_associative;   // `->` and the binary temporal operators group to the right
  bool temporal;
};

// In enumerator order (checked below).
inline constexpr std::array<op_info, op_count> op_table{{
    {op::true_, 0, "true", 7, false, false},
    {op::false_, 0, "false", 7, false, false},
    {op::atom, 0, "", 7, false, false},
    {op::not_, 1, "!", 6, false, false},
    {op::next, 1, "X", 6, false, true},
    {op::weak_next, 1, "WX", 6, false, true},
    {op::eventually, 1, "F", 6, false, true},
    {op::always, 1, "G", 6, false, true},
    {op::until, 2, "U", 5, true, true},
    {op::release, 2, "R", 5, true, true},
    {op::weak_until, 2, "W", 5, true, true},
    {op::and_, 2, "&", 4, false, false},
    {op::or_, 2, "|", 3, false, false},
    {op::implies, 2, "->", 2, true, false},
    {op::equiv, 2, "<->", 1, false, false},
}};

[[nodiscard]] constexpr const op_info& info(op o) noexcept {
  return op_table[static_cast<std::size_t>(o)];
}

[[nodiscard]] constexpr int arity(op o) noexcept {
  return info(o).arity;
}
[[nodiscard]] constexpr bool is_temporal(op o) noexcept {
  return info(o).temporal;
}
// The canonical spelling the printer uses (the parser accepts more; see docs/ltlf.md).
[[nodiscard]] constexpr std::string_view symbol(op o) noexcept {
  return info(o).symbol;
}
// Binding strength, loosest first; atoms and constants bind tightest.
[[nodiscard]] constexpr int precedence(op o) noexcept {
  return info(o).precedence;
}
// `->` and the binary temporal operators group to the right; `&`, `|`, `<->` to the left.
[[nodiscard]] constexpr bool is_right_associative(op o) noexcept {
  return info(o).right_associative;
}

namespace detail {
[[nodiscard]] constexpr bool op_table_in_order() noexcept {
  for (std::size_t i = 0; i < op_table.size(); ++i)
    if (op_table[i].kind != static_cast<op>(i)) return false;
  return true;
}
}  // namespace detail
static_assert(detail::op_table_in_order(), "op_table rows must follow the enumerators");

static_assert(arity(op::until) == 2 && arity(op::not_) == 1 && arity(op::atom) == 0);
static_assert(precedence(op::and_) > precedence(op::or_));
static_assert(symbol(op::equiv) == "<->");

}  // namespace ltldiff::ltlf

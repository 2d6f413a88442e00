#include "ltldiff/ltlf/op.hpp"

#include <catch2/catch.hpp>

using namespace ltldiff::ltlf;

// The operator table is compile-time data; these are the facts the parser and printer use.
static_assert(arity(op::true_) == 0 && arity(op::atom) == 0);
static_assert(arity(op::weak_next) == 1 && arity(op::always) == 1);
static_assert(arity(op::weak_until) == 2 && arity(op::equiv) == 2);
static_assert(is_temporal(op::release) && !is_temporal(op::implies) && !is_temporal(op::not_));
static_assert(precedence(op::not_) > precedence(op::until));
static_assert(precedence(op::until) > precedence(op::and_));
static_assert(precedence(op::or_) > precedence(op::implies));
static_assert(precedence(op::implies) > precedence(op::equiv));
static_assert(is_right_associative(op::until) && is_right_associative(op::implies));
static_assert(!is_right_associative(op::and_) && !is_right_associative(op::equiv));

TEST_CASE("every operator has a distinct canonical symbol", "[ltlf][op]") {
  for (int i = 0; i < op_count; ++i)
    for (int j = i + 1; j < op_count; ++j)
      if (static_cast<op>(i) != op::atom && static_cast<op>(j) != op::atom)
        CHECK(symbol(static_cast<op>(i)) != symbol(static_cast<op>(j)));
  CHECK(symbol(op::weak_next) == "WX");
  CHECK(symbol(op::implies) == "->");
}

// The table itself: one row per operator, in enumerator order, and the queries read it.
static_assert(op_table.size() == static_cast<std::size_t>(op_count));
static_assert(info(op::weak_until).kind == op::weak_until && info(op::equiv).symbol == "<->");
static_assert(info(op::atom).arity == 0 && info(op::atom).precedence == 7);
static_assert(info(op::implies).right_associative && !info(op::implies).temporal);
static_assert([] {
  for (const op_info& row : op_table)
    if (arity(row.kind) != row.arity || symbol(row.kind) != row.symbol ||
        precedence(row.kind) != row.precedence ||
        is_right_associative(row.kind) != row.right_associative ||
        is_temporal(row.kind) != row.temporal)
      return false;
  return true;
}());
// Facts the printer's parenthesisation relies on: unary operators bind tighter than every binary
// one, leaves tightest; exactly the binary temporal operators and -> group to the right.
static_assert([] {
  for (const op_info& row : op_table) {
    if (row.arity == 0 && row.precedence != 7) return false;
    if (row.arity == 1 && row.precedence != 6) return false;
    if (row.arity == 2 && row.precedence > 5) return false;
    if (row.right_associative != (row.arity == 2 && (row.temporal || row.kind == op::implies)))
      return false;
    if (row.temporal && row.arity == 0) return false;
  }
  return true;
}());
static_assert(!is_temporal(op::true_) && !is_temporal(op::atom) && is_temporal(op::weak_next));

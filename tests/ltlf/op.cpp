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

#include "ltldiff/ltlf/print.hpp"

#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/parse.hpp"
#include "random_formula.hpp"

using namespace ltldiff::ltlf;

TEST_CASE("printing uses minimal parentheses and canonical spelling", "[ltlf][print]") {
  formula_store s;
  const auto canon = [&](std::string_view text) { return to_string(s, parse(s, text)); };
  CHECK(canon("G((!p3) -> ((!p3) U (p1)))") == "G(!p3 -> !p3 U p1)");
  CHECK(canon("G(p1 -> X(F(p2)))") == "G(p1 -> X F p2)");
  CHECK(canon("(a && b) || ~c") == "a & b | !c");
  CHECK(canon("a & (b & c)") == "a & (b & c)");
  CHECK(canon("(a U b) U c") == "(a U b) U c");
  CHECK(canon("a U (b U c)") == "a U b U c");
  CHECK(canon("(a -> b) -> c") == "(a -> b) -> c");
  CHECK(canon("!(a & b)") == "!(a & b)");
  CHECK(canon("N a <=> WX a") == "WX a <-> WX a");
  CHECK(canon("F \"meat grasped\" & \"true\"") == "F \"meat grasped\" & \"true\"");
  CHECK(canon("true U false") == "true U false");
  CHECK(canon("isUp U aUb") == "isUp U aUb");
  CHECK(to_string(s, s.atom("Up")) == "\"Up\"");
  CHECK(to_string(s, s.atom("2a")) == "\"2a\"");
}

TEST_CASE("full_parens parenthesises every compound operand", "[ltlf][print]") {
  formula_store s;
  const formula f = parse(s, "G(p1 -> X F p2) & a");
  CHECK(to_string(s, f, {.full_parens = true}) == "(G(p1 -> (X(F p2)))) & a");
}

TEST_CASE("parse(print(f)) == f for random formulas", "[ltlf][print][property]") {
  const std::uint64_t seed = GENERATE(1u, 2u, 3u);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  formula_store s;
  const std::vector<std::string> atoms{"a", "b2",   "_c",  "meat grasped", "x\"y\\z",   "true",
                                       "U", "isUp", "pUq", "Fp",           "two\nlines"};
  for (int i = 0; i < 500; ++i) {
    const formula f = ltldiff::support::random_formula(s, rng, 7, atoms);
    const std::string minimal = to_string(s, f);
    const std::string full = to_string(s, f, {.full_parens = true});
    INFO(minimal);
    CHECK(parse(s, minimal) == f);
    CHECK(parse(s, full) == f);
    CHECK(minimal.size() <= full.size());
  }
}

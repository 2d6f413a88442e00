#include "ltldiff/ltlf/rewrite.hpp"

#include <random>

#include <catch2/catch.hpp>

#include "data_dir.hpp"
#include "ltldiff/ltlf/evaluate.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "ltldiff/ltlf/read_trace.hpp"
#include "paper_formulas.hpp"
#include "random_formula.hpp"

using namespace ltldiff::ltlf;

namespace {
std::string rewritten(std::string_view text) {
  formula_store s;
  return to_string(s, to_paper_operators(s, parse(s, text), s.atom("p")));
}
}  // namespace

TEST_CASE("operators outside the paper's eight are rewritten by the documented rules",
          "[ltlf][rewrite]") {
  CHECK(rewritten("a R b") == "!(!a U !b)");
  CHECK(rewritten("a W b") == "a U b | G a");
  CHECK(rewritten("WX a") == "!X !a");
  CHECK(rewritten("a <-> b") == "(a -> b) & (b -> a)");
  CHECK(rewritten("!a R b") == "!(a U !b)");  // negating a negation removes it
  CHECK(rewritten("G(a -> X F b) & (a U !b)") == "G(a -> X F b) & a U !b");
}

TEST_CASE("constants are simplified away where they can be", "[ltlf][rewrite]") {
  CHECK(rewritten("a & true") == "a");
  CHECK(rewritten("false | a") == "a");
  CHECK(rewritten("a -> false") == "!a");
  CHECK(rewritten("true U b") == "F b");
  CHECK(rewritten("false R b") == "G b");
  CHECK(rewritten("a W false") == "G a");
  CHECK(rewritten("F(a & false) | b") == "b");
  CHECK(rewritten("WX false & a") == "!X(p | !p) & a");  // "the last step"
  CHECK(rewritten("X true") == "X(p | !p)");
  CHECK(rewritten("true") == "p | !p");
  CHECK(rewritten("G true U false") == "p & !p");
  formula_store s;
  CHECK_THROWS_WITH(to_paper_operators(s, parse(s, "X true")),
                    "ltlf: the formula keeps a constant after simplification and no proposition "
                    "was given to spell it with");
}

TEST_CASE("formulas in the paper's operators come back as the same node", "[ltlf][rewrite]") {
  formula_store s;
  for (const auto& t :
       ltldiff::support::read_paper_formulas(ltldiff::support::data_path("paper_formulas.txt"))) {
    const formula f = parse(s, t.formula);
    CHECK(to_paper_operators(s, f) == f);
  }
}

TEST_CASE("rewriting preserves the verdict on every step of random traces",
          "[ltlf][rewrite][property]") {
  const std::uint64_t seed = 42;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  const std::vector<std::string> props{"a", "b", "c"};
  formula_store s;
  for (int i = 0; i < 400; ++i) {
    const formula f = ltldiff::support::random_formula(s, rng, 6, props);
    const formula g = to_paper_operators(s, f, s.atom("a"));
    INFO(to_string(s, f) << "  ~>  " << to_string(s, g));
    for (formula x : subformulas(g)) CHECK((x.is(op::atom) || paper_operator_index(x.kind()) >= 0));
    evaluator ef(s, f), eg(s, g);
    for (std::size_t T : {1u, 2u, 5u, 64u, 65u}) {
      const trace tr = ltldiff::support::random_trace(rng, props, T, 0.5);
      REQUIRE(ef.holds_at_each_step(tr) == eg.holds_at_each_step(tr));
    }
  }
}

#include "ltldiff/ltlf/naive.hpp"

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/read_trace.hpp"

using namespace ltldiff::ltlf;

namespace {
// Verdicts at every step as a string of 0/1.
std::string verdicts(std::string_view formula_text, std::string_view trace_text) {
  formula_store s;
  const formula f = parse(s, formula_text);
  const trace tr = parse_trace_string(trace_text, {"a", "b"});
  std::string out;
  for (bool v : naive_holds_at_each_step(s, f, tr)) out += v ? '1' : '0';
  return out;
}
}  // namespace

// The semantics table of docs/ltlf.md, step by step, on hand-made traces.
TEST_CASE("naive evaluator follows the LTLf semantics table", "[ltlf][naive]") {
  CHECK(verdicts("a", "a;;a") == "101");
  CHECK(verdicts("X a", "a;;a") == "010");   // strong: false at the last step
  CHECK(verdicts("WX a", "a;;a") == "011");  // weak: true at the last step
  CHECK(verdicts("X a", "a") == "0");
  CHECK(verdicts("WX false", "a") == "1");
  CHECK(verdicts("F b", "a;b;a") == "110");
  CHECK(verdicts("G a", "a;a,b;b;a") == "0001");
  CHECK(verdicts("a U b", "a;a;b;a;") == "11100");
  CHECK(verdicts("a U b", "a;a;a") == "000");  // b never comes
  CHECK(verdicts("a W b", "a;a;a") == "111");  // ... which W allows
  CHECK(verdicts("a W b", "a;;a") == "001");
  CHECK(verdicts("a R b", "b;b;a,b;") == "1110");
  CHECK(verdicts("a R b", "b;b;b") == "111");  // b to the end releases nothing: fine
  CHECK(verdicts("a R b", "b;a;b") == "001");
  CHECK(verdicts("a -> b", "a;b;a,b;") == "0111");
  CHECK(verdicts("a <-> b", "a;b;a,b;") == "0011");
  CHECK(verdicts("!a | false", "a;") == "01");
  CHECK(verdicts("true & a", "a;") == "10");
}

TEST_CASE("naive evaluator names a proposition the trace lacks", "[ltlf][naive]") {
  formula_store s;
  const formula f = parse(s, "F zz");
  const trace tr = parse_trace_string("a;b");
  CHECK_THROWS_WITH(naive_holds(s, f, tr),
                    "formula proposition 'zz' is not among the trace's propositions [a, b]");
  CHECK_THROWS_AS(naive_holds(s, f, tr), ltldiff::proposition_error);
}

TEST_CASE("naive evaluator refuses formulas deeper than its recursion limit", "[ltlf][naive]") {
  formula_store s;
  formula f = s.atom("a");
  for (std::uint32_t i = 0; i < naive_max_depth; ++i) f = s.make(op::next, f);
  CHECK_THROWS_WITH(naive_holds(s, f, parse_trace_string("a")),
                    "naive evaluator: formula depth 2001 exceeds its limit of 2000");
}

#include "ltldiff/ltlf/program.hpp"

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/parse.hpp"

using namespace ltldiff::ltlf;

TEST_CASE("a program holds each unique subformula once, operands first", "[ltlf][program]") {
  formula_store s;
  const program p(s, parse(s, "G(!p3 -> (!p3 U p1)) & G(p1 -> X(F p2)) & G(p2 -> F p3)"));
  // p3 !p3 p1 U -> G | p2 F X -> G | F p3 -> G | & & : 16 unique nodes; p1, p2, p3, !p3 shared.
  CHECK(p.size() == 16);
  CHECK(p.code().back().kind == op::and_);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const instruction ins = p.code()[i];
    if (arity(ins.kind) >= 1) CHECK(ins.a < i);
    if (arity(ins.kind) == 2) CHECK(ins.b < i);
  }
  CHECK(p.atoms() == std::vector<std::string>{"p3", "p1", "p2"});
}

TEST_CASE("binding maps atoms to trace columns by name", "[ltlf][program]") {
  formula_store s;
  const program p(s, parse(s, "a U b"));
  CHECK(p.bind({"a", "b"}) == std::vector<std::size_t>{0, 1});
  CHECK(p.bind({"z", "b", "a"}) == std::vector<std::size_t>{2, 1});
  CHECK_THROWS_WITH(p.bind({"a"}),
                    "formula proposition 'b' is not among the trace's propositions [a]");
  try {
    (void)p.bind({"a", "c"});
  } catch (const ltldiff::proposition_error& e) {
    CHECK(e.proposition() == "b");
  }
}

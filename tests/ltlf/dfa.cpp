#include "ltldiff/ltlf/dfa.hpp"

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
const std::vector<std::string> dfa_props{"a", "b", "c"};
}

TEST_CASE("known minimal automata", "[ltlf][dfa]") {
  formula_store s;
  const auto size = [&](std::string_view f) { return to_dfa(s, parse(s, f)).size(); };
  // F a: waiting, seen (accepting sink).
  CHECK(size("F a") == 2);
  // X a: start, after one step (the next letter decides), accepted sink, rejected sink.
  CHECK(size("X a") == 4);
  // a U b over {a, b}: start/waiting, accepting sink, rejecting sink.
  CHECK(size("a U b") == 3);
  CHECK(size("G a") == 3);  // start, all a so far (accepting), broken (sink)
  const dfa d = to_dfa(s, parse(s, "F a"));
  CHECK_FALSE(d.accepting(0));
  CHECK(d.summary() ==
        "2 states (1 accepting), 3 edges over 1 propositions\n"
        "0 (initial): !a -> 0; a -> 1\n"
        "1 (accepting): true -> 1\n");
  CHECK(d.to_dot().find("s1 [shape=doublecircle") != std::string::npos);
}

TEST_CASE("the DFA accepts exactly the traces that satisfy the formula", "[ltlf][dfa][property]") {
  const std::uint64_t seed = 31;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  formula_store s;
  for (int i = 0; i < 400; ++i) {
    const formula f = ltldiff::support::random_formula(s, rng, 5, dfa_props);
    const dfa d = to_dfa(s, f, dfa_props);
    evaluator ev(s, f);
    INFO(to_string(s, f) << " (" << d.size() << " states)");
    for (std::size_t T : {1u, 2u, 3u, 4u, 7u, 20u}) {
      const trace tr = ltldiff::support::random_trace(rng, dfa_props, T, 0.5);
      REQUIRE(d.accepts(tr) == ev.holds(tr));
    }
    // Witnesses are real: a shortest accepted trace satisfies, a shortest rejected violates.
    if (auto w = d.shortest(true)) REQUIRE(ev.holds(*w));
    if (auto w = d.shortest(false)) REQUIRE_FALSE(ev.holds(*w));
  }
}

TEST_CASE("minimisation: equivalent formulas get automata of the same size", "[ltlf][dfa]") {
  formula_store s;
  CHECK(to_dfa(s, parse(s, "!(a U b)")).size() == to_dfa(s, parse(s, "!a R !b")).size());
  CHECK(to_dfa(s, parse(s, "F F F a")).size() == 2);
  CHECK(to_dfa(s, parse(s, "G(a | !a)")).size() == 2);  // start, accept everything
}

TEST_CASE("emptiness and validity", "[ltlf][dfa]") {
  formula_store s;
  CHECK(to_dfa(s, parse(s, "G a & F !a")).empty());
  CHECK(to_dfa(s, parse(s, "X false")).empty());
  CHECK(to_dfa(s, parse(s, "F a | G !a")).universal());
  CHECK(to_dfa(s, parse(s, "WX true")).universal());
  CHECK_FALSE(to_dfa(s, parse(s, "F a")).empty());
  CHECK_FALSE(to_dfa(s, parse(s, "F a")).universal());
  const formula f = parse(s, "a U (b & X c)");
  const auto w = to_dfa(s, f).shortest();
  REQUIRE(w);
  CHECK(w->length() == 2);  // b then c, with or without a
  CHECK(holds(s, f, *w));
}

TEST_CASE("equivalence finds a shortest distinguishing trace", "[ltlf][dfa][equiv]") {
  formula_store s;
  CHECK(check_equivalence(s, parse(s, "a W b"), parse(s, "a U b | G a")).equivalent);
  CHECK(check_equivalence(s, parse(s, "!X a"), parse(s, "WX !a")).equivalent);
  CHECK(check_equivalence(s, parse(s, "G(a -> F b)"), parse(s, "G(!a | F b)")).equivalent);
  const equivalence e = check_equivalence(s, parse(s, "X a"), parse(s, "WX a"));
  REQUIRE_FALSE(e.equivalent);
  REQUIRE(e.witness);
  CHECK(e.witness->length() == 1);  // they differ exactly at the last step
  CHECK_FALSE(e.first_accepts);
  const equivalence f = check_equivalence(s, parse(s, "F a"), parse(s, "F b"));
  REQUIRE_FALSE(f.equivalent);
  CHECK(f.witness->length() == 1);
}

TEST_CASE("random pairs: the equivalence verdict matches the evaluator",
          "[ltlf][dfa][equiv][property]") {
  std::mt19937_64 rng(12);
  formula_store s;
  int different = 0;
  for (int i = 0; i < 300; ++i) {
    const formula f = ltldiff::support::random_formula(s, rng, 4, dfa_props);
    const formula g = ltldiff::support::random_formula(s, rng, 4, dfa_props);
    const equivalence e = check_equivalence(s, f, g);
    evaluator ef(s, f), eg(s, g);
    INFO(to_string(s, f) << "  vs  " << to_string(s, g));
    if (e.equivalent) {
      for (int k = 0; k < 20; ++k) {
        const trace tr = ltldiff::support::random_trace(rng, dfa_props, 1 + k % 6, 0.5);
        REQUIRE(ef.holds(tr) == eg.holds(tr));
      }
    } else {
      ++different;
      REQUIRE(e.witness);
      const trace w = parse_trace_string(to_string(*e.witness), dfa_props);
      REQUIRE(ef.holds(w) != eg.holds(w));
      REQUIRE(ef.holds(w) == e.first_accepts);
    }
  }
  CHECK(different > 100);
}

TEST_CASE("the paper's 11 formulas have small minimal automata", "[ltlf][dfa][paper]") {
  const auto tasks =
      ltldiff::support::read_paper_formulas(ltldiff::support::data_path("paper_formulas.txt"));
  for (const auto& t : tasks) {
    INFO(t.name);
    formula_store s;
    const dfa d = to_dfa(s, parse(s, t.formula));
    CHECK(d.size() <= 12);
    const bool unsat = t.name == "Two Robots Stack Cube" || t.name == "Three Robots Stack Cube" ||
                       t.name == "Take Photo";
    CHECK(d.empty() == unsat);  // the finding of docs/ltlf.md, now proved by emptiness
  }
}

TEST_CASE("automaton limits are errors", "[ltlf][dfa]") {
  formula_store s;
  formula f = s.atom("a");
  for (int i = 0; i < 1000; ++i) f = s.make(op::next, f);
  CHECK_THROWS_WITH(to_dfa(s, f),
                    "ltlf: formula depth 1001 exceeds the automaton construction's limit of 1000");
  CHECK_THROWS_WITH(to_dfa(s, parse(s, "a U b"), {"a"}),
                    "formula proposition 'b' is not among the alphabet's propositions [a]");
}

TEST_CASE("automata over one alphabet share its guards and can be compared",
          "[ltlf][dfa][alphabet]") {
  formula_store s;
  const alphabet sigma({"a", "b"});
  CHECK(sigma.atoms() == std::vector<std::string>{"a", "b"});
  const dfa f = to_dfa(s, parse(s, "F a"), sigma);
  const dfa g = to_dfa(s, parse(s, "!G !a"), sigma);
  CHECK(f.alphabet() == sigma);
  CHECK(f.atoms() == sigma.atoms());  // b is in the alphabet though F a never reads it
  CHECK(compare(f, g).equivalent);
  // Guards are the alphabet's: the same function is the same guard in both automata.
  for (const auto& e : f.edges(0)) {
    CHECK(f.guard_string(e.on) == sigma.to_string(e.on));
    CHECK(sigma.holds(e.on, sigma.example(e.on)));
  }
  CHECK(f.edges(0).size() == g.edges(0).size());
  for (std::size_t k = 0; k < f.edges(0).size(); ++k) CHECK(f.edges(0)[k].on == g.edges(0)[k].on);
  // A copy of the handle is the same alphabet; equal atom lists alone are not.
  const alphabet copy = sigma;
  CHECK(copy == sigma);
  const alphabet other({"a", "b"});
  CHECK_FALSE(other == sigma);
  CHECK_THROWS_WITH((void)compare(f, to_dfa(s, parse(s, "F a"), other)),
                    "ltlf: compare() needs automata built over one alphabet and guard manager");
  CHECK_THROWS_WITH((void)compare(f, to_dfa(s, parse(s, "F a"))),
                    "ltlf: compare() needs automata built over one alphabet and guard manager");
}

TEST_CASE("alphabet limits are errors", "[ltlf][dfa][alphabet]") {
  std::vector<std::string> many;
  for (int i = 0; i < 65; ++i) many.push_back(std::string("p").append(std::to_string(i)));
  CHECK_THROWS_WITH(alphabet(many), "ltlf: a DFA alphabet has at most 64 propositions");
  many.pop_back();
  CHECK(alphabet(many).size() == 64);
  formula_store s;
  CHECK_THROWS_WITH((void)to_dfa(s, parse(s, "a U b"), alphabet({"a"})),
                    "formula proposition 'b' is not among the alphabet's propositions [a]");
}

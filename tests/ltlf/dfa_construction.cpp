// The DFA construction (detail/compose.hpp) against the reference construction and known
// automata; its budget; its numbering of states.
#include <algorithm>
#include <random>

#include <catch2/catch.hpp>

#include "formula_families.hpp"
#include "ltldiff/ltlf/dfa.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "random_formula.hpp"

using namespace ltldiff::ltlf;
namespace su = ltldiff::support;

namespace {

// The first construction (whole-formula progression, Hopcroft over minterms) over sigma.
dfa reference_dfa(formula_store& s, formula f, const alphabet& sigma) {
  return detail::build_dfa_progression(s, f, sigma, program(s, f).atoms());
}

std::size_t states_of(const std::string& text) {
  formula_store s;
  return to_dfa(s, parse(s, text)).size();
}

// The numbering to_dfa promises, recomputed by brute force over the letters: breadth-first from
// state 0, each state's successors in the order of their first letters, letters compared as
// words over the atoms (atom 0 first, false before true). Returns, per state of d, its number.
std::vector<std::size_t> brute_force_numbering(const dfa& d) {
  const std::size_t k = d.atoms().size();
  std::vector<std::uint64_t> letters(std::size_t{1} << k);
  for (std::uint64_t l = 0; l < letters.size(); ++l) letters[l] = l;
  const auto word_less = [k](std::uint64_t x, std::uint64_t y) {
    for (std::size_t i = 0; i < k; ++i)
      if (((x >> i) & 1u) != ((y >> i) & 1u)) return ((x >> i) & 1u) == 0;
    return false;
  };
  std::sort(letters.begin(), letters.end(), word_less);
  std::vector<std::size_t> number(d.size(), SIZE_MAX), order{0};
  number[0] = 0;
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::uint64_t l : letters) {
      const std::size_t t = d.next(order[i], l);
      if (number[t] == SIZE_MAX) number[t] = order.size(), order.push_back(t);
    }
  return number;
}

}  // namespace

TEST_CASE("the construction agrees with the reference construction on random formulas",
          "[ltlf][dfa][construction][property]") {
  const std::uint64_t seed = 2027;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  const std::vector<std::string> props{"a", "b", "c", "d"};
  int nontrivial = 0;
  for (int i = 0; i < 400; ++i) {
    formula_store s;
    const formula f = su::random_formula(s, rng, i % 2 ? 6 : 5, props);
    INFO(to_string(s, f));
    const alphabet sigma(props);
    const dfa built = to_dfa(s, f, sigma);
    const dfa reference = reference_dfa(s, f, sigma);
    REQUIRE(built.size() == reference.size());
    REQUIRE(compare(built, reference).equivalent);
    // Complete: the guards leaving a state partition the letters, and next() (read off the
    // construction's diagrams) agrees with the edges written out from them.
    for (std::size_t q = 0; q < built.size(); ++q)
      for (std::uint64_t l = 0; l < 16; ++l) {
        int hits = 0;
        for (const auto& e : built.edges(q))
          if (sigma.holds(e.on, l)) {
            ++hits;
            REQUIRE(e.target == built.next(q, l));
          }
        REQUIRE(hits == 1);
      }
    std::size_t edges = 0;
    for (std::size_t q = 0; q < built.size(); ++q) edges += built.edges(q).size();
    REQUIRE(built.edge_count() == edges);
    nontrivial += built.size() > 3;
  }
  CHECK(nontrivial > 100);
}

TEST_CASE("states are numbered breadth-first, successors by their first letter",
          "[ltlf][dfa][construction]") {
  std::mt19937_64 rng(77);
  const std::vector<std::string> props{"a", "b", "c"};
  for (int i = 0; i < 200; ++i) {
    formula_store s;
    const formula f = su::random_formula(s, rng, 6, props);
    INFO(to_string(s, f));
    const dfa d = to_dfa(s, f, props);
    const std::vector<std::size_t> number = brute_force_numbering(d);
    for (std::size_t q = 0; q < d.size(); ++q) REQUIRE(number[q] == q);
    // Edges are listed by target.
    for (std::size_t q = 0; q < d.size(); ++q)
      REQUIRE(std::is_sorted(d.edges(q).begin(), d.edges(q).end(),
                             [](const auto& x, const auto& y) { return x.target < y.target; }));
  }
}

TEST_CASE("the automaton does not depend on what the alphabet built before",
          "[ltlf][dfa][construction]") {
  formula_store s;
  const formula f = parse(s, "G(a -> X(b U c)) & F(c & X !a)");
  const std::string fresh = to_dfa(s, f, alphabet({"a", "b", "c"})).summary();
  const alphabet shared({"a", "b", "c"});
  (void)to_dfa(s, parse(s, "F(a & X b) | G c"), shared);
  (void)to_dfa(s, parse(s, "(a R b) W !c"), shared);
  CHECK(to_dfa(s, f, shared).summary() == fresh);
}

TEST_CASE("known minimal automata of the formula families", "[ltlf][dfa][construction]") {
  for (int n = 2; n <= 12; ++n) {
    INFO("n = " << n);
    CHECK(states_of(su::sequence_family(n)) == static_cast<std::size_t>(n + 1));
    CHECK(states_of(su::ordered_visits_family(n)) == static_cast<std::size_t>(n + 2));
    CHECK(states_of(su::bounded_response_family(n)) == static_cast<std::size_t>(n + 3));
    CHECK(states_of(su::until_chain_family(n)) == static_cast<std::size_t>(n + 1));
    CHECK(states_of(su::last_step_disjunction_family(n)) == 2);
    CHECK(states_of(su::recurrence_family(n)) == 2);
  }
  for (int n = 1; n <= 7; ++n) {
    INFO("n = " << n);
    CHECK(states_of(su::response_family(n)) == (std::size_t{1} << n) + 1);
    CHECK(states_of(su::eventually_conjunction_family(n)) == std::size_t{1} << n);
    CHECK(states_of(su::counter_family(n)) == 3 * (std::size_t{1} << n));
    if (n >= 2) CHECK(states_of(su::left_until_chain_family(n)) == (std::size_t{1} << (n - 1)) + 1);
  }
}

TEST_CASE("the families' automata accept what the formulas say", "[ltlf][dfa][construction]") {
  formula_store s;
  // Sequence n = 3: p1, later p2, later p3.
  const dfa seq = to_dfa(s, parse(s, su::sequence_family(3)));
  REQUIRE(seq.atoms() == std::vector<std::string>{"p1", "p2", "p3"});
  CHECK(seq.accepts(seq.make_trace({0b001, 0, 0b010, 0b100})));
  CHECK_FALSE(seq.accepts(seq.make_trace({0b001, 0b010})));  // p3 still owed
  CHECK(seq.accepts(seq.make_trace({0})) == false);
  // Ordered visits n = 3: p2 before p1 is forbidden.
  const dfa ord = to_dfa(s, parse(s, su::ordered_visits_family(3)));
  CHECK(ord.accepts(ord.make_trace({0b001, 0b010, 0b100})));
  CHECK_FALSE(ord.accepts(ord.make_trace({0b010, 0b001, 0b010, 0b100})));
  // Response n = 2 over a1, a2, b1, b2: a1 is answered by a later b1.
  const dfa resp = to_dfa(s, parse(s, su::response_family(2)));
  REQUIRE(resp.atoms() == std::vector<std::string>{"a1", "a2", "b1", "b2"});
  CHECK(resp.accepts(resp.make_trace({0b0001, 0b0100})));
  CHECK_FALSE(resp.accepts(resp.make_trace({0b0001, 0b1000})));
}

TEST_CASE("many propositions cost no enumeration of letters", "[ltlf][dfa][construction]") {
  // 27 propositions: 2^27 letters, which the reference's minterms would enumerate.
  formula_store s;
  const dfa last = to_dfa(s, parse(s, su::last_step_disjunction_family(27)));
  const dfa chain = to_dfa(s, parse(s, su::until_chain_family(24)));
  const dfa seq = to_dfa(s, parse(s, su::sequence_family(22)));
  CHECK(last.atoms().size() == 27);
  CHECK(last.size() == 2);
  CHECK(chain.size() == 25);
  CHECK(seq.size() == 23);
  // The 2-state automaton: the last letter decides.
  std::vector<std::uint64_t> word{std::uint64_t{1} << 26, 0};
  CHECK_FALSE(last.accepts(last.make_trace(word)));
  word.push_back(std::uint64_t{1} << 13);
  CHECK(last.accepts(last.make_trace(word)));
}

TEST_CASE("constants, unused propositions and Boolean tops", "[ltlf][dfa][construction]") {
  const std::vector<std::string> props{"a", "b", "c"};
  for (const char* text :
       {"true", "false", "a", "!a", "a & !a", "a | !a", "X true", "WX false", "F a & G !a",
        "G(a & b) | F(c | a)", "X(a & b) & WX(c | !a)", "(a & b) U c", "a U (b | c)", "(a | b) R c",
        "a R (b & c)", "(a & b) W (c | a)", "G(a -> (F b & F c))", "F(a & (b | X c))"}) {
    formula_store s;
    INFO(text);
    const formula f = parse(s, text);
    const alphabet sigma(props);
    const dfa built = to_dfa(s, f, sigma), reference = reference_dfa(s, f, sigma);
    CHECK(built.size() == reference.size());
    CHECK(compare(built, reference).equivalent);
  }
  formula_store s;
  CHECK(to_dfa(s, parse(s, "true")).summary() ==
        "2 states (1 accepting), 2 edges over 0 propositions\n"
        "0 (initial): true -> 1\n"
        "1 (accepting): true -> 1\n");
  CHECK(to_dfa(s, parse(s, "false")).summary() ==
        "1 states (0 accepting), 1 edges over 0 propositions\n"
        "0 (initial): true -> 0\n");
}

TEST_CASE("a construction past its budget is a budget_error", "[ltlf][dfa][construction][budget]") {
  formula_store s;
  const formula f = parse(s, su::response_family(4));  // 17 states
  CHECK_THROWS_AS(to_dfa(s, f, {}, dfa_options{.max_states = 16}), budget_error);
  CHECK_THROWS_WITH(
      to_dfa(s, f, {}, dfa_options{.max_states = 16}),
      "ltlf: DFA construction exceeded max_states = 16 (17 states in a product of "
      "conjuncts) for 'G(a1 -> F b1) & G(a2 -> F b2) & G(a3 -> F b3) & G(a4 -> F...'");
  CHECK(to_dfa(s, f, {}, dfa_options{.max_states = 17}).size() == 17);
  try {
    (void)to_dfa(s, f, {}, dfa_options{.max_states = 16});
    FAIL("no budget_error");
  } catch (const ltldiff::error& e) {  // the base catches it too
    const auto* b = dynamic_cast<const budget_error*>(&e);
    REQUIRE(b);
    CHECK(b->limit_name() == "max_states");
    CHECK(b->limit() == 16);
    CHECK(b->reached() == 17);
  }
  // An operand's own automaton counts too, before minimising; so do diagram nodes.
  CHECK_THROWS_WITH(to_dfa(s, parse(s, "G(a -> X X X b)"), {}, dfa_options{.max_states = 5}),
                    "ltlf: DFA construction exceeded max_states = 5 (6 states in an operand's "
                    "automaton before minimising) for 'G(a -> X X X b)'");
  CHECK_THROWS_AS(to_dfa(s, parse(s, su::response_family(5)), {}, dfa_options{.max_nodes = 100}),
                  budget_error);
  CHECK_THROWS_WITH(
      to_dfa(s, parse(s, su::response_family(5)), {}, dfa_options{.max_nodes = 100}),
      Catch::Matchers::StartsWith("ltlf: DFA construction exceeded max_nodes = 100 ("));
  // The default budget refuses a 2^20-state automaton instead of exhausting memory.
  CHECK_THROWS_WITH(
      to_dfa(s, parse(s, su::eventually_conjunction_family(20))),
      Catch::Matchers::StartsWith("ltlf: DFA construction exceeded max_states = 1000000 ("));
}

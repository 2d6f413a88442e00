#include "ltldiff/ltlf/transform.hpp"

#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "random_formula.hpp"

using namespace ltldiff::ltlf;

namespace {

const std::vector<std::string> transform_props{"a", "b", "c"};

// The reference for the rewrite below, written independently as a plain recursion over the
// tree (fine at the depths of random formulas): X → WX, a -> b → !a | b, atom a → atom c.
formula reference_rewrite(formula_store& s, formula f) {
  switch (f.arity()) {
    case 0:
      return f.is(op::atom) && s.atom_of(f) == "a" ? s.atom("c") : f;
    case 1: {
      const formula x = reference_rewrite(s, f[0]);
      return s.make(f.is(op::next) ? op::weak_next : f.kind(), x);
    }
    default: {
      const formula x = reference_rewrite(s, f[0]), y = reference_rewrite(s, f[1]);
      if (f.is(op::implies)) return s.make(op::or_, s.make(op::not_, x), y);
      return s.make(f.kind(), x, y);
    }
  }
}

formula rewrite(formula_store& s, formula f) {
  return transform(s, f, [&](formula g) {
    if (g.is(op::next)) return s.make(op::weak_next, g[0]);
    if (g.is(op::implies)) return s.make(op::or_, s.make(op::not_, g[0]), g[1]);
    if (g.is(op::atom) && s.atom_of(g) == "a") return s.atom("c");
    return g;
  });
}

// n nested unary operators over one atom: depth n + 1.
formula tower(formula_store& s, op kind, int n) {
  formula f = s.atom("p");
  for (int i = 0; i < n; ++i) f = s.make(kind, f);
  return f;
}

}  // namespace

TEST_CASE("the identity transform returns the same node and builds nothing", "[ltlf][transform]") {
  const std::uint64_t seed = 7;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  formula_store s;
  for (int i = 0; i < 200; ++i) {
    const formula f = ltldiff::support::random_formula(s, rng, 6, transform_props);
    const std::size_t nodes = s.size();
    CHECK(transform(s, f, [](formula g) { return g; }) == f);
    CHECK(transform_operands(
              f, [&](formula g, formula a, formula b) { return with_operands(s, g, a, b); }) == f);
    CHECK(s.size() == nodes);
  }
}

TEST_CASE("a rewrite by transform agrees with a hand-written recursion on random formulas",
          "[ltlf][transform][property]") {
  const std::uint64_t seed = 11;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  formula_store s;
  for (int i = 0; i < 500; ++i) {
    const formula f = ltldiff::support::random_formula(s, rng, 6, transform_props);
    INFO(to_string(s, f));
    REQUIRE(rewrite(s, f) == reference_rewrite(s, f));  // hash-consing: the same node
  }
}

TEST_CASE("transform visits each shared subformula once", "[ltlf][transform]") {
  formula_store s;
  const formula f = parse(s, "(F a & G b) | X(F a & G b) | (F a & G b)");
  int calls = 0;
  (void)transform(s, f, [&](formula g) { return ++calls, g; });
  CHECK(static_cast<std::size_t>(calls) == subformulas(f).size());
  CHECK(calls == 8);  // a, b, F a, G b, the &, X, two |: each once
}

TEST_CASE("transform_operands sees the original node and builds only what fn builds",
          "[ltlf][transform]") {
  formula_store s;
  const formula f = parse(s, "X(a & X b)");
  const std::size_t nodes = s.size();
  const formula g = transform_operands(f, [&](formula h, formula a, formula b) {
    return h.is(op::next) ? s.make(op::weak_next, a) : with_operands(s, h, a, b);
  });
  CHECK(to_string(s, g) == "WX(a & WX b)");
  CHECK(s.size() == nodes + 3);  // WX b, a & WX b, WX(...): no X over the new operands
}

TEST_CASE("weak_next_reading turns every X into WX and nothing else", "[ltlf][transform]") {
  formula_store s;
  const formula f = parse(s, "G(p -> X F q) & X(a U X b) & WX c & F p");
  CHECK(to_string(s, weak_next_reading(s, f)) == "G(p -> WX F q) & WX(a U WX b) & WX c & F p");
  const formula none = parse(s, "G(p -> F q)");
  CHECK(weak_next_reading(s, none) == none);
}

TEST_CASE("copy between stores with renaming round-trips", "[ltlf][transform][copy]") {
  const std::uint64_t seed = 5;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  formula_store from;
  for (int i = 0; i < 200; ++i) {
    const formula f = ltldiff::support::random_formula(from, rng, 6, transform_props);
    formula_store to;
    const formula g = copy(
        from, f, to, [&](const std::string& a) { return to.atom(std::string("x_").append(a)); });
    for (const std::string& a : to.atoms()) CHECK(a.rfind("x_", 0) == 0);
    const formula back =
        copy(to, g, from, [&](const std::string& a) { return from.atom(a.substr(2)); });
    REQUIRE(back == f);
    // Without renaming, the text is the same in both stores.
    formula_store plain;
    CHECK(to_string(plain, copy(from, f, plain)) == to_string(from, f));
  }
}

TEST_CASE("copy may map an atom to any formula of the target store", "[ltlf][transform][copy]") {
  formula_store from, to;
  const formula f = parse(from, "G(a -> F b)");
  const formula g = copy(from, f, to, [&](const std::string& a) {
    return a == "a" ? parse(to, "x & y") : to.atom(a);
  });
  CHECK(to_string(to, g) == "G(x & y -> F b)");
  CHECK_THROWS_WITH((void)copy(from, f, to,
                               [&](const std::string& a) -> formula {
                                 throw ltldiff::error::create(std::string("unknown ").append(a));
                               }),
                    "unknown a");
}

TEST_CASE("conjuncts and disjuncts flatten nested chains left to right",
          "[ltlf][transform][junction]") {
  formula_store s;
  const auto names = [&](const std::vector<formula>& xs) {
    std::string out;
    for (formula x : xs) out += (out.empty() ? "" : ", ") + to_string(s, x);
    return out;
  };
  CHECK(names(conjuncts(parse(s, "(a & b) & (c & (d & e))"))) == "a, b, c, d, e");
  CHECK(names(conjuncts(parse(s, "a & (b | c) & X(d & e)"))) == "a, b | c, X(d & e)");
  CHECK(names(conjuncts(parse(s, "a | b"))) == "a | b");
  CHECK(names(disjuncts(parse(s, "a | (b | c & d) | e"))) == "a, b, c & d, e");
  CHECK(names(disjuncts(parse(s, "a"))) == "a");
  const formula x = parse(s, "F a");
  CHECK(conjuncts(s.make(op::and_, x, x)).size() == 2);  // per occurrence, as in the text
  CHECK(names(flatten(op::or_, parse(s, "(a | b) & c"))) == "(a | b) & c");
}

TEST_CASE("junction of no, one and many operands", "[ltlf][transform][junction]") {
  formula_store s;
  const std::vector<formula> none;
  CHECK(make_and(s, none) == s.constant(true));
  CHECK(make_or(s, none) == s.constant(false));
  const std::vector<formula> one{parse(s, "a U b")};
  CHECK(make_and(s, one) == one[0]);
  CHECK(make_or(s, one) == one[0]);
  const std::vector<formula> many{s.atom("a"), parse(s, "b | c"), parse(s, "G d")};
  CHECK(make_and(s, many) == parse(s, "a & (b | c) & G d"));  // left-nested, as parsed
  CHECK(make_or(s, many) == parse(s, "a | (b | c) | G d"));
  CHECK(conjuncts(make_and(s, many)) == many);
  CHECK(junction(s, op::and_, many) == make_and(s, many));
  CHECK_THROWS_WITH((void)junction(s, op::until, many),
                    "ltlf: junction() builds '&' or '|' chains, not 'U'");
}

TEST_CASE("100,000-deep formulas transform, copy and flatten without recursion",
          "[ltlf][transform][deep]") {
  constexpr int n = 100000;
  formula_store s;
  const formula f = tower(s, op::next, n);
  REQUIRE(f.depth() == n + 1);
  CHECK(transform(s, f, [](formula g) { return g; }) == f);
  const formula weak =
      transform(s, f, [&](formula g) { return g.is(op::next) ? s.make(op::weak_next, g[0]) : g; });
  CHECK(weak == tower(s, op::weak_next, n));
  formula_store other;
  const formula c = copy(s, f, other);
  CHECK(c.depth() == n + 1);
  CHECK(copy(other, c, s) == f);

  std::vector<formula> atoms;
  for (int i = 0; i < n; ++i) atoms.push_back(s.atom(std::string("p").append(std::to_string(i))));
  const formula left = make_and(s, atoms);  // ((p0 & p1) & p2) ...
  REQUIRE(left.depth() == n);
  CHECK(conjuncts(left) == atoms);
  formula right = atoms.back();  // p0 & (p1 & (p2 ...))
  for (int i = n - 1; i-- > 0;) right = s.make(op::and_, atoms[static_cast<std::size_t>(i)], right);
  CHECK(conjuncts(right) == atoms);
  CHECK(transform(s, right, [](formula g) { return g; }) == right);
}

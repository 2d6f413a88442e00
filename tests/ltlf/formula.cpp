#include "ltldiff/ltlf/formula.hpp"

#include <catch2/catch.hpp>

using namespace ltldiff::ltlf;

TEST_CASE("equal subformulas are one node", "[ltlf][formula]") {
  formula_store s;
  const formula a = s.atom("a"), b = s.atom("b");
  const formula u1 = s.make(op::until, a, b), u2 = s.make(op::until, s.atom("a"), s.atom("b"));
  CHECK(u1 == u2);
  CHECK(s.size() == 3);
  CHECK(s.make(op::until, b, a) != u1);
  CHECK(s.make(op::release, a, b) != u1);
  CHECK(s.constant(true) == s.constant(true));
  CHECK(s.constant(true) != s.constant(false));
}

TEST_CASE("nodes expose operator, operands, atoms and depth", "[ltlf][formula]") {
  formula_store s;
  const formula p = s.atom("meat grasped");
  const formula g = s.make(op::always, s.make(op::implies, p, s.make(op::next, p)));
  CHECK(g.is(op::always));
  CHECK(g.arity() == 1);
  CHECK(g[0].is(op::implies));
  CHECK(g[0][0] == p);
  CHECK(g[0][1][0] == p);
  CHECK(s.atom_name(p) == "meat grasped");
  CHECK(g.depth() == 4);
  CHECK(p.depth() == 1);
  CHECK(s.atoms() == std::vector<std::string>{"meat grasped"});
  CHECK(s.find_atom("meat grasped") == 0u);
  CHECK_FALSE(s.find_atom("nothing"));
}

TEST_CASE("children always have smaller ids than their parents", "[ltlf][formula]") {
  formula_store s;
  const formula a = s.atom("a");
  const formula f = s.make(op::and_, s.make(op::eventually, a), s.make(op::always, a));
  const std::vector<formula> subs = subformulas(f);
  REQUIRE(subs.size() == 4);  // a, F a, G a, F a & G a: `a` is shared
  CHECK(subs.back() == f);
  for (std::size_t i = 1; i < subs.size(); ++i) CHECK(subs[i - 1].id() < subs[i].id());
}

TEST_CASE("make rejects the wrong number of operands", "[ltlf][formula]") {
  formula_store s;
  const formula a = s.atom("a");
  CHECK_THROWS_WITH(s.make(op::until, a), "ltlf: operator 'U' takes 2 operand(s)");
  CHECK_THROWS_WITH(s.make(op::not_, a, a), "ltlf: operator '!' takes 1 operand(s)");
  CHECK_THROWS_WITH(s.make(op::atom, a), "ltlf: make() builds operators; use atom() or constant()");
  CHECK_THROWS_WITH(s.make(op::until, a, formula{}), "ltlf: operator 'U' takes 2 operand(s)");
}

TEST_CASE("a store moves without invalidating its formulas", "[ltlf][formula]") {
  formula_store s;
  const formula f = s.make(op::eventually, s.atom("a"));
  formula_store moved = std::move(s);
  CHECK(moved.make(op::eventually, moved.atom("a")) == f);
  CHECK(moved.atom_name(f[0]) == "a");
}

// A user atom type: robot joint indices, named "j0", "j1", ...
struct joint {
  int index;
  friend bool operator==(joint, joint) = default;
};
template <>
struct std::hash<joint> {
  std::size_t operator()(joint j) const noexcept { return std::hash<int>{}(j.index); }
};
template <>
struct ltldiff::ltlf::atom_traits<joint> {
  static std::string to_string(joint j) {
    std::string name = std::to_string(j.index);
    return name.insert(0, 1, 'j');
  }
  static joint from_string(std::string_view s) { return {std::stoi(std::string(s.substr(1)))}; }
};

TEST_CASE("the atom type is a template parameter", "[ltlf][formula]") {
  basic_formula_store<joint> s;
  const formula f = s.make(op::until, s.atom({1}), s.atom({2}));
  CHECK(s.atom_of(f[1]).index == 2);
  CHECK(s.atom_name(f[0]) == "j1");
  CHECK(s.atom({1}) == f[0]);
}

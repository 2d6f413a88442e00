#include "ltldiff/ltlf/embedding.hpp"

#include <numeric>

#include <catch2/catch.hpp>

#include "data_dir.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "paper_formulas.hpp"

using namespace ltldiff::ltlf;

namespace {
// The embedding, cut after its last non-zero entry, for readable known answers.
std::vector<double> head(std::string_view text, const std::vector<std::string>& props) {
  formula_store s;
  std::vector<double> z = embed<double>(s, parse(s, text), props);
  REQUIRE(z.size() == 128);
  while (!z.empty() && z.back() == 0) z.pop_back();
  return z;
}
using v = std::vector<double>;
}  // namespace

// Operator one-hot order: F G X U & | -> !  (indices 0..7).
TEST_CASE("known answers computed by hand", "[ltlf][embedding]") {
  // Eq. 4: a leaf is the one-hot over the propositions in declared order.
  CHECK(head("b", {"a", "b"}) == v{0, 1});
  // Eq. 5: F a = [onehot(F) ‖ h(a)].
  CHECK(head("F a", {"a", "b"}) == v{1, 0, 0, 0, 0, 0, 0, 0, 1});
  // a U !b: h(a) = [1 0] padded to the length of h(!b) = [0 0 0 0 0 0 0 1 | 0 1], then the mean.
  CHECK(head("a U !b", {"a", "b"}) ==
        v{0, 0, 0, 1, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0, 0, 0.5, 0, 0.5});
  // G(a -> b): [G ‖ [-> ‖ mean(a, b)]].
  CHECK(head("G(a -> b)", {"a", "b"}) ==
        v{0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0.5, 0.5});
  // A & chain is one node with three children.
  const double third = 1.0 / 3.0;
  CHECK(head("a & b & c", {"a", "b", "c"}) == v{0, 0, 0, 0, 1, 0, 0, 0, third, third, third});
  // The proposition order is the declared one, not the order of appearance.
  CHECK(head("X c", {"c", "b", "a"}) == v{0, 0, 1, 0, 0, 0, 0, 0, 1});
}

TEST_CASE("& and | chains embed the same however they are grouped", "[ltlf][embedding]") {
  formula_store s;
  const std::vector<std::string> props{"a", "b", "c", "d"};
  const auto z = [&](std::string_view t) { return embed<float>(s, parse(s, t), props); };
  CHECK(z("a & (b & c)") == z("(a & b) & c"));
  CHECK(z("(a | b) | (c | d)") == z("a | (b | (c | d))"));
  CHECK(z("a & (b & c)") != z("a & (b | c)"));
  // Different operators do not flatten into each other.
  CHECK(z("a & (b | c)") != z("a & b | c"));
}

TEST_CASE("a chain shared in the DAG embeds in time linear in its unique nodes",
          "[ltlf][embedding]") {
  // c_0 = F a, c_{k+1} = c_k & c_k: 2^60 flattened operands over 61 unique subformulas. Every
  // operand is F a, so the mean is its embedding: [one-hot(&) ‖ one-hot(F) ‖ 1 0].
  formula_store s;
  formula c = parse(s, "F a");
  for (int k = 0; k < 60; ++k) c = s.make(op::and_, c, c);
  std::vector<double> want(128, 0.0);
  want[4] = 1;   // &
  want[8] = 1;   // F
  want[16] = 1;  // a
  CHECK(embed<double>(s, c, {"a", "b"}) == want);
}

TEST_CASE("operators outside the eight embed as their rewriting", "[ltlf][embedding]") {
  formula_store s;
  const std::vector<std::string> props{"a", "b"};
  CHECK(embed<double>(s, parse(s, "a R b"), props) ==
        embed<double>(s, parse(s, "!(!a U !b)"), props));
  CHECK(embed<double>(s, parse(s, "a <-> b"), props) ==
        embed<double>(s, parse(s, "(a -> b) & (b -> a)"), props));
  CHECK(embed<double>(s, parse(s, "X true"), props) ==
        embed<double>(s, parse(s, "X(a | !a)"), props));
}

TEST_CASE("overflowing the dimension says how many entries the formula needs",
          "[ltlf][embedding]") {
  formula_store s;
  // 16 nested F over one proposition: 16 · 8 + 1 = 129 entries.
  formula f = s.atom("a");
  for (int i = 0; i < 16; ++i) f = s.make(op::eventually, f);
  CHECK(embedding_size(s, f, {"a"}) == 129);
  CHECK_THROWS_WITH(embed<float>(s, f, {"a"}),
                    "embedding: the formula needs 129 dimensions, more than the 128 available");
  try {
    (void)embed<float>(s, f, {"a"});
  } catch (const ltldiff::dimension_error& e) {
    CHECK(e.needed() == 129);
    CHECK(e.available() == 128);
  }
  CHECK(embed<float>(s, f, {"a"}, 129).size() == 129);
  CHECK(embed<float>(s, f[0], {"a"}).size() == 128);  // 121 entries fit
}

TEST_CASE("an atom outside the task's propositions is an error naming it", "[ltlf][embedding]") {
  formula_store s;
  CHECK_THROWS_WITH(embed<float>(s, parse(s, "F zz"), {"a", "b"}),
                    "formula proposition 'zz' is not among the task's propositions [a, b]");
  CHECK_THROWS_WITH(embed<float>(s, parse(s, "F a"), {"a", "a"}),
                    "trace: duplicate proposition 'a'");
}

TEST_CASE("the paper's 11 formulas embed with the expected layout", "[ltlf][embedding]") {
  const auto tasks =
      ltldiff::support::read_paper_formulas(ltldiff::support::data_path("paper_formulas.txt"));
  REQUIRE(tasks.size() == 11);
  for (const auto& t : tasks) {
    INFO(t.name);
    formula_store s;
    const formula f = parse(s, t.formula);
    const auto props = ltldiff::support::atom_names(t);
    const std::vector<float> z = embed<float>(s, f, props);
    const std::size_t used = embedding_size(s, f, props);
    REQUIRE(z.size() == 128);
    CHECK(used <= 128);
    CHECK(used % 8 == props.size());  // 8 per operator level plus the proposition one-hot
    // Zero padding after the used part, and something non-zero at its end.
    CHECK(
        std::all_of(z.begin() + static_cast<long>(used), z.end(), [](float x) { return x == 0; }));
    CHECK(std::any_of(z.begin() + static_cast<long>(used - props.size()),
                      z.begin() + static_cast<long>(used), [](float x) { return x != 0; }));
    // The root is the flattened & of G-conjuncts: one-hot & at 4, then the mean of the
    // children's one-hots is G (index 8 + 1) with weight 1.
    CHECK(z[4] == 1);
    CHECK(std::accumulate(z.begin(), z.begin() + 8, 0.0f) == 1);
    CHECK(z[9] == Approx(1));
    // Every entry is a mean of one-hot entries: within [0, 1]; each 8-block of operator
    // one-hots sums to at most 1.
    for (float x : z) CHECK((x >= 0 && x <= 1));
    for (std::size_t b = 0; b + 8 <= used - props.size(); b += 8)
      CHECK(std::accumulate(z.begin() + static_cast<long>(b), z.begin() + static_cast<long>(b + 8),
                            0.0f) <= Approx(1));
  }
  // Pick Meat by hand: & G -> U ! p: five operator levels and 3 propositions.
  formula_store s;
  CHECK(embedding_size(s, parse(s, tasks[0].formula), ltldiff::support::atom_names(tasks[0])) ==
        43);
}

TEST_CASE("float and double embeddings agree", "[ltlf][embedding]") {
  formula_store s;
  const formula f = parse(s, "G(a -> X(F(b & c))) & (a U (b | !c))");
  const auto zf = embed<float>(s, f, {"a", "b", "c"});
  const auto zd = embed<double>(s, f, {"a", "b", "c"});
  for (std::size_t i = 0; i < zd.size(); ++i) CHECK(zf[i] == Approx(zd[i]));
}

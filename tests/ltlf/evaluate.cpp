#include "ltldiff/ltlf/evaluate.hpp"

#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/naive.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "ltldiff/ltlf/read_trace.hpp"
#include "random_formula.hpp"

using namespace ltldiff::ltlf;
using ltldiff::support::random_formula;
using ltldiff::support::random_trace;

namespace {

// An independent oracle: the LTLf semantics by their definitions (quantifiers over positions),
// memoised per (node, step). O(|f| · T²): for short traces only.
class definitional {
 public:
  definitional(const formula_store& s, const trace& tr) : s_(s), tr_(tr) {}

  bool sat(formula f, std::size_t i) {
    auto& memo = memo_[f.id()];
    if (memo.empty()) memo.assign(tr_.length(), -1);
    if (memo[i] >= 0) return memo[i];
    const std::size_t T = tr_.length();
    bool v = false;
    switch (f.kind()) {
      case op::true_:
        v = true;
        break;
      case op::false_:
        v = false;
        break;
      case op::atom:
        v = tr_.get(*tr_.find(s_.atom_name(f)), i);
        break;
      case op::not_:
        v = !sat(f[0], i);
        break;
      case op::next:
        v = i + 1 < T && sat(f[0], i + 1);
        break;
      case op::weak_next:
        v = i + 1 >= T || sat(f[0], i + 1);
        break;
      case op::eventually:
        for (std::size_t k = i; k < T && !v; ++k) v = sat(f[0], k);
        break;
      case op::always:
        v = true;
        for (std::size_t k = i; k < T && v; ++k) v = sat(f[0], k);
        break;
      case op::until:
        v = until(f[0], f[1], i);
        break;
      case op::weak_until:
        v = until(f[0], f[1], i);
        if (!v) {  // or G a
          v = true;
          for (std::size_t k = i; k < T && v; ++k) v = sat(f[0], k);
        }
        break;
      case op::release:  // for all k ≥ i: b(k), or a(j) for some i ≤ j < k
        v = true;
        for (std::size_t k = i; k < T && v; ++k) {
          bool released = false;
          for (std::size_t j = i; j < k && !released; ++j) released = sat(f[0], j);
          v = released || sat(f[1], k);
          if (released) break;
        }
        break;
      case op::and_:
        v = sat(f[0], i) && sat(f[1], i);
        break;
      case op::or_:
        v = sat(f[0], i) || sat(f[1], i);
        break;
      case op::implies:
        v = !sat(f[0], i) || sat(f[1], i);
        break;
      case op::equiv:
        v = sat(f[0], i) == sat(f[1], i);
        break;
    }
    memo[i] = v;
    return v;
  }

 private:
  // Exists k ≥ i with b(k) and a(j) for all i ≤ j < k.
  bool until(formula a, formula b, std::size_t i) {
    for (std::size_t k = i; k < tr_.length(); ++k) {
      if (sat(b, k)) return true;
      if (!sat(a, k)) return false;
    }
    return false;
  }
  const formula_store& s_;
  const trace& tr_;
  std::unordered_map<std::uint32_t, std::vector<signed char>> memo_;
};

const std::vector<std::string> props{"a", "b", "c"};

}  // namespace

TEST_CASE("bit-parallel agrees with the naive and definitional oracles at every step",
          "[ltlf][evaluate][property]") {
  const std::size_t T = GENERATE(1u, 2u, 63u, 64u, 65u, 127u, 128u, 129u, 1000u);
  const std::uint64_t seed = 1000 + T;
  INFO("seed " << seed << ", T = " << T);
  std::mt19937_64 rng(seed);
  formula_store s;
  const int cases = T <= 129 ? 300 : 100;
  for (int i = 0; i < cases; ++i) {
    const formula f = random_formula(s, rng, 6, props);
    const double density = std::array{0.15, 0.5, 0.85}[i % 3];
    const trace tr = random_trace(rng, props, T, density);
    INFO("case " << i << ": " << to_string(s, f) << " on " << to_string(tr));
    const std::vector<bool> naive = naive_holds_at_each_step(s, f, tr);
    evaluator ev(s, f);
    REQUIRE(ev.holds_at_each_step(tr) == naive);
    REQUIRE(ev.holds(tr) == naive[0]);
    if (T <= 129) {
      definitional def(s, tr);
      for (std::size_t t = 0; t < T; ++t) REQUIRE(def.sat(f, t) == naive[t]);
    }
  }
}

TEST_CASE("batch verdicts equal single-trace verdicts, equal or mixed lengths",
          "[ltlf][evaluate][property]") {
  const bool mixed = GENERATE(false, true);
  const std::uint64_t seed = mixed ? 7 : 8;
  INFO("seed " << seed << (mixed ? ", mixed lengths" : ", equal lengths"));
  std::mt19937_64 rng(seed);
  formula_store s;
  for (int i = 0; i < 60; ++i) {
    const formula f = random_formula(s, rng, 6, props);
    std::vector<trace> traces;
    const std::size_t count = std::array{1u, 64u, 150u}[i % 3];
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t T = mixed ? std::array{1u, 2u, 63u, 64u, 65u, 300u}[k % 6] + k % 5 : 130;
      traces.push_back(random_trace(rng, props, T, std::array{0.15, 0.5, 0.85}[k % 3]));
    }
    INFO("case " << i << ": " << to_string(s, f));
    evaluator ev(s, f);
    const std::vector<bool> batch = ev.holds(trace_batch(traces));
    REQUIRE(batch.size() == traces.size());
    for (std::size_t k = 0; k < traces.size(); ++k) {
      INFO("trace " << k << " of length " << traces[k].length());
      REQUIRE(batch[k] == naive_holds(s, f, traces[k]));
    }
  }
}

TEST_CASE("an empty batch has no verdicts", "[ltlf][evaluate]") {
  formula_store s;
  evaluator ev(s, parse(s, "F a"));
  CHECK(ev.holds(trace_batch({"a"}, {})).empty());
}

TEST_CASE("the evaluator binds atoms by name, whatever the column order", "[ltlf][evaluate]") {
  formula_store s;
  evaluator ev(s, parse(s, "a U b"));
  CHECK(ev.holds(parse_trace_string("a;b", {"a", "b"})));
  CHECK(ev.holds(parse_trace_string("a;b", {"b", "a", "z"})));
  CHECK_FALSE(ev.holds(parse_trace_string("a;a", {"z", "b", "a"})));
  CHECK_THROWS_WITH(ev.holds(parse_trace_string("a;a")),
                    "formula proposition 'b' is not among the trace's propositions [a]");
  CHECK(ev.code().atoms() == std::vector<std::string>{"a", "b"});
}

TEST_CASE("deep formulas evaluate without recursion", "[ltlf][evaluate]") {
  formula_store s;
  formula f = s.atom("a");
  for (int i = 0; i < 100'000; ++i) f = s.make(i % 2 ? op::not_ : op::weak_next, f);
  // f = !WX !WX ... WX a. On a one-step trace WX anything is true, so f is false.
  CHECK(f.depth() == 100'001);
  CHECK_FALSE(holds(s, f, parse_trace_string("a")));
  CHECK(holds(s, s.make(op::not_, f), parse_trace_string("a")));
}

#include "ltldiff/ltlf/robustness.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/evaluate.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "ltldiff/ltlf/signals.hpp"
#include "paper_formulas.hpp"
#include "random_formula.hpp"

using namespace ltldiff::ltlf;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
const std::vector<std::string> props{"a", "b", "c"};

// Values at each step of `formula` on a row-major table over {a, b}.
std::vector<double> rob(std::string_view formula, const std::vector<double>& rows,
                        robustness_options<double> o = {}) {
  static const std::vector<std::string> ab{"a", "b"};
  formula_store s;
  robustness_evaluator<double> r(s, parse(s, formula));
  return r.values_at_each_step(signal_view<double>::row_major(rows.data(), rows.size() / 2, ab), o);
}

std::vector<double> random_values(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v(n);
  for (double& x : v) {
    x = u(rng);
    if (std::abs(x) < 1e-3) x = 0.5;  // keep signs clear of 0
  }
  return v;
}

}  // namespace

TEST_CASE("exact robustness follows the min/max recursions", "[ltlf][robustness]") {
  // Rows (a, b): t0 = (1, -2), t1 = (-3, 4), t2 = (0.5, -1).
  const std::vector<double> x{1, -2, -3, 4, 0.5, -1};
  CHECK(rob("a", x) == std::vector<double>{1, -3, 0.5});
  CHECK(rob("!a", x) == std::vector<double>{-1, 3, -0.5});
  CHECK(rob("a & b", x) == std::vector<double>{-2, -3, -1});
  CHECK(rob("a | b", x) == std::vector<double>{1, 4, 0.5});
  CHECK(rob("a -> b", x) == std::vector<double>{-1, 4, -0.5});
  CHECK(rob("X a", x) == std::vector<double>{-3, 0.5, -inf});  // strong: bottom at the end
  CHECK(rob("WX a", x) == std::vector<double>{-3, 0.5, inf});
  CHECK(rob("F b", x) == std::vector<double>{4, 4, -1});
  CHECK(rob("G a", x) == std::vector<double>{-3, -3, 0.5});
  // a U b: v(t) = max(b, min(a, v(t+1))), v(T) = bottom.
  CHECK(rob("a U b", x) == std::vector<double>{1, 4, -1});
  // a W b: v(T) = top, so v(2) = max(-1, 0.5).
  CHECK(rob("a W b", x) == std::vector<double>{1, 4, 0.5});
  // a R b: v(t) = min(b, max(a, v(t+1))), v(T) = top.
  CHECK(rob("a R b", x) == std::vector<double>{-2, -1, -1});
  CHECK(rob("true & a", x) == std::vector<double>{1, -3, 0.5});
  // A finite bottom replaces ±∞.
  CHECK(rob("X a", x, {.temperature = 0, .bottom = -10}) == std::vector<double>{-3, 0.5, -10});
  CHECK(rob("false | b", x, {.temperature = 0, .bottom = -10}) == std::vector<double>{-2, 4, -1});
}

TEST_CASE("layouts: row-major and column-major tables give the same values", "[ltlf][robustness]") {
  formula_store s;
  robustness_evaluator<double> r(s, parse(s, "G(a -> F b)"));
  const std::vector<std::string> ab{"a", "b"};
  const std::vector<double> rows{1, -2, -3, 4, 0.5, -1}, cols{1, -3, 0.5, -2, 4, -1};
  CHECK(r.value(signal_view<double>::row_major(rows.data(), 3, ab)) ==
        r.value(signal_view<double>::column_major(cols.data(), 3, ab)));
}

TEST_CASE("robustness is sound: its sign decides the Boolean verdict",
          "[ltlf][robustness][property]") {
  const std::uint64_t seed = 77;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  formula_store s;
  int decided = 0;
  for (int i = 0; i < 3000; ++i) {
    const formula f = ltldiff::support::random_formula(s, rng, 5, props);
    const std::size_t T = std::array{1u, 2u, 5u, 17u, 64u, 65u}[i % 6];
    const std::vector<double> v = random_values(rng, T * 3);
    trace tr(props, T);
    for (std::size_t t = 0; t < T; ++t)
      for (std::size_t p = 0; p < 3; ++p)
        if (v[t * 3 + p] > 0) tr.set(p, t);
    robustness_evaluator<double> r(s, f);
    const std::vector<double> rho =
        r.values_at_each_step(signal_view<double>::row_major(v.data(), T, props));
    const std::vector<bool> sat = holds_at_each_step(s, f, tr);
    INFO(to_string(s, f) << " on " << to_string(tr));
    for (std::size_t t = 0; t < T; ++t) {
      if (rho[t] > 0) REQUIRE(sat[t]);
      if (rho[t] < 0) REQUIRE_FALSE(sat[t]);
      decided += rho[t] != 0;
    }
  }
  CHECK(decided > 50000);  // zero robustness (undecided) stays rare
}

TEST_CASE("smooth robustness converges to the exact value as the temperature falls",
          "[ltlf][robustness][property]") {
  std::mt19937_64 rng(5);
  formula_store s;
  for (int i = 0; i < 200; ++i) {
    const formula f = ltldiff::support::random_formula(s, rng, 5, props);
    const std::size_t T = 1 + i % 40;
    const std::vector<double> v = random_values(rng, T * 3);
    const auto view = signal_view<double>::row_major(v.data(), T, props);
    robustness_evaluator<double> r(s, f);
    const double exact = r.value(view, {.temperature = 0, .bottom = -3});
    for (double tau : {1.0, 0.1, 0.01, 0.001, 1e-4}) {
      const double err = std::abs(r.value(view, {.temperature = tau, .bottom = -3}) - exact);
      INFO(to_string(s, f) << " T=" << T << " tau=" << tau);
      // Each soft max/min of two values is within tau·log 2 of the exact one and max/min are
      // 1-Lipschitz, so errors add along a dependency chain: at most two soft operators per
      // step for each of the ≤ 5 nested operators.
      CHECK(err <= tau * std::log(2.0) * 2 * 5 * (static_cast<double>(T) + 1) + 1e-12);
    }
    CHECK(std::abs(r.value(view, {.temperature = 1e-6, .bottom = -3}) - exact) < 1e-3);
  }
}

TEST_CASE("gradients match central finite differences", "[ltlf][robustness][gradient]") {
  const std::uint64_t seed = 9;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  formula_store s;
  const std::vector<std::string> names{"a", "b", "c", "unused"};
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    // No constants: their value is a constant, and formulas stay finite with a finite bottom.
    formula f = ltldiff::support::random_formula(s, rng, 5, props);
    bool has_constant = false;
    for (formula g : subformulas(f)) has_constant |= g.is(op::true_) || g.is(op::false_);
    if (has_constant) continue;
    const std::size_t T = 1 + i % 12;
    std::vector<double> v = random_values(rng, T * 4);
    const bool column_major = i % 2;
    const auto view = column_major ? signal_view<double>::column_major(v.data(), T, names)
                                   : signal_view<double>::row_major(v.data(), T, names);
    const robustness_options<double> o{.temperature = 0.3, .bottom = -2};
    robustness_evaluator<double> r(s, f);
    std::vector<double> grad(v.size(), 99.0);
    const double value = r.gradient(view, grad.data(), o);
    CHECK(value == Approx(r.value(view, o)));
    INFO(to_string(s, f) << " T=" << T << (column_major ? " column-major" : " row-major"));
    for (std::size_t k = 0; k < v.size(); ++k) {
      const double h = 1e-6, keep = v[k];
      v[k] = keep + h;
      const double up = r.value(view, o);
      v[k] = keep - h;
      const double down = r.value(view, o);
      v[k] = keep;
      REQUIRE(grad[k] == Approx((up - down) / (2 * h)).margin(1e-6).epsilon(1e-5));
    }
    ++checked;
  }
  CHECK(checked > 150);
}

TEST_CASE("exact gradients are subgradients that select one argument",
          "[ltlf][robustness][gradient]") {
  formula_store s;
  robustness_evaluator<double> r(s, parse(s, "F(a & b)"));
  const std::vector<std::string> ab{"a", "b"};
  const std::vector<double> rows{1, -2, 3, 2, 0.5, 1};  // a & b: -2, 2, 0.5 → max at t = 1 (b)
  std::vector<double> g(6);
  CHECK(r.gradient(signal_view<double>::row_major(rows.data(), 3, ab), g.data()) == 2);
  CHECK(g == std::vector<double>{0, 0, 0, 1, 0, 0});
}

TEST_CASE("bad signals are errors", "[ltlf][robustness]") {
  formula_store s;
  robustness_evaluator<double> r(s, parse(s, "F zz"));
  const std::vector<std::string> ab{"a", "b"};
  const std::vector<double> rows{1, 2};
  CHECK_THROWS_WITH(r.value(signal_view<double>::row_major(rows.data(), 1, ab)),
                    "formula proposition 'zz' is not among the trace's propositions [a, b]");
  CHECK_THROWS_WITH(r.value(signal_view<double>::row_major(rows.data(), 0, ab)),
                    "robustness: an empty signal has no value (need at least 1 step)");
}

TEST_CASE("signals CSV: names, numbers, errors with line and column", "[ltlf][robustness]") {
  const auto t = parse_signals_csv("a, \"b c\"\n0.5,-1e-3\n# note\n+2,inf\n");
  CHECK(t.propositions == std::vector<std::string>{"a", "b c"});
  CHECK(t.values == std::vector<double>{0.5, -1e-3, 2, inf});
  CHECK(t.steps() == 2);
  CHECK_THROWS_WITH(parse_signals_csv("a,b\n1,x\n", "s.csv"),
                    "s.csv:2:3: expected a number for 'b', found 'x'");
  CHECK_THROWS_WITH(parse_signals_csv("a,b\n1\n", "s.csv"),
                    "s.csv:2:2: expected 2 values, found 1");
  CHECK_THROWS_WITH(parse_signals_csv("a,b\n", "s.csv"),
                    "s.csv:2:1: no steps after the header (an empty signal has no value)");
  CHECK_THROWS_WITH(parse_signals_csv("a,b\nnan,1\n", "s.csv"),
                    "s.csv:2:1: expected a number for 'a', found 'nan'");
}

TEST_CASE("float robustness agrees with double", "[ltlf][robustness]") {
  formula_store s;
  const formula f = parse(s, "G(a -> F b) & (a U c)");
  std::mt19937_64 rng(3);
  const std::vector<double> v = random_values(rng, 30);
  const std::vector<float> vf(v.begin(), v.end());
  robustness_evaluator<double> rd(s, f);
  robustness_evaluator<float> rf(s, f);
  CHECK(rf.value(signal_view<float>::row_major(vf.data(), 10, props),
                 {.temperature = 0.1f, .bottom = -2}) ==
        Approx(rd.value(signal_view<double>::row_major(v.data(), 10, props),
                        {.temperature = 0.1, .bottom = -2}))
            .epsilon(1e-4));
}

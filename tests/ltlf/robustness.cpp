#include "ltldiff/ltlf/robustness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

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

// A number with one derivative, for the exact gradient of the reference below.
struct dual {
  long double v = 0, d = 0;
  dual() = default;
  dual(long double x, long double dx = 0) : v(x), d(dx) {}
};
dual operator-(dual x) {
  return {-x.v, -x.d};
}
dual operator+(dual x, dual y) {
  return {x.v + y.v, x.d + y.d};
}
dual operator-(dual x, dual y) {
  return {x.v - y.v, x.d - y.d};
}
dual operator*(long double c, dual x) {
  return {c * x.v, c * x.d};
}
dual operator/(dual x, long double c) {
  return {x.v / c, x.d / c};
}
dual exp(dual x) {
  return {std::exp(x.v), std::exp(x.v) * x.d};
}
dual log1p(dual x) {
  return {std::log1p(x.v), x.d / (1 + x.v)};
}
dual abs(dual x) {
  return x.v >= 0 ? x : -x;
}
long double value(long double x) {
  return x;
}
long double value(dual x) {
  return x.v;
}
using std::abs, std::exp, std::log1p;

// The smooth semantics by their recursive definition (docs/robustness.md), one operator at a
// time and one step at a time with std::exp and std::log1p, in long double: the reference for
// the vectorised passes. With N = dual it carries the derivative along one input direction.
template <class N>
struct smooth_reference {
  long double tau, bottom;
  const formula_store& store;
  const std::vector<std::string>& names;
  std::vector<N> rows;  // row-major, T × names.size()
  bool prefix = false;  // past the end every temporal operator reads 0 (pending)

  [[nodiscard]] std::size_t steps() const { return rows.size() / names.size(); }
  [[nodiscard]] N smax(N x, N y) const {
    const N& m = value(x) >= value(y) ? x : y;                               // exact: ties select x
    if (tau == 0 || std::isinf(value(x)) || std::isinf(value(y))) return m;  // smax(x, −∞) = x
    return m + tau * log1p(exp(-abs(x - y) / tau));
  }
  [[nodiscard]] N smin(N x, N y) const { return -smax(-x, -y); }

  [[nodiscard]] std::vector<N> operator()(formula f) const {
    const std::size_t T = steps();
    const N top = -bottom;
    std::vector<N> v(T);
    switch (f.kind()) {
      case op::true_:
      case op::false_:
        std::fill(v.begin(), v.end(), f.is(op::true_) ? top : N(bottom));
        return v;
      case op::atom: {
        const auto c = static_cast<std::size_t>(
            std::find(names.begin(), names.end(), store.atom_name(f)) - names.begin());
        for (std::size_t t = 0; t < T; ++t) v[t] = rows[t * names.size() + c];
        return v;
      }
      default:
        break;
    }
    const std::vector<N> a = (*this)(f[0]);
    const std::vector<N> b = f.arity() == 2 ? (*this)(f[1]) : a;
    N next = prefix                                                      ? N(0)
             : f.is(op::next) || f.is(op::until) || f.is(op::eventually) ? N(bottom)
                                                                         : top;
    for (std::size_t t = T; t-- > 0;) {
      switch (f.kind()) {
        case op::not_:
          v[t] = -a[t];
          break;
        case op::and_:
          v[t] = smin(a[t], b[t]);
          break;
        case op::or_:
          v[t] = smax(a[t], b[t]);
          break;
        case op::implies:
          v[t] = smax(-a[t], b[t]);
          break;
        case op::equiv:
          v[t] = smin(smax(-a[t], b[t]), smax(-b[t], a[t]));
          break;
        case op::next:
        case op::weak_next:
          v[t] = next;
          next = a[t];
          continue;
        case op::eventually:
          v[t] = smax(a[t], next);
          break;
        case op::always:
          v[t] = smin(a[t], next);
          break;
        case op::until:
        case op::weak_until:
          v[t] = smax(b[t], smin(a[t], next));
          break;
        case op::release:
          v[t] = smin(b[t], smax(a[t], next));
          break;
        default:
          break;
      }
      next = v[t];
    }
    return v;
  }
};

template <class Scalar>
std::vector<Scalar> random_signals(std::mt19937_64& rng, std::size_t n, double magnitude) {
  std::uniform_real_distribution<double> u(-magnitude, magnitude);
  std::vector<Scalar> v(n);
  for (Scalar& x : v) x = static_cast<Scalar>(u(rng));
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

TEST_CASE("a prefix reads every obligation still open at its end as pending",
          "[ltlf][robustness]") {
  const std::vector<double> x{1, 2, -3, 0.5, 4, -1};  // (a, b) at steps 0, 1, 2
  const robustness_options<double> open{.temperature = 0, .bottom = -10, .prefix = true};
  CHECK(rob("F a", {1, 0, -3, 0, -2, 0}, open) ==
        std::vector<double>{1, 0, 0});                                 // not yet: pending
  CHECK(rob("G b", x, open) == std::vector<double>{-1, -1, -1});       // violated stays violated
  CHECK(rob("G a", {1, 0, 2, 0}, open) == std::vector<double>{0, 0});  // held so far: pending
  CHECK(rob("X a", x, open) == std::vector<double>{-3, 4, 0});
  CHECK(rob("WX a", x, open) == std::vector<double>{-3, 4, 0});
  // G(a -> F b): an a at the end whose b is still due is not held against the prefix.
  CHECK(rob("G(a -> F b)", {-1, -2, -1, -2, 1, -2}, open) == std::vector<double>{0, 0, 0});
  CHECK(rob("G(a -> F b)", {-1, -2, -1, -2, 1, -2}, {.temperature = 0, .bottom = -10}) ==
        std::vector<double>{-1, -1, -1});
  // Against the recursive definition with pending end values, at every step.
  std::mt19937_64 rng(23);
  formula_store s;
  for (const std::size_t T : {1u, 5u, 40u, 1030u})
    for (const double tau : {0.0, 0.05, 1.0})
      for (int i = 0; i < 12; ++i) {
        const formula f = ltldiff::support::random_formula(s, rng, 5, props);
        const std::vector<double> v = random_signals<double>(rng, T * 3, 1);
        robustness_evaluator<double> r(s, f);
        const std::vector<double> got =
            r.values_at_each_step(signal_view<double>::row_major(v.data(), T, props),
                                  {.temperature = tau, .bottom = -3, .prefix = true});
        const smooth_reference<long double> ref{
            tau, -3, s, props, std::vector<long double>(v.begin(), v.end()), true};
        const std::vector<long double> want = ref(f);
        INFO(to_string(s, f) << " T=" << T << " tau=" << tau);
        for (std::size_t t = 0; t < T; ++t)
          REQUIRE(std::abs(got[t] - double(want[t])) <= 1e-12 * (1 + std::sqrt(double(T))));
        // The gradient along a random direction against the reference's dual numbers.
        std::vector<double> grad(v.size());
        (void)r.gradient(signal_view<double>::row_major(v.data(), T, props), grad.data(),
                         {.temperature = tau, .bottom = -3, .prefix = true});
        const std::vector<double> u = random_signals<double>(rng, T * 3, 1);
        std::vector<dual> d;
        for (std::size_t k = 0; k < v.size(); ++k) d.emplace_back(v[k], u[k]);
        const smooth_reference<dual> dref{tau, -3, s, props, d, true};
        double along = 0;
        for (std::size_t k = 0; k < v.size(); ++k) along += grad[k] * u[k];
        REQUIRE(std::abs(along - double(dref(f)[0].d)) <= 1e-10 * (1 + std::sqrt(double(T))));
      }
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

// The vectorised passes against the recursive definition, for both scalars, at block edges
// (SIMD widths 4–16, rows of 16, blocks of 512 and 1024 steps), T = 1, from the exact
// semantics and very small to very large temperatures, with finite and infinite bottoms.
// Tolerance: 16·ε·(M + τ)·(1 + √T), M the largest |input| or |bottom|: the passes reassociate
// the log-sum-exp of whole suffixes (observed: under 1/15 of it, with and without
// -march=native). Infinite values must agree exactly.
TEMPLATE_TEST_CASE("smooth robustness equals its recursive definition at every step",
                   "[ltlf][robustness][property]", float, double) {
  using Scalar = TestType;
  const std::uint64_t seed = 21;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  formula_store s;
  const double eps = std::numeric_limits<Scalar>::epsilon();
  for (const std::size_t T : {1u, 2u, 15u, 16u, 17u, 255u, 257u, 513u, 1000u, 1025u, 2100u})
    for (const double tau : {0.0, 1e-4, 0.01, 0.1, 1.0, 100.0, 1e6})
      for (int i = 0; i < 8; ++i) {
        const formula f = ltldiff::support::random_formula(s, rng, 5, props);
        const double bottom = i % 4 == 3 ? -std::numeric_limits<double>::infinity() : -3;
        const std::vector<Scalar> v = random_signals<Scalar>(rng, T * 3, 1);
        robustness_evaluator<Scalar> r(s, f);
        const std::vector<Scalar> got =
            r.values_at_each_step(signal_view<Scalar>::row_major(v.data(), T, props),
                                  {.temperature = Scalar(tau), .bottom = Scalar(bottom)});
        const smooth_reference<long double> ref{tau, bottom, s, props,
                                                std::vector<long double>(v.begin(), v.end())};
        const std::vector<long double> want = ref(f);
        const double M = std::isinf(bottom) ? 1 : 3;
        const double tol = 16 * eps * (M + tau) * (1 + std::sqrt(double(T)));
        INFO(to_string(s, f) << " T=" << T << " tau=" << tau << " bottom=" << bottom);
        for (std::size_t t = 0; t < T; ++t) {
          INFO("t=" << t << " got " << got[t] << " want " << double(want[t]));
          if (std::isinf(want[t]))
            REQUIRE(got[t] == want[t]);
          else
            REQUIRE(std::abs(double(got[t]) - double(want[t])) <= tol);
        }
      }
}

// The gradient against the exact derivative of the recursive definition (dual numbers): every
// entry for short signals, directional derivatives along random directions for long ones (the
// backward sweep goes in blocks of 512 or 1024 steps). With τ = 0 both follow the same
// selected arguments (ties: the first), so the subgradient is checked too.
// Tolerance: 4·ε·(1 + M/τ)·(1 + √T) — the softmax weights are read from forward values whose
// error (above) is divided by τ (observed: under 1/15 of it).
TEMPLATE_TEST_CASE("smooth gradients equal the derivative of the recursive definition",
                   "[ltlf][robustness][gradient]", float, double) {
  using Scalar = TestType;
  const std::uint64_t seed = 22;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  formula_store s;
  const double eps = std::numeric_limits<Scalar>::epsilon();
  const std::vector<std::string> names{"a", "b", "c", "unused"};
  for (const std::size_t T : {1u, 2u, 17u, 300u, 1100u, 2100u})
    for (const double tau : {0.0, 0.01, 0.3, 10.0})
      for (int i = 0; i < 6; ++i) {
        const formula f = ltldiff::support::random_formula(s, rng, 5, props);
        const std::vector<Scalar> v = random_signals<Scalar>(rng, T * 4, 1);
        const robustness_options<Scalar> o{.temperature = Scalar(tau), .bottom = -2};
        robustness_evaluator<Scalar> r(s, f);
        std::vector<Scalar> grad(v.size(), 99);
        const Scalar rho =
            r.gradient(signal_view<Scalar>::row_major(v.data(), T, names), grad.data(), o);
        CHECK(rho == r.value(signal_view<Scalar>::row_major(v.data(), T, names), o));
        const double tol =
            tau == 0 ? 8 * eps : 4 * eps * (1 + 2 / tau) * (1 + std::sqrt(double(T)));
        INFO(to_string(s, f) << " T=" << T << " tau=" << tau);
        // d/dh ρ(v + h·u) at h = 0, against Σ grad·u.
        const auto check_direction = [&](const std::vector<long double>& u) {
          smooth_reference<dual> ref{tau, -2, s, names, {}};
          long double dot = 0;
          for (std::size_t k = 0; k < v.size(); ++k) {
            ref.rows.emplace_back(v[k], u[k]);
            dot += grad[k] * u[k];
          }
          REQUIRE(std::abs(double(dot - ref(f)[0].d)) <= tol);
        };
        if (T <= 17) {
          for (std::size_t k = 0; k < v.size(); ++k) {
            std::vector<long double> u(v.size(), 0);
            u[k] = 1;
            INFO("entry " << k);
            check_direction(u);
          }
        } else {
          std::normal_distribution<double> n01;
          for (int d = 0; d < 3; ++d) {
            std::vector<long double> u(v.size());
            for (long double& x : u) x = n01(rng) / std::sqrt(double(v.size()));
            check_direction(u);
          }
        }
      }
}

TEMPLATE_TEST_CASE("smooth robustness and its gradient stay finite on large signals",
                   "[ltlf][robustness]", float, double) {
  using Scalar = TestType;
  const std::uint64_t seed = 23;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  formula_store s;
  // Near the largest finite values: the log-sum-exp subtracts the max, so nothing overflows.
  const double big = std::numeric_limits<Scalar>::max() / 8;
  for (const double magnitude : {1e3, 1e20, big})
    for (const double tau : {1e-3, 1.0, 1e3})
      for (int i = 0; i < 20; ++i) {
        const formula f = ltldiff::support::random_formula(s, rng, 5, props);
        const std::size_t T = 1 + i * 37;
        const std::vector<Scalar> v = random_signals<Scalar>(rng, T * 3, magnitude);
        const robustness_options<Scalar> o{.temperature = Scalar(tau),
                                           .bottom = Scalar(-2 * magnitude)};
        robustness_evaluator<Scalar> r(s, f);
        const auto view = signal_view<Scalar>::row_major(v.data(), T, props);
        std::vector<Scalar> grad(v.size());
        INFO(to_string(s, f) << " T=" << T << " magnitude=" << magnitude << " tau=" << tau);
        for (const Scalar x : r.values_at_each_step(view, o)) REQUIRE(std::isfinite(x));
        REQUIRE(std::isfinite(r.gradient(view, grad.data(), o)));
        for (const Scalar g : grad) REQUIRE(std::isfinite(g));
        const smooth_reference<long double> ref{tau, -2 * magnitude, s, props,
                                                std::vector<long double>(v.begin(), v.end())};
        const double eps = std::numeric_limits<Scalar>::epsilon();
        CHECK(std::abs(double(r.value(view, o)) - double(ref(f)[0])) <=
              16 * eps * (2 * magnitude + tau) * (1 + std::sqrt(double(T))));
      }
}

TEST_CASE("temperatures too small for 1/τ give the exact value", "[ltlf][robustness]") {
  formula_store s;
  std::mt19937_64 rng(24);
  for (int i = 0; i < 100; ++i) {
    const formula f = ltldiff::support::random_formula(s, rng, 5, props);
    const std::size_t T = 1 + static_cast<std::size_t>(i) * 7;
    const std::vector<float> v = random_signals<float>(rng, T * 3, 1);
    robustness_evaluator<float> r(s, f);
    const auto view = signal_view<float>::row_major(v.data(), T, props);
    INFO(to_string(s, f) << " T=" << T);
    // 1e-40 is subnormal: 1/τ overflows, and each soft operator adds at most τ·log 2.
    for (const float tau : {1e-30f, 1e-40f})
      CHECK(std::abs(r.value(view, {.temperature = tau, .bottom = -3}) -
                     r.value(view, {.temperature = 0, .bottom = -3})) <= 1e-6f);
  }
}

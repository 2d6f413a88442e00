// ltldiff/ltlf/robustness.hpp — quantitative LTLf semantics on real-valued predicate signals:
// exact (min/max) and smooth (log-sum-exp), with hand-written gradients. Definitions:
// docs/robustness.md.
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/program.hpp"

namespace ltldiff::ltlf {

// A T×P table of predicate values ρ_p(t) (> 0 means p holds at step t), viewed in place:
// element (t, p) is data[t * step_stride + p * prop_stride]. Row-major (one row per step) and
// column-major (one column per step) tables are the two factories.
template <class Scalar>
struct signal_view {
  const Scalar* data = nullptr;
  std::size_t steps = 0;
  std::size_t props = 0;
  std::size_t step_stride = 0;
  std::size_t prop_stride = 0;
  const std::vector<std::string>* names = nullptr;  // one per column

  [[nodiscard]] static signal_view row_major(const Scalar* d, std::size_t T,
                                             const std::vector<std::string>& n) noexcept {
    return {d, T, n.size(), n.size(), 1, &n};
  }
  [[nodiscard]] static signal_view column_major(const Scalar* d, std::size_t T,
                                                const std::vector<std::string>& n) noexcept {
    return {d, T, n.size(), 1, T, &n};
  }
  [[nodiscard]] Scalar operator()(std::size_t t, std::size_t p) const noexcept {
    return data[t * step_stride + p * prop_stride];
  }
  [[nodiscard]] std::size_t offset(std::size_t t, std::size_t p) const noexcept {
    return t * step_stride + p * prop_stride;
  }
};

template <class Scalar>
struct robustness_options {
  // 0: exact semantics (min, max). > 0: smooth semantics, soft max/min by log-sum-exp at this
  // temperature; converges to the exact value as it goes to 0.
  Scalar temperature = 0;
  // The value of `false`, and of "one step past the end" for strong X and U; `true`, WX, R
  // and W use its negation. −∞ by default; a finite value keeps every robustness finite
  // (useful for gradients, where −∞ has none).
  Scalar bottom = -std::numeric_limits<Scalar>::infinity();
};

namespace detail {

// max / min, exact or soft, with ∂/∂x (∂/∂y = 1 − ∂/∂x). Infinite arguments are absorbed
// exactly: smax(x, −∞) = x, smax(x, +∞) = +∞.
template <class Scalar>
struct soft_ops {
  Scalar tau;

  [[nodiscard]] Scalar max(Scalar x, Scalar y) const noexcept {
    if (tau == 0 || std::isinf(x) || std::isinf(y)) return std::max(x, y);
    const Scalar m = std::max(x, y);
    return m + tau * std::log1p(std::exp(-std::abs(x - y) / tau));
  }
  [[nodiscard]] Scalar min(Scalar x, Scalar y) const noexcept { return -max(-x, -y); }
  // ∂max(x, y)/∂x: the softmax weight of x (exact: 1 if x ≥ y).
  [[nodiscard]] Scalar dmax(Scalar x, Scalar y) const noexcept {
    if (tau == 0 || std::isinf(x) || std::isinf(y)) return x >= y ? Scalar(1) : Scalar(0);
    const Scalar e = std::exp(-std::abs(x - y) / tau);
    return x >= y ? Scalar(1) / (1 + e) : e / (1 + e);
  }
  [[nodiscard]] Scalar dmin(Scalar x, Scalar y) const noexcept { return dmax(-x, -y); }
};

}  // namespace detail

// Evaluates the robustness of one formula on signal tables. Keeps its buffers between calls.
// Invariant of the semantics: robustness > 0 ⇒ the sign trace (p holds iff ρ_p > 0)
// satisfies the formula, < 0 ⇒ it violates it (property-tested).
template <class Scalar = double>
class robustness_evaluator {
 public:
  explicit robustness_evaluator(program p) : program_(std::move(p)) {}
  template <class Atom>
  robustness_evaluator(const basic_formula_store<Atom>& store, formula f)
      : robustness_evaluator(program(store, f)) {}

  // Robustness at step 0.
  [[nodiscard]] Scalar value(const signal_view<Scalar>& s, robustness_options<Scalar> o = {}) {
    forward(s, o);
    return values_[(program_.size() - 1) * s.steps];
  }

  // Robustness of the suffix from every step t.
  [[nodiscard]] std::vector<Scalar> values_at_each_step(const signal_view<Scalar>& s,
                                                        robustness_options<Scalar> o = {}) {
    forward(s, o);
    const Scalar* root = values_.data() + (program_.size() - 1) * s.steps;
    return std::vector<Scalar>(root, root + s.steps);
  }

  // Robustness at step 0, and ∂ρ/∂(every input value) written to `grad`, laid out like the
  // input (element (t, p) at s.offset(t, p); entries of unused propositions are set to 0).
  // One backward sweep over the same DP: O(|φ| · T). With the exact semantics this is the
  // subgradient that follows the selected argument of each max/min (ties: the first).
  Scalar gradient(const signal_view<Scalar>& s, Scalar* grad, robustness_options<Scalar> o = {}) {
    const std::vector<std::size_t>& columns = forward(s, o);
    const std::size_t T = s.steps, m = program_.size();
    const detail::soft_ops<Scalar> f{o.temperature};
    adjoint_.assign(m * T, Scalar(0));
    adjoint_[(m - 1) * T] = 1;
    for (std::size_t t = 0; t < T; ++t)
      for (std::size_t p = 0; p < s.props; ++p) grad[s.offset(t, p)] = 0;
    const auto code = program_.code();
    for (std::size_t i = m; i-- > 0;) {
      const instruction ins = code[i];
      const Scalar* v = values_.data() + i * T;
      const Scalar* a = values_.data() + ins.a * T;
      const Scalar* b = values_.data() + ins.b * T;
      Scalar* g = adjoint_.data() + i * T;
      Scalar* ga = adjoint_.data() + ins.a * T;
      Scalar* gb = adjoint_.data() + ins.b * T;
      const Scalar end = end_value(ins.kind, o.bottom);
      switch (ins.kind) {
        case op::true_:
        case op::false_:
          break;
        case op::atom:
          for (std::size_t t = 0; t < T; ++t) grad[s.offset(t, columns[ins.a])] += g[t];
          break;
        case op::not_:
          for (std::size_t t = 0; t < T; ++t) ga[t] -= g[t];
          break;
        case op::and_:
          for (std::size_t t = 0; t < T; ++t) {
            const Scalar w = f.dmin(a[t], b[t]);
            ga[t] += g[t] * w, gb[t] += g[t] * (1 - w);
          }
          break;
        case op::or_:
          for (std::size_t t = 0; t < T; ++t) {
            const Scalar w = f.dmax(a[t], b[t]);
            ga[t] += g[t] * w, gb[t] += g[t] * (1 - w);
          }
          break;
        case op::implies:  // max(−a, b)
          for (std::size_t t = 0; t < T; ++t) {
            const Scalar w = f.dmax(-a[t], b[t]);
            ga[t] -= g[t] * w, gb[t] += g[t] * (1 - w);
          }
          break;
        case op::equiv:  // min(max(−a, b), max(−b, a))
          for (std::size_t t = 0; t < T; ++t) {
            const Scalar l = f.max(-a[t], b[t]), r = f.max(-b[t], a[t]);
            const Scalar wl = f.dmin(l, r), wr = 1 - wl;
            const Scalar u = f.dmax(-a[t], b[t]), z = f.dmax(-b[t], a[t]);
            ga[t] += g[t] * (-wl * u + wr * (1 - z));
            gb[t] += g[t] * (wl * (1 - u) - wr * z);
          }
          break;
        case op::next:
        case op::weak_next:
          for (std::size_t t = 0; t + 1 < T; ++t) ga[t + 1] += g[t];
          break;
        // Recursions v(t) = h(a(t), b(t), v(t+1)): adjoints flow from t to t + 1.
        case op::eventually:
        case op::always:
          for (std::size_t t = 0; t < T; ++t) {
            const Scalar next = t + 1 < T ? v[t + 1] : end;
            const Scalar w = ins.kind == op::eventually ? f.dmax(a[t], next) : f.dmin(a[t], next);
            ga[t] += g[t] * w;
            if (t + 1 < T) g[t + 1] += g[t] * (1 - w);
          }
          break;
        // U, W: max(b, min(a, v')); R: min(b, max(a, v')) — the same recursion, dual ops.
        case op::until:
        case op::weak_until:
        case op::release: {
          const bool r = ins.kind == op::release;
          for (std::size_t t = 0; t < T; ++t) {
            const Scalar next = t + 1 < T ? v[t + 1] : end;
            const Scalar inner = r ? f.max(a[t], next) : f.min(a[t], next);
            const Scalar wb = r ? f.dmin(b[t], inner) : f.dmax(b[t], inner);
            const Scalar wa = r ? f.dmax(a[t], next) : f.dmin(a[t], next);
            gb[t] += g[t] * wb;
            ga[t] += g[t] * (1 - wb) * wa;
            if (t + 1 < T) g[t + 1] += g[t] * (1 - wb) * (1 - wa);
          }
          break;
        }
      }
    }
    return values_[(m - 1) * T];
  }

  [[nodiscard]] const program& code() const noexcept { return program_; }

 private:
  // The value one step past the end: bottom for X, U, F; its negation for WX, W, R, G.
  // (Only the temporal operators read it; no default, so a new operator must choose.)
  static Scalar end_value(op k, Scalar bottom) noexcept {
    switch (k) {
      case op::weak_next:
      case op::weak_until:
      case op::release:
      case op::always:
        return -bottom;
      case op::next:
      case op::until:
      case op::eventually:
        return bottom;
      case op::true_:
      case op::false_:
      case op::atom:
      case op::not_:
      case op::and_:
      case op::or_:
      case op::implies:
      case op::equiv:
        return bottom;
    }
    return bottom;
  }

  // Fills values_; returns the column of each atom of the program in s.
  const std::vector<std::size_t>& forward(const signal_view<Scalar>& s,
                                          const robustness_options<Scalar>& o) {
    if (s.steps == 0)
      throw error::create("robustness: an empty signal has no value (need at least 1 step)");
    if (!(o.temperature >= 0)) throw error::create("robustness: the temperature must be ≥ 0");
    if (!s.names) throw error::create("robustness: the signal has no proposition names");
    const std::vector<std::size_t>& columns = binding_.columns(program_, *s.names);
    const std::size_t T = s.steps, m = program_.size();
    const detail::soft_ops<Scalar> f{o.temperature};
    values_.resize(m * T);
    const auto code = program_.code();
    for (std::size_t i = 0; i < m; ++i) {
      const instruction ins = code[i];
      Scalar* v = values_.data() + i * T;
      const Scalar* a = values_.data() + ins.a * T;
      const Scalar* b = values_.data() + ins.b * T;
      const Scalar end = end_value(ins.kind, o.bottom);
      switch (ins.kind) {
        case op::true_:
          std::fill_n(v, T, -o.bottom);
          break;
        case op::false_:
          std::fill_n(v, T, o.bottom);
          break;
        case op::atom:
          for (std::size_t t = 0; t < T; ++t) v[t] = s(t, columns[ins.a]);
          break;
        case op::not_:
          for (std::size_t t = 0; t < T; ++t) v[t] = -a[t];
          break;
        case op::and_:
          for (std::size_t t = 0; t < T; ++t) v[t] = f.min(a[t], b[t]);
          break;
        case op::or_:
          for (std::size_t t = 0; t < T; ++t) v[t] = f.max(a[t], b[t]);
          break;
        case op::implies:
          for (std::size_t t = 0; t < T; ++t) v[t] = f.max(-a[t], b[t]);
          break;
        case op::equiv:
          for (std::size_t t = 0; t < T; ++t) v[t] = f.min(f.max(-a[t], b[t]), f.max(-b[t], a[t]));
          break;
        case op::next:
        case op::weak_next:
          for (std::size_t t = 0; t + 1 < T; ++t) v[t] = a[t + 1];
          v[T - 1] = end;
          break;
        case op::eventually:
          v[T - 1] = f.max(a[T - 1], end);
          for (std::size_t t = T - 1; t-- > 0;) v[t] = f.max(a[t], v[t + 1]);
          break;
        case op::always:
          v[T - 1] = f.min(a[T - 1], end);
          for (std::size_t t = T - 1; t-- > 0;) v[t] = f.min(a[t], v[t + 1]);
          break;
        case op::until:
        case op::weak_until:
          v[T - 1] = f.max(b[T - 1], f.min(a[T - 1], end));
          for (std::size_t t = T - 1; t-- > 0;) v[t] = f.max(b[t], f.min(a[t], v[t + 1]));
          break;
        case op::release:
          v[T - 1] = f.min(b[T - 1], f.max(a[T - 1], end));
          for (std::size_t t = T - 1; t-- > 0;) v[t] = f.min(b[t], f.max(a[t], v[t + 1]));
          break;
      }
    }
    return columns;
  }

  program program_;
  detail::binding_cache binding_;
  std::vector<Scalar> values_, adjoint_;
};

}  // namespace ltldiff::ltlf

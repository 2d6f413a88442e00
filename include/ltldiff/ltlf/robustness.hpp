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
#include "ltldiff/ltlf/detail/soft_kernels.hpp"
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
  // The signal as a prefix of a longer run (a plan's chunk, a trace still being recorded): one
  // step past its end every temporal operator reads `pending` instead of ⊥ or ⊤, so an
  // obligation still open at the end (F, U, X; G, R, W not yet violated) counts as undecided,
  // neither violated nor met (docs/robustness.md, "Prefixes").
  bool prefix = false;
  Scalar pending = 0;
};

namespace detail {

// The exact semantics' max and min with ∂/∂x (∂/∂y = 1 − ∂/∂x): the subgradient that selects
// the first argument on ties. The smooth semantics are in detail/soft_kernels.hpp.
template <class Scalar>
struct exact_ops {
  [[nodiscard]] static Scalar max(Scalar x, Scalar y) noexcept { return std::max(x, y); }
  [[nodiscard]] static Scalar min(Scalar x, Scalar y) noexcept { return -std::max(-x, -y); }
  [[nodiscard]] static Scalar dmax(Scalar x, Scalar y) noexcept {
    return x >= y ? Scalar(1) : Scalar(0);
  }
  [[nodiscard]] static Scalar dmin(Scalar x, Scalar y) noexcept { return dmax(-x, -y); }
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
    using E = detail::exact_ops<Scalar>;
    const bool exact = o.temperature == 0;
    const detail::soft_temperature<Scalar> f(exact ? Scalar(1) : o.temperature);
    // Adjoints flow from t to t + 1 only, so the sweep goes block by block of steps in
    // increasing t, each block over every node, passing what crosses a block's end in carry_.
    // Only one block of adjoints per node is kept, so they stay in cache; each is zeroed for
    // the next block right after its node has used it, while it is still in L1.
    constexpr std::size_t B = detail::soft_block<Scalar>;
    adjoint_.assign(m * B, Scalar(0));
    carry_.assign(m, Scalar(0));
    if (s.prop_stride == 1 && s.step_stride == s.props) {
      std::fill_n(grad, T * s.props, Scalar(0));
    } else {
      for (std::size_t t = 0; t < T; ++t)
        for (std::size_t p = 0; p < s.props; ++p) grad[s.offset(t, p)] = 0;
    }
    const auto code = program_.code();
    for (std::size_t t0 = 0; t0 < T; t0 += B) {
      const std::size_t n = std::min(B, T - t0);
      if (t0 == 0) adjoint_[(m - 1) * B] = 1;
      for (std::size_t i = m; i-- > 0;) {
        const instruction ins = code[i];
        const Scalar* v = values_.data() + i * T + t0;
        const Scalar* a = values_.data() + ins.a * T + t0;
        const Scalar* b = values_.data() + ins.b * T + t0;
        Scalar* g = adjoint_.data() + i * B;
        Scalar* ga = adjoint_.data() + ins.a * B;
        Scalar* gb = adjoint_.data() + ins.b * B;
        Scalar& carry = carry_[i];
        // The value after the block, for the recursions.
        const Scalar next = t0 + n < T ? v[n] : end_value(ins.kind, o);
        switch (ins.kind) {
          case op::true_:
          case op::false_:
            break;
          case op::atom:
            for (std::size_t j = 0; j < n; ++j) grad[s.offset(t0 + j, columns[ins.a])] += g[j];
            break;
          case op::not_:
            for (std::size_t j = 0; j < n; ++j) ga[j] -= g[j];
            break;
          // x ∘ y = so·max(sx·x, sy·y): and (−1, −1, −1), or (1, 1, 1), implies (1, −1, 1).
          case op::and_:
          case op::or_:
          case op::implies: {
            const Scalar so = ins.kind == op::and_ ? -1 : 1;
            const Scalar sx = ins.kind == op::or_ ? 1 : -1, sy = so;
            if (!exact) {
              detail::soft_max_backward(g, ga, a, sx, gb, b, sy, so, n, f.inv_tau);
              break;
            }
            for (std::size_t j = 0; j < n; ++j) {
              const Scalar w = E::dmax(sx * a[j], sy * b[j]), gs = so * g[j];
              ga[j] += gs * sx * w, gb[j] += gs * sy * (1 - w);
            }
            break;
          }
          case op::equiv:  // min(max(−a, b), max(−b, a))
            if (!exact) {
              detail::soft_equiv_backward(g, ga, gb, a, b, n, f);
              break;
            }
            for (std::size_t j = 0; j < n; ++j) {
              const Scalar l = E::max(-a[j], b[j]), r = E::max(-b[j], a[j]);
              const Scalar wl = E::dmin(l, r), wr = 1 - wl;
              const Scalar u = E::dmax(-a[j], b[j]), z = E::dmax(-b[j], a[j]);
              ga[j] += g[j] * (-wl * u + wr * (1 - z));
              gb[j] += g[j] * (wl * (1 - u) - wr * z);
            }
            break;
          case op::next:
          case op::weak_next:
            ga[0] += carry;
            for (std::size_t j = 0; j + 1 < n; ++j) ga[j + 1] += g[j];
            carry = g[n - 1];
            break;
          // Recursions v(t) = h(a(t), b(t), v(t+1)): adjoints flow from t to t + 1.
          case op::eventually:
          case op::always: {
            const Scalar sigma = ins.kind == op::eventually ? 1 : -1;
            if (!exact) {
              detail::soft_eventually_backward(g, ga, a, v, n, next, sigma, f.inv_tau, carry);
              break;
            }
            for (std::size_t j = 0; j < n; ++j) {
              const Scalar w = E::dmax(sigma * a[j], sigma * (j + 1 < n ? v[j + 1] : next));
              const Scalar gj = g[j] + carry;
              ga[j] += gj * w;
              carry = gj * (1 - w);
            }
            break;
          }
          // U, W: max(b, min(a, v')); R: min(b, max(a, v')) — the same recursion, dual ops.
          case op::until:
          case op::weak_until:
          case op::release: {
            const bool r = ins.kind == op::release;
            if (!exact) {
              detail::soft_until_backward(g, ga, gb, a, b, v, n, next, Scalar(r ? -1 : 1), f,
                                          carry);
              break;
            }
            for (std::size_t j = 0; j < n; ++j) {
              const Scalar vn = j + 1 < n ? v[j + 1] : next;
              const Scalar inner = r ? E::max(a[j], vn) : E::min(a[j], vn);
              const Scalar wb = r ? E::dmin(b[j], inner) : E::dmax(b[j], inner);
              const Scalar wa = r ? E::dmax(a[j], vn) : E::dmin(a[j], vn);
              const Scalar gj = g[j] + carry;
              gb[j] += gj * wb;
              ga[j] += gj * (1 - wb) * wa;
              carry = gj * (1 - wb) * (1 - wa);
            }
            break;
          }
        }
        std::fill_n(g, n, Scalar(0));
      }
    }
    return values_[(m - 1) * T];
  }

  [[nodiscard]] const program& code() const noexcept { return program_; }

 private:
  // The value one step past the end: bottom for X, U, F; its negation for WX, W, R, G; for a
  // prefix, `pending` for every one. (Only the temporal operators read it; no default, so a new
  // operator must choose.)
  static Scalar end_value(op k, const robustness_options<Scalar>& o) noexcept {
    const Scalar bottom = o.bottom;
    if (o.prefix) return o.pending;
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
    using E = detail::exact_ops<Scalar>;
    const bool exact = o.temperature == 0;
    const detail::soft_temperature<Scalar> f(exact ? Scalar(1) : o.temperature);
    values_.resize(m * T);
    const auto code = program_.code();
    for (std::size_t i = 0; i < m; ++i) {
      const instruction ins = code[i];
      Scalar* v = values_.data() + i * T;
      const Scalar* a = values_.data() + ins.a * T;
      const Scalar* b = values_.data() + ins.b * T;
      const Scalar end = end_value(ins.kind, o);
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
          if (!exact)
            detail::soft_max_pass<Scalar>(v, a, -1, b, -1, -1, T, f);
          else
            for (std::size_t t = 0; t < T; ++t) v[t] = E::min(a[t], b[t]);
          break;
        case op::or_:
          if (!exact)
            detail::soft_max_pass<Scalar>(v, a, 1, b, 1, 1, T, f);
          else
            for (std::size_t t = 0; t < T; ++t) v[t] = E::max(a[t], b[t]);
          break;
        case op::implies:
          if (!exact)
            detail::soft_max_pass<Scalar>(v, a, -1, b, 1, 1, T, f);
          else
            for (std::size_t t = 0; t < T; ++t) v[t] = E::max(-a[t], b[t]);
          break;
        case op::equiv:
          if (!exact)
            detail::soft_equiv_pass(v, a, b, T, f);
          else
            for (std::size_t t = 0; t < T; ++t)
              v[t] = E::min(E::max(-a[t], b[t]), E::max(-b[t], a[t]));
          break;
        case op::next:
        case op::weak_next:
          for (std::size_t t = 0; t + 1 < T; ++t) v[t] = a[t + 1];
          v[T - 1] = end;
          break;
        case op::eventually:
          if (!exact) {
            detail::soft_eventually_pass<Scalar>(v, a, T, end, 1, f);
            break;
          }
          v[T - 1] = E::max(a[T - 1], end);
          for (std::size_t t = T - 1; t-- > 0;) v[t] = E::max(a[t], v[t + 1]);
          break;
        case op::always:
          if (!exact) {
            detail::soft_eventually_pass<Scalar>(v, a, T, end, -1, f);
            break;
          }
          v[T - 1] = E::min(a[T - 1], end);
          for (std::size_t t = T - 1; t-- > 0;) v[t] = E::min(a[t], v[t + 1]);
          break;
        case op::until:
        case op::weak_until:
          if (!exact) {
            detail::soft_until_pass<Scalar>(v, a, b, T, end, 1, f);
            break;
          }
          v[T - 1] = E::max(b[T - 1], E::min(a[T - 1], end));
          for (std::size_t t = T - 1; t-- > 0;) v[t] = E::max(b[t], E::min(a[t], v[t + 1]));
          break;
        case op::release:
          if (!exact) {
            detail::soft_until_pass<Scalar>(v, a, b, T, end, -1, f);
            break;
          }
          v[T - 1] = E::min(b[T - 1], E::max(a[T - 1], end));
          for (std::size_t t = T - 1; t-- > 0;) v[t] = E::min(b[t], E::max(a[t], v[t + 1]));
          break;
      }
    }
    return columns;
  }

  program program_;
  detail::binding_cache binding_;
  std::vector<Scalar> values_, adjoint_, carry_;
};

}  // namespace ltldiff::ltlf

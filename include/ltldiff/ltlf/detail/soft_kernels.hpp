// ltldiff/ltlf/detail/soft_kernels.hpp — the smooth (log-sum-exp) robustness semantics as
// passes over arrays of steps, forward and backward, written for the auto-vectoriser: the
// exps and logs of every operator are computed in loops without dependences between steps, and
// the recursions over time are scans by recursive doubling, so no step-to-step chain remains.
// Definitions: docs/robustness.md, "Smooth semantics" and "How the smooth passes work".
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <limits>

#include "ltldiff/ltlf/detail/soft_math.hpp"

namespace ltldiff::ltlf::detail {

// The temperature τ > 0 and 1/τ (the largest finite value if 1/τ overflows, so that 0/τ stays
// 0 rather than 0·∞).
template <class Scalar>
struct soft_temperature {
  Scalar tau, inv_tau;
  explicit soft_temperature(Scalar t) noexcept
      : tau(t), inv_tau(std::min(Scalar(1) / t, std::numeric_limits<Scalar>::max())) {}
};

// Steps per block of the temporal passes (4 KB per scratch array): their scratch stays in L1,
// and blocks are long enough that a pass rarely reads what the previous one has just stored.
template <class Scalar>
inline constexpr std::size_t soft_block = 4096 / sizeof(Scalar);

// Exponents in U, W and R are capped here, so that products of two factors e^cap stay finite;
// what the cap changes is below e^-cap relative to terms ≥ 1/(T + 1) (docs/robustness.md).
template <class Scalar>
inline constexpr Scalar soft_cap = sizeof(Scalar) == 4 ? Scalar(40) : Scalar(300);

// False for ±∞ and NaN: the exponent bits are not all ones. (Integer operations, which
// vectorise wherever they are used; see select.)
template <class Scalar>
[[nodiscard]] LTLDIFF_SOFT_INLINE bool is_finite(Scalar x) noexcept {
  using traits = soft_math_traits<Scalar>;
  using bits = typename traits::bits;
  constexpr bits exponent = (bits(2) * traits::exponent_bias + 1) << traits::mantissa_bits;
  return (std::bit_cast<bits>(x) & exponent) != exponent;
}

// e^{−|x−y|/τ}, 0 when x or y is infinite (the operator is then exact, as smax(x, −∞) = x).
template <class Scalar>
[[nodiscard]] LTLDIFF_SOFT_INLINE Scalar soft_gap(Scalar x, Scalar y, Scalar inv_tau) noexcept {
  const Scalar d = x - y;
  return soft_exp(select(d < 0, d, -d) * inv_tau);  // NaN (∞ − ∞) and −∞ give 0
}

// smax(x, y) = max + τ·log1p(e^{−|x−y|/τ}).
template <class Scalar>
[[nodiscard]] LTLDIFF_SOFT_INLINE Scalar soft_max(Scalar x, Scalar y,
                                                  soft_temperature<Scalar> f) noexcept {
  return select(x < y, y, x) + f.tau * soft_log1p(soft_gap(x, y, f.inv_tau));
}

// ∂smax(x, y)/∂x and ∂smax(x, y)/∂y: the softmax weights (1 and 0 for x ≥ y when exact).
template <class Scalar>
struct weights {
  Scalar x, y;
};
template <class Scalar>
[[nodiscard]] LTLDIFF_SOFT_INLINE weights<Scalar> soft_dmax(Scalar x, Scalar y,
                                                            Scalar inv_tau) noexcept {
  const Scalar e = soft_gap(x, y, inv_tau);
  const Scalar big = 1 / (1 + e), small = e * big;
  return {select(x >= y, big, small), select(x >= y, small, big)};
}

// out = so·smax(sx·x, sy·y) elementwise; signs ±1 give min (so = sx = sy = −1) and → (sx = −1).
template <class Scalar>
inline void soft_max_pass(Scalar* out, const Scalar* x, Scalar sx, const Scalar* y, Scalar sy,
                          Scalar so, std::size_t n, soft_temperature<Scalar> f) noexcept {
  for (std::size_t t = 0; t < n; ++t) out[t] = so * soft_max(sx * x[t], sy * y[t], f);
}

// a <-> b = smin(smax(−a, b), smax(−b, a)).
template <class Scalar>
inline void soft_equiv_pass(Scalar* out, const Scalar* a, const Scalar* b, std::size_t n,
                            soft_temperature<Scalar> f) noexcept {
  for (std::size_t t = 0; t < n; ++t) {
    const Scalar l = soft_max(-a[t], b[t], f), r = soft_max(-b[t], a[t], f);
    out[t] = -soft_max(-l, -r, f);
  }
}

// Adjoints of out = so·smax(sx·x, sy·y): gx += g·∂out/∂x, gy += g·∂out/∂y.
template <class Scalar>
inline void soft_max_backward(const Scalar* g, Scalar* gx, const Scalar* x, Scalar sx, Scalar* gy,
                              const Scalar* y, Scalar sy, Scalar so, std::size_t n,
                              Scalar inv_tau) noexcept {
  for (std::size_t t = 0; t < n; ++t) {
    const weights<Scalar> w = soft_dmax(sx * x[t], sy * y[t], inv_tau);
    const Scalar gs = so * g[t];
    gx[t] += gs * sx * w.x;
    gy[t] += gs * sy * w.y;
  }
}

template <class Scalar>
inline void soft_equiv_backward(const Scalar* g, Scalar* ga, Scalar* gb, const Scalar* a,
                                const Scalar* b, std::size_t n,
                                soft_temperature<Scalar> f) noexcept {
  for (std::size_t t = 0; t < n; ++t) {
    const Scalar l = soft_max(-a[t], b[t], f), r = soft_max(-b[t], a[t], f);
    const weights<Scalar> w = soft_dmax(-l, -r, f.inv_tau);  // of the outer smin
    const weights<Scalar> u = soft_dmax(-a[t], b[t], f.inv_tau);
    const weights<Scalar> z = soft_dmax(-b[t], a[t], f.inv_tau);
    ga[t] += g[t] * (-w.x * u.x + w.y * z.y);
    gb[t] += g[t] * (w.x * u.y - w.y * z.x);
  }
}

// The recursions over time as scans by recursive doubling: after passes with strides 1, 2, 4
// and 8, each entry combines the 16 steps from it upwards, and one chain over rows of 16 steps
// (16 independent lanes, dependence distance 16) finishes. Every pass is a loop the compiler
// vectorises. Scratch arrays hold a block's n steps rounded up to whole rows, plus one row: the
// entries from n on hold the value entering the block from above.
inline constexpr std::size_t scan_lanes = 16;
template <class Scalar>
using scan_array = std::array<Scalar, soft_block<Scalar> + 2 * scan_lanes>;

[[nodiscard]] constexpr std::size_t scan_rows_end(std::size_t n) noexcept {
  return (n + scan_lanes - 1) / scan_lanes * scan_lanes;
}

// One doubling pass: (c, d)(j) ∘= (c, d)(j + S), reading ahead, so in place in ascending j.
template <std::size_t S, class Scalar>
inline void linear_doubling(Scalar* c, Scalar* d, std::size_t N) noexcept {
  for (std::size_t j = 0; j < N; ++j) c[j] += d[j] * c[j + S], d[j] *= d[j + S];
}
template <std::size_t S, class Scalar>
inline void max_doubling(Scalar* m, std::size_t N) noexcept {
  for (std::size_t j = 0; j < N; ++j) m[j] = m[j] < m[j + S] ? m[j + S] : m[j];
}

// x(j) = c(j) + d(j)·x(j+1) for j = n−1 … 0 from x(n) = x_in: c becomes x, d is overwritten.
// Returns x(0). The terms are those of the sequential recursion, summed in another order.
template <class Scalar>
Scalar suffix_linear_scan(scan_array<Scalar>& c, scan_array<Scalar>& d, std::size_t n,
                          Scalar x_in) noexcept {
  const std::size_t N = scan_rows_end(n);
  std::fill(c.begin() + n, c.begin() + N + scan_lanes, x_in);
  std::fill(d.begin() + n, d.begin() + N + scan_lanes, Scalar(0));
  linear_doubling<1>(c.data(), d.data(), N);
  linear_doubling<2>(c.data(), d.data(), N);
  linear_doubling<4>(c.data(), d.data(), N);
  linear_doubling<8>(c.data(), d.data(), N);
  // Row by row with the row above in registers (this form, new row then copy, is vectorised as
  // whole rows; a store and reload per row would add its latency to the chain).
  std::array<Scalar, scan_lanes> x, y;
  x.fill(x_in);
  for (std::size_t r = N; r > 0;) {
    r -= scan_lanes;
    for (std::size_t l = 0; l < scan_lanes; ++l) y[l] = c[r + l] + d[r + l] * x[l];
    x = y;
    for (std::size_t l = 0; l < scan_lanes; ++l) c[r + l] = y[l];
  }
  return c[0];
}

// e(j) = max(m(j), e(j+1)) for j = n−1 … 0 from e(n) = e_in, m given in m[0, n) and
// overwritten. Max is associative, so e is exactly the sequential result.
template <class Scalar>
void suffix_max_scan(scan_array<Scalar>& e, scan_array<Scalar>& m, std::size_t n,
                     Scalar e_in) noexcept {
  const std::size_t N = scan_rows_end(n);
  std::fill(m.begin() + n, m.begin() + N + scan_lanes, e_in);
  std::fill(e.begin() + n, e.begin() + N + scan_lanes, e_in);
  max_doubling<1>(m.data(), N);
  max_doubling<2>(m.data(), N);
  max_doubling<4>(m.data(), N);
  max_doubling<8>(m.data(), N);
  for (std::size_t j = N; j-- > 0;) e[j] = m[j] < e[j + scan_lanes] ? e[j + scan_lanes] : m[j];
}

// F (σ = 1) and G (σ = −1): v(t) = σ·smax(σ·a(t), σ·v(t+1)), v(T) = end. In σ-space, with the
// exact value e(t) = max(a(t), e(t+1)) and W(t) = e^{(v(t) − e(t))/τ}:
//   W(t) = c(t) + d(t)·W(t+1), W(T) = 1, where one of c, d is 1 and the other e^{−|a − e'|/τ},
// so W lies in [1, T + 1] and v = e + τ·log W is exact where e is infinite.
template <class Scalar>
void soft_eventually_pass(Scalar* v, const Scalar* a, std::size_t T, Scalar end, Scalar sigma,
                          soft_temperature<Scalar> f) noexcept {
  scan_array<Scalar> e, c, d;
  Scalar e_next = sigma * end, w_next = 1;
  for (std::size_t t1 = T; t1 > 0;) {
    const std::size_t t0 = t1 > soft_block<Scalar> ? t1 - soft_block<Scalar> : 0, n = t1 - t0;
    const Scalar* x = a + t0;
    for (std::size_t j = 0; j < n; ++j) c[j] = sigma * x[j];
    suffix_max_scan(e, c, n, e_next);
    for (std::size_t j = 0; j < n; ++j) {
      const Scalar xj = sigma * x[j];
      const Scalar q = soft_gap(xj, e[j + 1], f.inv_tau);
      c[j] = select(xj >= e[j + 1], Scalar(1), q);
      d[j] = select(xj >= e[j + 1], q, Scalar(1));
    }
    w_next = suffix_linear_scan(c, d, n, w_next);
    e_next = e[0];
    // τ·log W is finite, so a 0 factor keeps e where e is infinite. (A select between e and
    // e + τ·log W would leave the log in a branch, which GCC does not vectorise.)
    for (std::size_t j = 0; j < n; ++j)
      v[t0 + j] = sigma * (e[j] + select(is_finite(e[j]), f.tau, Scalar(0)) * soft_log(c[j]));
    t1 = t0;
  }
}

// Clamp maps x ↦ max(lo, min(hi, x)) composed by doubling: a clamp of a clamp is the clamp
// with clamped ends, so this is exact.
template <std::size_t S, class Scalar>
inline void clamp_doubling(Scalar* lo, Scalar* hi, std::size_t N) noexcept {
  for (std::size_t j = 0; j < N; ++j) {
    const Scalar l = lo[j], h = hi[j], l2 = lo[j + S], h2 = hi[j + S];
    const Scalar ml = l2 < h ? l2 : h, mh = h2 < h ? h2 : h;
    lo[j] = l < ml ? ml : l;
    hi[j] = l < mh ? mh : l;
  }
}

// e(j) = max(b(j), min(a(j), e(j+1))) for j = n−1 … 0 from e(n) = e_in, given as clamps
// lo = b, hi = max(a, b) in lo[0, n), hi[0, n) (both overwritten).
template <class Scalar>
void suffix_clamp_scan(scan_array<Scalar>& e, scan_array<Scalar>& lo, scan_array<Scalar>& hi,
                       std::size_t n, Scalar e_in) noexcept {
  const std::size_t N = scan_rows_end(n);
  std::fill(lo.begin() + n, lo.begin() + N + scan_lanes, e_in);
  std::fill(hi.begin() + n, hi.begin() + N + scan_lanes, e_in);
  std::fill(e.begin() + n, e.begin() + N + scan_lanes, e_in);
  clamp_doubling<1>(lo.data(), hi.data(), N);
  clamp_doubling<2>(lo.data(), hi.data(), N);
  clamp_doubling<4>(lo.data(), hi.data(), N);
  clamp_doubling<8>(lo.data(), hi.data(), N);
  for (std::size_t j = N; j-- > 0;) {
    const Scalar x = e[j + scan_lanes], m = x < hi[j] ? x : hi[j];
    e[j] = lo[j] < m ? m : lo[j];
  }
}

// Möbius maps W' ↦ (p·W' + q)/(r·W' + u) with nonnegative entries, kept scaled to r + u = 1:
// composed by doubling, every entry is a sum of products of nonnegative numbers, so nothing
// cancels, and the scaling keeps them bounded (docs/robustness.md). One object, so that the
// compiler sees the four arrays do not overlap.
template <class Scalar>
struct mobius_scratch {
  scan_array<Scalar> p, q, r, u;
};

template <std::size_t S, class Scalar>
inline void mobius_doubling(mobius_scratch<Scalar>& m, std::size_t N) noexcept {
  for (std::size_t j = 0; j < N; ++j) {
    const Scalar p1 = m.p[j], q1 = m.q[j], r1 = m.r[j], u1 = m.u[j];
    const Scalar p2 = m.p[j + S], q2 = m.q[j + S], r2 = m.r[j + S], u2 = m.u[j + S];
    const Scalar r = r1 * p2 + u1 * r2, u = r1 * q2 + u1 * u2, k = 1 / (r + u);
    m.p[j] = (p1 * p2 + q1 * r2) * k;
    m.q[j] = (p1 * q2 + q1 * u2) * k;
    m.r[j] = r * k;
    m.u[j] = u * k;
  }
}

// W(j) = (p·W(j+1) + q)/(r·W(j+1) + u) for j = n−1 … 0 from W(n) = w_in; W goes to m.q.
template <class Scalar>
Scalar suffix_mobius_scan(mobius_scratch<Scalar>& m, std::size_t n, Scalar w_in) noexcept {
  const std::size_t N = scan_rows_end(n);
  std::fill(m.p.begin() + n, m.p.begin() + N + scan_lanes, Scalar(0));
  std::fill(m.q.begin() + n, m.q.begin() + N + scan_lanes, w_in);
  std::fill(m.r.begin() + n, m.r.begin() + N + scan_lanes, Scalar(0));
  std::fill(m.u.begin() + n, m.u.begin() + N + scan_lanes, Scalar(1));
  mobius_doubling<1>(m, N);
  mobius_doubling<2>(m, N);
  mobius_doubling<4>(m, N);
  mobius_doubling<8>(m, N);
  for (std::size_t j = N; j-- > 0;) {
    const Scalar w = m.q[j + scan_lanes];
    m.q[j] = (m.p[j] * w + m.q[j]) / (m.r[j] * w + m.u[j]);
  }
  return m.q[0];
}

// U, W (σ = 1) and R (σ = −1): v(t) = σ·smax(σ·b, smin(σ·a, σ·v(t+1))), v(T) = end. With
// the exact e(t) = max(b, min(a, e(t+1))) and W(t) = e^{(v(t) − e(t))/τ}, in σ-space:
//   W(t) = β + x/(α·x + 1), x = γ·W(t+1),  W(T) = 1,
// α = e^{(e − a)/τ}, β = e^{(b − e)/τ} ≤ 1, γ = e^{(e' − e)/τ}; W lies in [1/(T+1), T+1].
// That is the Möbius map W(t+1) ↦ ((βα + 1)γ·W(t+1) + β)/(αγ·W(t+1) + 1).
template <class Scalar>
void soft_until_pass(Scalar* v, const Scalar* a, const Scalar* b, std::size_t T, Scalar end,
                     Scalar sigma, soft_temperature<Scalar> f) noexcept {
  scan_array<Scalar> e;
  mobius_scratch<Scalar> m;
  constexpr Scalar cap = soft_cap<Scalar>;
  Scalar e_next = sigma * end, w_next = 1;
  for (std::size_t t1 = T; t1 > 0;) {
    const std::size_t t0 = t1 > soft_block<Scalar> ? t1 - soft_block<Scalar> : 0, n = t1 - t0;
    const Scalar *xa = a + t0, *xb = b + t0;
    for (std::size_t j = 0; j < n; ++j) {
      const Scalar aj = sigma * xa[j], bj = sigma * xb[j];
      m.p[j] = bj, m.q[j] = aj < bj ? bj : aj;
    }
    suffix_clamp_scan(e, m.p, m.q, n, e_next);
    for (std::size_t j = 0; j < n; ++j) {
      const Scalar aj = sigma * xa[j], bj = sigma * xb[j], ej = e[j];
      // Where e is infinite, W = 1: β = 1 and x = 0. soft_exp is finite (NaN gives 0), so
      // masks by arithmetic rather than selects of its result (see soft_eventually_pass).
      const Scalar on = select(is_finite(ej), Scalar(1), Scalar(0)), off = 1 - on;
      const Scalar alpha = on * soft_exp((ej - aj) * f.inv_tau, cap) + off;
      const Scalar beta = on * soft_exp((bj - ej) * f.inv_tau) + off;
      const Scalar gamma = on * soft_exp((e[j + 1] - ej) * f.inv_tau, cap);
      const Scalar ag = alpha * gamma, k = 1 / (ag + 1);
      m.p[j] = (beta * alpha + 1) * gamma * k;
      m.q[j] = beta * k;
      m.r[j] = ag * k;
      m.u[j] = k;
    }
    w_next = suffix_mobius_scan(m, n, w_next);
    e_next = e[0];
    for (std::size_t j = 0; j < n; ++j)
      v[t0 + j] = sigma * (e[j] + select(is_finite(e[j]), f.tau, Scalar(0)) * soft_log(m.q[j]));
    t1 = t0;
  }
}

// The backward passes take one block of n ≤ soft_block steps at a time, in increasing t: the
// adjoint g of the block, the values v of the block and `next`, the value after it (v(t0 + n),
// or the end value), and `carry`, what the recursion passes from the previous block's last step
// to this block's first (0 at the start), updated for the next block.

// Adjoints of soft_eventually_pass: ga(t) += G(t)·w(t) with w the weight of a(t) in
// smax(a(t), v(t+1)), and G(t+1) = g(t+1) + G(t)·(1 − w(t)). G runs forward in t, so the block
// is stored reversed (entry n−1−j for step j) for the suffix scan: d(n−1−j) = 1 − w(j − 1)
// multiplies G(j − 1), and d(n−1) = 1 takes in the carry.
template <class Scalar>
void soft_eventually_backward(const Scalar* g, Scalar* ga, const Scalar* a, const Scalar* v,
                              std::size_t n, Scalar next, Scalar sigma, Scalar inv_tau,
                              Scalar& carry) noexcept {
  std::array<Scalar, soft_block<Scalar>> wa;
  scan_array<Scalar> c, d;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const weights<Scalar> w = soft_dmax(sigma * a[j], sigma * v[j + 1], inv_tau);
    wa[j] = w.x, d[n - 2 - j] = w.y;
  }
  const weights<Scalar> last = soft_dmax(sigma * a[n - 1], sigma * next, inv_tau);
  wa[n - 1] = last.x;
  d[n - 1] = 1;
  for (std::size_t j = 0; j < n; ++j) c[n - 1 - j] = g[j];
  carry = suffix_linear_scan(c, d, n, carry) * last.y;
  for (std::size_t j = 0; j < n; ++j) ga[j] += c[n - 1 - j] * wa[j];
}

// Adjoints of soft_until_pass: with i = smin(a, v(t+1)), wb and 1 − wb the weights of b and i
// in smax(b, i), wa and 1 − wa those of a and v(t+1) in i; G(t+1) = g(t+1) + G(t)·(1 − wb)·
// (1 − wa), reversed as above. until_weights gives ∂v/∂b, ∂v/∂a and ∂v/∂v(t+1) in σ-space.
template <class Scalar>
struct until_weights {
  Scalar b, a, next;
};
template <class Scalar>
[[nodiscard]] LTLDIFF_SOFT_INLINE until_weights<Scalar> soft_until_weights(
    Scalar a, Scalar b, Scalar next, soft_temperature<Scalar> f) noexcept {
  const Scalar inner = -soft_max(-a, -next, f);
  const weights<Scalar> wb = soft_dmax(b, inner, f.inv_tau);
  const weights<Scalar> wa = soft_dmax(-a, -next, f.inv_tau);
  return {wb.x, wb.y * wa.x, wb.y * wa.y};
}

template <class Scalar>
void soft_until_backward(const Scalar* g, Scalar* ga, Scalar* gb, const Scalar* a, const Scalar* b,
                         const Scalar* v, std::size_t n, Scalar next, Scalar sigma,
                         soft_temperature<Scalar> f, Scalar& carry) noexcept {
  std::array<Scalar, soft_block<Scalar>> kb, ka;
  scan_array<Scalar> c, d;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const until_weights<Scalar> w =
        soft_until_weights(sigma * a[j], sigma * b[j], sigma * v[j + 1], f);
    kb[j] = w.b, ka[j] = w.a, d[n - 2 - j] = w.next;
  }
  const until_weights<Scalar> last =
      soft_until_weights(sigma * a[n - 1], sigma * b[n - 1], sigma * next, f);
  kb[n - 1] = last.b, ka[n - 1] = last.a;
  d[n - 1] = 1;
  for (std::size_t j = 0; j < n; ++j) c[n - 1 - j] = g[j];
  carry = suffix_linear_scan(c, d, n, carry) * last.next;
  for (std::size_t j = 0; j < n; ++j) {
    const Scalar gj = c[n - 1 - j];
    gb[j] += gj * kb[j];
    ga[j] += gj * ka[j];
  }
}

}  // namespace ltldiff::ltlf::detail

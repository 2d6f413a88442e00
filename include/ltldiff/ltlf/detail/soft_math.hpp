// ltldiff/ltlf/detail/soft_math.hpp — exp, log and log1p for float and double as branch-free
// inline functions, so that loops applying them to arrays vectorise (calls to std::exp and
// std::log1p do not, short of -ffast-math). Accurate to a few ulp on the ranges stated.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

// The element functions below must be inlined into the loops that call them, or those loops
// do not vectorise; GCC's heuristics leave the double versions out of line otherwise.
#if defined(__GNUC__) || defined(__clang__)
#define LTLDIFF_SOFT_INLINE [[gnu::always_inline]] inline
#else
#define LTLDIFF_SOFT_INLINE inline
#endif

namespace ltldiff::ltlf::detail {

// Per-scalar constants. exp: Cody–Waite reduction x = n·ln2 + r, |r| ≤ ln2/2 (ln2_hi has few
// enough bits that n·ln2_hi is exact), then the Taylor polynomial of e^r (first dropped term
// < 2^-27 for float, 2^-57 for double). log: x = 2^k·f, f in [√½, √2), log f = 2·atanh(s) with
// s = (f − 1)/(f + 1), |s| ≤ 0.1716, as a series in s² (first dropped term < 2^-28, 2^-55).
template <class Scalar>
struct soft_math_traits;

template <>
struct soft_math_traits<float> {
  using bits = std::int32_t;
  static constexpr int mantissa_bits = 23;
  static constexpr bits exponent_bias = 127;
  // Below exp_lo the result is 0 (true value < 1.7e-38); above exp_hi it is exp(exp_hi).
  static constexpr float exp_lo = -87.0f, exp_hi = 88.0f;
  static constexpr float log2e = 1.44269504f;
  static constexpr float ln2_hi = 0.693115234375f, ln2_lo = 3.19461833e-05f;
  static constexpr float round_shift = 12582912.0f;  // 1.5·2^23: x + it rounds x to an integer
  static constexpr std::array<float, 8> exp_taylor{1.0f / 5040, 1.0f / 720, 1.0f / 120, 1.0f / 24,
                                                   1.0f / 6,    1.0f / 2,   1.0f,       1.0f};
  static constexpr std::array<float, 5> atanh_series{1.0f / 9, 1.0f / 7, 1.0f / 5, 1.0f / 3, 1.0f};
};

template <>
struct soft_math_traits<double> {
  using bits = std::int64_t;
  static constexpr int mantissa_bits = 52;
  static constexpr bits exponent_bias = 1023;
  static constexpr double exp_lo = -708.0, exp_hi = 709.0;
  static constexpr double log2e = 1.4426950408889634;
  static constexpr double ln2_hi = 0.69314718036912381649017333984375,
                          ln2_lo = 1.9082149292705877e-10;
  static constexpr double round_shift = 6755399441055744.0;  // 1.5·2^52
  static constexpr std::array<double, 14> exp_taylor{1.0 / 6227020800,
                                                     1.0 / 479001600,
                                                     1.0 / 39916800,
                                                     1.0 / 3628800,
                                                     1.0 / 362880,
                                                     1.0 / 40320,
                                                     1.0 / 5040,
                                                     1.0 / 720,
                                                     1.0 / 120,
                                                     1.0 / 24,
                                                     1.0 / 6,
                                                     1.0 / 2,
                                                     1.0,
                                                     1.0};
  static constexpr std::array<double, 10> atanh_series{
      1.0 / 19, 1.0 / 17, 1.0 / 15, 1.0 / 13, 1.0 / 11, 1.0 / 9, 1.0 / 7, 1.0 / 5, 1.0 / 3, 1.0};
};

// c ? a : b through integer masks. GCC (12, with the default -ftrapping-math) moves arithmetic
// that follows a floating-point select into the select's arms, then will not if-convert them,
// and the whole loop stays scalar on SSE2 and AVX2; integer masks do not get that treatment.
template <class Scalar>
[[nodiscard]] LTLDIFF_SOFT_INLINE Scalar select(bool c, Scalar a, Scalar b) noexcept {
  using bits = typename soft_math_traits<Scalar>::bits;
  const bits m = -static_cast<bits>(c);
  return std::bit_cast<Scalar>((m & std::bit_cast<bits>(a)) | (~m & std::bit_cast<bits>(b)));
}

// Coefficients from the highest degree down. Unrolled by a fold, not a loop: some compilers
// leave a short inner loop in place, and then do not vectorise the loop around it.
template <class Scalar, std::size_t N, std::size_t... I>
[[nodiscard]] LTLDIFF_SOFT_INLINE Scalar horner(Scalar x, const std::array<Scalar, N>& c,
                                                std::index_sequence<I...>) noexcept {
  Scalar p = c[0];
  ((p = p * x + c[I + 1]), ...);
  return p;
}
template <class Scalar, std::size_t N>
[[nodiscard]] LTLDIFF_SOFT_INLINE Scalar horner(Scalar x, const std::array<Scalar, N>& c) noexcept {
  return horner(x, c, std::make_index_sequence<N - 1>());
}

// e^min(x, hi) for hi ≤ exp_hi; 0 below exp_lo and for NaN (callers pass −∞ or NaN for "no
// contribution"). The cap is a parameter because GCC turns a select before this one into a
// branch, and stops vectorising.
template <class Scalar>
[[nodiscard]] LTLDIFF_SOFT_INLINE Scalar
soft_exp(Scalar x, Scalar hi = soft_math_traits<Scalar>::exp_hi) noexcept {
  using traits = soft_math_traits<Scalar>;
  using bits = typename traits::bits;
  const bool keep = x >= traits::exp_lo;                                 // false for NaN
  const Scalar y = select(keep, select(x < hi, x, hi), traits::exp_lo);  // integer math in range
  const Scalar shifted = y * traits::log2e + traits::round_shift;
  const Scalar n = shifted - traits::round_shift;
  const bits k = std::bit_cast<bits>(shifted) - std::bit_cast<bits>(traits::round_shift);
  const Scalar r = (y - n * traits::ln2_hi) - n * traits::ln2_lo;
  const Scalar scale = std::bit_cast<Scalar>((k + traits::exponent_bias) << traits::mantissa_bits);
  return select(keep, horner(r, traits::exp_taylor) * scale, Scalar(0));
}

// k·ln 2 + 2·atanh(s), the common tail of log and log1p.
template <class Scalar>
[[nodiscard]] LTLDIFF_SOFT_INLINE Scalar soft_log_tail(Scalar k, Scalar s) noexcept {
  using traits = soft_math_traits<Scalar>;
  const Scalar p = 2 * s * horner(s * s, traits::atanh_series);
  return k * traits::ln2_hi + (k * traits::ln2_lo + p);
}

// log x for finite positive normal x (the callers' values lie in [1/(T+1), T+1]).
template <class Scalar>
[[nodiscard]] LTLDIFF_SOFT_INLINE Scalar soft_log(Scalar x) noexcept {
  using traits = soft_math_traits<Scalar>;
  using bits = typename traits::bits;
  constexpr Scalar sqrt_half = Scalar(0.70710678118654752440);
  constexpr int mb = traits::mantissa_bits;
  constexpr bits mantissa_mask = (bits(1) << mb) - 1;
  // Subtracting √½'s bits borrows from the exponent exactly when the mantissa is below √2,
  // so k and f come out with x = 2^k·f, f in [√½, √2). The bias added keeps the difference
  // positive, so that a logical shift gives k + bias, and 2^mb + (k + bias) is read as a float:
  // no arithmetic shift or integer conversion, which SSE2 and AVX2 lack for 64 bits.
  constexpr bits two_mb = std::bit_cast<bits>(Scalar(bits(1) << mb));
  const bits shifted =
      std::bit_cast<bits>(x) - std::bit_cast<bits>(sqrt_half) + (traits::exponent_bias << mb);
  const bits k_biased = static_cast<bits>(static_cast<std::make_unsigned_t<bits>>(shifted) >> mb);
  const Scalar k = std::bit_cast<Scalar>(two_mb | k_biased) -
                   (Scalar(bits(1) << mb) + Scalar(traits::exponent_bias));
  const Scalar f =
      std::bit_cast<Scalar>((shifted & mantissa_mask) + std::bit_cast<bits>(sqrt_half));
  const Scalar s = (f - 1) / (f + 1);  // f − 1 is exact (Sterbenz)
  return soft_log_tail(k, s);
}

// log(1 + z) for z in [0, 1]: 1 + z = 2^k·f with k = 0 or 1, and s computed from z directly so
// that small z keep their relative accuracy.
template <class Scalar>
[[nodiscard]] LTLDIFF_SOFT_INLINE Scalar soft_log1p(Scalar z) noexcept {
  constexpr Scalar sqrt2_minus_1 = Scalar(0.41421356237309504880);
  const Scalar k = select(z > sqrt2_minus_1, Scalar(1), Scalar(0));  // 1 + z = 2^k·f
  return soft_log_tail(k, (z - k) / (z + (2 + k)));
}

}  // namespace ltldiff::ltlf::detail

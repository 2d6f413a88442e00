// ltldiff/arm/detail/sincos.hpp — sine and cosine of a joint angle together, branch-free, for
// the kinematics' inner loop: a quarter-turn reduction and Taylor polynomials on [−π/4, π/4].
// Written for joint angles, |x| ≤ sincos_range (1000 rad): beyond it the quarter-turn
// reduction would lose digits, and for NaN or ±inf k would not fit an integer, so callers
// check the range first (forward_pass does, once for all joints) and use std::sin and
// std::cos outside it. Calling std::sin and std::cos for 7 joints costs ~95 ns here, more than the
// rest of FK and the Jacobian together; this costs a fraction, and loops of it vectorise.
#pragma once

#include <cassert>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace ltldiff::arm::detail {

// Taylor coefficients (−1)^k / (2k+1)! and (−1)^k / (2k)!. On |r| ≤ π/4 the first omitted
// terms, r^17/17! < 5e-17 and r^18/18! < 3e-18, are below half an ulp of the results.
inline constexpr double sin_taylor[] = {
    1.0,          -1.0 / 6,        1.0 / 120,        -1.0 / 5040,
    1.0 / 362880, -1.0 / 39916800, 1.0 / 6227020800, -1.0 / 1307674368000,
};
inline constexpr double cos_taylor[] = {
    1.0,
    -1.0 / 2,
    1.0 / 24,
    -1.0 / 720,
    1.0 / 40320,
    -1.0 / 3628800,
    1.0 / 479001600,
    -1.0 / 87178291200,
    1.0 / 20922789888000,
};

// s = sin x, c = cos x, within 2e-15 of std::sin and std::cos for |x| ≤ 20 in double (tests/arm/
// kinematics.cpp). Scalar is float or double; float uses the first terms only.
inline constexpr double sincos_range = 1000;

// Precondition: |x| ≤ sincos_range (so not NaN).
template <class Scalar>
inline void sincos(Scalar x, Scalar& s, Scalar& c) noexcept {
  assert(std::abs(x) <= Scalar(sincos_range));
  constexpr double half_pi = std::numbers::pi / 2;
  // π/2 in two parts: the double nearest to it, and π/2 minus that double, so that
  // r = x − k π/2 keeps ~1e-16 absolute accuracy for the small k of joint angles.
  constexpr Scalar pio2_hi = Scalar(half_pi);
  constexpr Scalar pio2_lo = Scalar(6.123233995736766e-17 + (half_pi - double(pio2_hi)));
  // Rounding to the nearest quarter turn by the 1.5·2^p trick (p the mantissa width), which
  // compiles to adds rather than a call and gives k in the low bits.
  constexpr Scalar shifter = sizeof(Scalar) == 8 ? Scalar(6755399441055744.0) : Scalar(12582912.0f);
  const Scalar shifted = x * Scalar(2 / std::numbers::pi) + shifter;
  const Scalar kf = shifted - shifter;
  const auto k = static_cast<std::int64_t>(kf);
  const Scalar r = (x - kf * pio2_hi) - kf * pio2_lo;
  const Scalar r2 = r * r;
  // Float stops where the next term is below its precision (r^11/11!, r^12/12! < 2e-9 on
  // |r| ≤ π/4); double takes every coefficient.
  constexpr int sin_terms = sizeof(Scalar) == 4 ? 5 : 8;
  constexpr int cos_terms = sizeof(Scalar) == 4 ? 6 : 9;
  Scalar ps = Scalar(sin_taylor[sin_terms - 1]);
  for (int i = sin_terms - 2; i >= 0; --i) ps = ps * r2 + Scalar(sin_taylor[i]);
  Scalar pc = Scalar(cos_taylor[cos_terms - 1]);
  for (int i = cos_terms - 2; i >= 0; --i) pc = pc * r2 + Scalar(cos_taylor[i]);
  ps *= r;
  // Quadrant k mod 4: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s).
  const bool odd = (k & 1) != 0;
  const Scalar a = odd ? pc : ps;
  const Scalar b = odd ? ps : pc;
  s = (k & 2) != 0 ? -a : a;
  c = ((k + 1) & 2) != 0 ? -b : b;
}

}  // namespace ltldiff::arm::detail

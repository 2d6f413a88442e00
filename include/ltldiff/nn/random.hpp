// ltldiff/nn/random.hpp — standard-normal noise in bulk from a caller's engine: the engine's
// bits become uniforms, and Box–Muller runs over whole arrays (Eigen's vectorised log, sqrt,
// sin and cos), an order of magnitude faster than std::normal_distribution per number.
#pragma once

#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <type_traits>

#include <Eigen/Core>

#include "ltldiff/nn/fwd.hpp"

namespace ltldiff::nn {

namespace detail {

// 64 random bits from any uniform random bit generator; full-range 64- and 32-bit engines
// (mt19937_64, mt19937, ...) take one and two calls.
template <class Engine>
[[nodiscard]] std::uint64_t bits64(Engine& e) {
  using R = typename Engine::result_type;
  if constexpr (Engine::min() == 0 && Engine::max() == std::numeric_limits<std::uint64_t>::max()) {
    return static_cast<std::uint64_t>(e());
  } else if constexpr (Engine::min() == 0 &&
                       Engine::max() == std::numeric_limits<std::uint32_t>::max()) {
    const auto hi = static_cast<std::uint64_t>(static_cast<R>(e()));
    return (hi << 32) | static_cast<std::uint64_t>(e());
  } else {
    return std::uniform_int_distribution<std::uint64_t>()(e);
  }
}

}  // namespace detail

// Invariant: the buffers only cache storage; every value written depends on the engine alone,
// so the same engine state gives the same numbers bit for bit.
template <class Scalar>
class normal_generator {
 public:
  using array = Eigen::Array<Scalar, Eigen::Dynamic, 1>;

  // Fills `out` (any writable dense Eigen expression of this scalar) with independent N(0, 1)
  // values, in the order of its plain storage (column by column for column-major).
  template <class Engine, class Derived>
  void fill(Engine& engine, Eigen::DenseBase<Derived>& out) {
    static_assert(std::is_same_v<typename Derived::Scalar, Scalar>);
    const Eigen::Index n = out.size();
    const Eigen::Index h = (n + 1) / 2;
    u1_.resize(h);
    u2_.resize(h);
    draw_uniforms(engine, h);
    // Box–Muller: r = sqrt(−2 ln u1), θ = 2π u2 − π; the pair (r cos θ, r sin θ).
    radius_ = (Scalar(-2) * u1_.log()).sqrt();
    u2_ = u2_ * Scalar(2 * std::numbers::pi) - Scalar(std::numbers::pi);
    values_.resize(n);
    values_.head(h) = radius_ * u2_.cos();
    values_.tail(n - h) = radius_.head(n - h) * u2_.head(n - h).sin();
    using plain = typename Derived::PlainObject;
    out.derived() = Eigen::Map<const plain>(values_.data(), out.rows(), out.cols());
  }
  template <class Engine, class Derived>
  void fill(Engine& engine, Eigen::DenseBase<Derived>&& out) {
    fill(engine, out);
  }

 private:
  // Uniforms strictly inside (0, 1): (k + 1/2) / 2^bits with k < 2^bits and bits one less than
  // the mantissa, so k + 1/2 is exact, the largest value is 1 − 2^−(bits+1) and ln u1 is finite.
  template <class Engine>
  void draw_uniforms(Engine& engine, Eigen::Index h) {
    if constexpr (std::is_same_v<Scalar, float>) {
      constexpr float scale = 1.0f / 8388608.0f;  // 2^-23: two 23-bit uniforms per 64 bits
      for (Eigen::Index i = 0; i < h; ++i) {
        const std::uint64_t w = detail::bits64(engine);
        u1_[i] = (static_cast<float>(w >> 41) + 0.5f) * scale;
        u2_[i] = (static_cast<float>((w >> 18) & 0x7FFFFFu) + 0.5f) * scale;
      }
    } else {
      constexpr double scale = 1.0 / 4503599627370496.0;  // 2^-52
      for (Eigen::Index i = 0; i < h; ++i) {
        u1_[i] = Scalar((static_cast<double>(detail::bits64(engine) >> 12) + 0.5) * scale);
        u2_[i] = Scalar((static_cast<double>(detail::bits64(engine) >> 12) + 0.5) * scale);
      }
    }
  }

  array u1_, u2_, radius_, values_;
};

}  // namespace ltldiff::nn

// ltldiff/nn/activation.hpp — element-wise activations and their derivatives, vectorised over
// whole Eigen arrays with no per-element branches; Mish (the networks' activation) and SiLU run
// one exp per element, forward and backward, on contiguous data (plain matrices, columns).
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "ltldiff/error.hpp"
#include "ltldiff/nn/constants.hpp"
#include "ltldiff/nn/fwd.hpp"

namespace ltldiff::nn {

enum class activation : std::uint8_t { identity, relu, silu, mish, tanh };

[[nodiscard]] constexpr std::string_view to_string(activation a) noexcept {
  switch (a) {
    case activation::identity:
      return "identity";
    case activation::relu:
      return "relu";
    case activation::silu:
      return "silu";
    case activation::mish:
      return "mish";
    case activation::tanh:
      return "tanh";
  }
  return "?";
}

[[nodiscard]] inline activation parse_activation(std::string_view name) {
  for (activation a : {activation::identity, activation::relu, activation::silu, activation::mish,
                       activation::tanh})
    if (to_string(a) == name) return a;
  throw error::create("unknown activation '" + std::string(name) +
                      "' (expected identity, relu, silu, mish or tanh)");
}

namespace detail {

// Entries per chunk of the contiguous paths: e^x and the terms derived from it stay in small
// buffers in L1 (an expression template would re-evaluate exp at each use of a shared term).
inline constexpr Eigen::Index activation_chunk = 64;

// The expression's entries are one contiguous run of scalars: a plain matrix or array, or a
// vector-shaped block or map of one with unit inner stride (a column of a column-major matrix).
template <class Derived>
[[nodiscard]] bool contiguous(const Eigen::DenseBase<Derived>& a) noexcept {
  if constexpr ((int(Derived::Flags) & Eigen::DirectAccessBit) != 0 &&
                Derived::InnerStrideAtCompileTime == 1) {
    const Derived& d = a.derived();
    return d.innerSize() <= 1 || d.outerSize() <= 1 || d.outerStride() == d.innerSize();
  } else {
    return false;
  }
}

}  // namespace detail

// h = act(a), in place.
template <class Derived>
void apply_activation(activation f, Eigen::DenseBase<Derived>& a) {
  using S = typename Derived::Scalar;
  auto&& x = a.derived().array();
  constexpr S clamp = constants<S>::exp_clamp;
  switch (f) {
    case activation::identity:
      return;
    case activation::relu:
      x = x.max(S(0));
      return;
    case activation::silu:
      x = x / (S(1) + (-x).min(constants<S>::exp_max).exp());
      return;
    case activation::mish: {
      // tanh(softplus(x)) = n / (n + 2) with n = e^x (e^x + 2): one exp, no log or tanh.
      // For x > clamp the ratio is 1 to working precision and mish(x) = x.
      if constexpr ((int(Derived::Flags) & Eigen::LvalueBit) != 0 &&
                    (int(Derived::Flags) & Eigen::DirectAccessBit) != 0) {
        if (detail::contiguous(a)) {
          // Chunks with e^x held in a register-sized buffer, so exp runs once per element.
          constexpr Eigen::Index chunk = detail::activation_chunk;
          S* p = a.derived().data();
          const Eigen::Index size = a.size();
          Eigen::Array<S, chunk, 1> buf;
          for (Eigen::Index i = 0; i < size; i += chunk) {
            const Eigen::Index m = std::min(chunk, size - i);
            Eigen::Map<Eigen::Array<S, Eigen::Dynamic, 1>> v(p + i, m);
            auto n = buf.head(m);
            n = v.min(clamp).exp();
            n = n * (n + S(2));
            v = v * n / (n + S(2));
          }
          return;
        }
      }
      auto e = x.min(clamp).exp();
      auto n = e * (e + S(2));
      x = x * n / (n + S(2));
      return;
    }
    case activation::tanh:
      x = x.tanh();
      return;
  }
}

template <class Derived>
void apply_activation(activation f, Eigen::DenseBase<Derived>&& a) {
  apply_activation(f, a);  // blocks and maps passed as temporaries
}

// d = d ⊙ act'(a): turns ∂L/∂h into ∂L/∂a given the pre-activation a. When both are contiguous
// (plain matrices, columns) silu and mish run in chunks with their exp evaluated once per entry.
// The formulas are the expression path's; without FMA the bits are too, with FMA the compiler
// may fuse different multiply-adds in the two (last-bit differences, tests/nn/training.cpp).
template <class DerivedA, class DerivedD>
void activation_backward(activation f, const Eigen::DenseBase<DerivedA>& pre,
                         Eigen::DenseBase<DerivedD>& d) {
  using S = typename DerivedA::Scalar;
  const auto& x = pre.derived().array();
  auto&& g = d.derived().array();
  constexpr S clamp = constants<S>::exp_clamp;
  constexpr bool direct = (int(DerivedA::Flags) & Eigen::DirectAccessBit) != 0 &&
                          (int(DerivedD::Flags) & Eigen::DirectAccessBit) != 0 &&
                          (int(DerivedD::Flags) & Eigen::LvalueBit) != 0;
  if constexpr (direct) {
    if ((f == activation::silu || f == activation::mish) && pre.size() == d.size() &&
        detail::contiguous(pre) && detail::contiguous(d)) {
      constexpr Eigen::Index chunk = detail::activation_chunk;
      using array = Eigen::Array<S, Eigen::Dynamic, 1>;
      const S* px = pre.derived().data();
      S* pg = d.derived().data();
      const Eigen::Index size = d.size();
      Eigen::Array<S, chunk, 1> buf_a, buf_b;
      for (Eigen::Index i = 0; i < size; i += chunk) {
        const Eigen::Index m = std::min(chunk, size - i);
        const Eigen::Map<const array> xv(px + i, m);
        Eigen::Map<array> gv(pg + i, m);
        auto a = buf_a.head(m);
        if (f == activation::silu) {
          a = S(1) / (S(1) + (-xv).min(constants<S>::exp_max).exp());  // σ(x)
          gv = gv * a * (S(1) + xv * (S(1) - a));
        } else {
          auto t = buf_b.head(m);
          a = xv.min(clamp).exp();  // e
          t = a * (a + S(2));       // n
          t = t / (t + S(2));       // tanh(softplus(x))
          a = a / (S(1) + a);       // σ(x)
          gv = gv * (t + xv * (S(1) - t * t) * a);
        }
      }
      return;
    }
  }
  switch (f) {
    case activation::identity:
      return;
    case activation::relu:
      g = (x > S(0)).select(g, S(0));
      return;
    case activation::silu: {
      auto s = S(1) / (S(1) + (-x).min(constants<S>::exp_max).exp());
      g = g * s * (S(1) + x * (S(1) - s));
      return;
    }
    case activation::mish: {
      // mish' = tanh(sp) + x · sech²(sp) · σ(x), sp = softplus(x); σ(x) = e / (1 + e).
      auto e = x.min(clamp).exp();
      auto n = e * (e + S(2));
      auto t = n / (n + S(2));
      auto sigma = e / (S(1) + e);
      g = g * (t + x * (S(1) - t * t) * sigma);
      return;
    }
    case activation::tanh: {
      auto t = x.tanh();
      g = g * (S(1) - t * t);
      return;
    }
  }
}

template <class DerivedA, class DerivedD>
void activation_backward(activation f, const Eigen::DenseBase<DerivedA>& pre,
                         Eigen::DenseBase<DerivedD>&& d) {
  activation_backward(f, pre, d);  // blocks and maps passed as temporaries
}

}  // namespace ltldiff::nn

// ltldiff/nn/activation.hpp — element-wise activations and their derivatives, vectorised over
// whole Eigen arrays with no per-element branches; Mish, the sampler's activation, runs one
// exp per element on plain matrices.
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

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
      if constexpr (std::is_base_of_v<Eigen::PlainObjectBase<Derived>, Derived>) {
        // Contiguous storage: chunks with e^x held in a register-sized buffer, so exp runs
        // once per element (an expression template would re-evaluate it at each use).
        constexpr Eigen::Index chunk = 64;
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
      } else {
        auto e = x.min(clamp).exp();
        auto n = e * (e + S(2));
        x = x * n / (n + S(2));
      }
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

// d = d ⊙ act'(a): turns ∂L/∂h into ∂L/∂a given the pre-activation a.
template <class DerivedA, class DerivedD>
void activation_backward(activation f, const Eigen::DenseBase<DerivedA>& pre,
                         Eigen::DenseBase<DerivedD>& d) {
  using S = typename DerivedA::Scalar;
  const auto& x = pre.derived().array();
  auto&& g = d.derived().array();
  constexpr S clamp = constants<S>::exp_clamp;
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

}  // namespace ltldiff::nn

// ltldiff/nn/time_embedding.hpp — sinusoidal embedding of a diffusion step, the Transformer's
// positional encoding (Vaswani et al.) in [sin ‖ cos] order:
// e(t) = [sin(t ω_0), …, sin(t ω_{h−1}), cos(t ω_0), …, cos(t ω_{h−1})], ω_k = 10000^(−k / h),
// h = dim / 2. (Ho et al.'s code uses the exponent k / (h − 1); diffusers' default is k / h.)
#pragma once

#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "ltldiff/error.hpp"

namespace ltldiff::nn {

// Writes e(t) into `out` (its size is the embedding dimension, even, ≥ 2).
template <class Derived>
void write_sinusoidal_embedding(double t, Eigen::MatrixBase<Derived> const& out_) {
  auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);  // Eigen's idiom for writable blocks
  const Eigen::Index dim = out.size();
  if (dim < 2 || dim % 2 != 0)
    throw dimension_error::create(
        "time embedding: dimension " + std::to_string(dim) + " is not even and positive", 2,
        static_cast<std::size_t>(dim));
  using S = typename Derived::Scalar;
  const Eigen::Index h = dim / 2;
  for (Eigen::Index k = 0; k < h; ++k) {
    const double w = std::exp(-std::log(10000.0) * static_cast<double>(k) / static_cast<double>(h));
    out(k) = S(std::sin(t * w));
    out(h + k) = S(std::cos(t * w));
  }
}

template <class Scalar = float>
[[nodiscard]] Eigen::Matrix<Scalar, Eigen::Dynamic, 1> sinusoidal_embedding(double t,
                                                                            std::size_t dim) {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> e(static_cast<Eigen::Index>(dim));
  write_sinusoidal_embedding(t, e);
  return e;
}

}  // namespace ltldiff::nn

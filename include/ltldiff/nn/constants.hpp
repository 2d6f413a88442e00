// ltldiff/nn/constants.hpp — per-scalar constants (float, double) shared by the nn and
// diffusion modules: where activations clamp exp(), and the smallest norm worth normalising.
#pragma once

namespace ltldiff::nn {

// Specialised for float and double only: a tolerance picked for one precision is wrong for
// another, so other scalars fail to compile rather than inherit one.
template <class Scalar>
struct constants;

template <>
struct constants<float> {
  // Above this, softplus(x) == x and tanh(softplus(x)) == 1 to working precision: Mish clamps
  // its exp() argument here so e^x (e^x + 2) never overflows.
  static constexpr float exp_clamp = 20.0f;
  // Largest argument exp() takes without overflowing (to +inf) in this type.
  static constexpr float exp_max = 80.0f;
  // Smallest norm a target gradient is normalised from; below it the direction is noise.
  static constexpr float tiny_norm = 1e-12f;
};

template <>
struct constants<double> {
  static constexpr double exp_clamp = 40.0;
  static constexpr double exp_max = 700.0;
  static constexpr double tiny_norm = 1e-30;
};

}  // namespace ltldiff::nn

// tests/arm/random_configuration.hpp — joint configurations drawn uniformly within a chain's
// limits, for the tests and the benchmark. 53 bits of the engine per joint, as the IK's
// restarts draw them, so a seed gives the same configurations with every standard library
// (std::uniform_real_distribution does not promise that).
#pragma once

#include <random>

#include <Eigen/Core>

#include "ltldiff/arm/chain.hpp"

namespace ltldiff::arm::test {

template <class Scalar, int N>
[[nodiscard]] Eigen::Matrix<Scalar, N, 1> random_configuration(const serial_chain<Scalar, N>& c,
                                                               std::mt19937_64& rng) {
  Eigen::Matrix<Scalar, N, 1> q;
  for (int i = 0; i < N; ++i) {
    const double u = static_cast<double>(rng() >> 11) * 0x1p-53;
    q[i] = c.lower()[i] + Scalar(u) * (c.upper()[i] - c.lower()[i]);
  }
  return q;
}

}  // namespace ltldiff::arm::test

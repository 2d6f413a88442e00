// ltldiff/arm/detail/uniform.hpp — uniform draws that are the same on every platform.
#pragma once

#include <random>

namespace ltldiff::arm::detail {

// 53 bits of the engine as a uniform in [0, 1): the same numbers on every standard library,
// which std::uniform_real_distribution does not promise.
[[nodiscard]] inline double unit_draw(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1p-53;
}

}  // namespace ltldiff::arm::detail

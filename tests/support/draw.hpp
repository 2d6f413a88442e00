// Random vectors drawn in a fixed order. A constructor's arguments are evaluated in an
// unspecified order — GCC right to left, clang left to right — so Vector3d(d(e), d(e), d(e))
// holds other numbers under each compiler. z is drawn first, as GCC did when the tests' seeds
// and tolerances were chosen.
#pragma once

#include <Eigen/Core>

namespace ltldiff::support {

template <class Distribution, class Engine>
Eigen::Vector3d draw_vector3(Distribution& d, Engine& e) {
  const double z = d(e), y = d(e), x = d(e);
  return {x, y, z};
}

}  // namespace ltldiff::support

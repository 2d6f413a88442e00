// tests/arm/naive_kinematics.hpp — the textbook reference the fused kinematics are checked
// (tests) and measured (benchmarks/arm.cpp) against: one 4×4 DH matrix per joint multiplied
// up, then a separate pass for the Jacobian.
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "ltldiff/arm/chain.hpp"

namespace ltldiff::arm::test {

template <class Scalar>
using matrix4 = Eigen::Matrix<Scalar, 4, 4>;

// Craig's modified DH link transform Rot_x(α) Trans_x(a) Rot_z(θ) Trans_z(d), written out
// (Craig, eq. 3.6). sin α and cos α are the chain's precomputed ones, as in the fused pass, so
// the two differ only in how they multiply (and in the fused pass's sin/cos of θ).
template <class Scalar>
[[nodiscard]] matrix4<Scalar> mdh_matrix(Scalar a, Scalar sa, Scalar ca, Scalar d, Scalar theta) {
  const Scalar ct = std::cos(theta), st = std::sin(theta);
  matrix4<Scalar> t;
  t << ct, -st, 0, a,                  //
      st * ca, ct * ca, -sa, -sa * d,  //
      st * sa, ct * sa, ca, ca * d,    //
      0, 0, 0, 1;
  return t;
}

template <class Scalar, int N>
struct naive_result {
  std::array<matrix4<Scalar>, N> links;
  matrix4<Scalar> flange;
  matrix4<Scalar> tcp;
  Eigen::Matrix<Scalar, 6, N> jacobian;  // at the flange
};

// Link frames by 4×4 products, then the flange Jacobian from the stored frames.
template <class Scalar, int N>
[[nodiscard]] naive_result<Scalar, N> naive_kinematics(const serial_chain<Scalar, N>& chain,
                                                       const Eigen::Matrix<Scalar, N, 1>& q) {
  naive_result<Scalar, N> r;
  matrix4<Scalar> t = matrix4<Scalar>::Identity();
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto& j = chain.joint(k);
    t = t * mdh_matrix(j.a, chain.sin_alpha(k), chain.cos_alpha(k), j.d, q[i] + j.theta_offset);
    r.links[static_cast<std::size_t>(i)] = t;
  }
  r.flange = t * chain.flange().matrix();
  r.tcp = t * chain.tool().matrix();
  const Eigen::Matrix<Scalar, 3, 1> p = r.flange.template topRightCorner<3, 1>();
  for (int i = 0; i < N; ++i) {
    const matrix4<Scalar>& l = r.links[static_cast<std::size_t>(i)];
    const Eigen::Matrix<Scalar, 3, 1> z = l.template block<3, 1>(0, 2);
    const Eigen::Matrix<Scalar, 3, 1> o = l.template block<3, 1>(0, 3);
    r.jacobian.template block<3, 1>(0, i) = z.cross(p - o);
    r.jacobian.template block<3, 1>(3, i) = z;
  }
  return r;
}

}  // namespace ltldiff::arm::test

// ltldiff/arm/kinematics.hpp — forward kinematics of a serial chain (every link frame, the
// flange and the TCP) and the 6×N geometric Jacobian, computed together in one pass.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "ltldiff/arm/chain.hpp"
#include "ltldiff/arm/detail/checks.hpp"
#include "ltldiff/arm/detail/sincos.hpp"
#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/fwd.hpp"

namespace ltldiff::arm {

// Where the Jacobian's linear rows take the velocity: the flange origin or the TCP.
enum class jacobian_point : std::uint8_t { flange, tcp };

// Poses in the chain's base frame: links[i] is frame i+1 of the DH table (the frame joint i+1
// turns, after its rotation), then the flange and the TCP.
template <class Scalar, int N>
struct chain_frames {
  std::array<frame<Scalar>, N> links;
  frame<Scalar> flange;
  frame<Scalar> tcp;
};

namespace detail {

// One pass over the joints. Frame i follows from frame i−1 by Rot_x(α) Trans_x(a) Rot_z(θ)
// Trans_z(d); written out, with c_k the columns of R_{i−1} and sα, cα precomputed:
//   R_{i−1} Rot_x(α) = [c0, cα c1 + sα c2, −sα c1 + cα c2] =: [c0, u, z]
//   R_i = [cθ c0 + sθ u, −sθ c0 + cθ u, z],  p_i = p_{i−1} + a c0 + d z
// 27 multiplications per joint instead of a 4×4 product (64) and no work on constant rows.
// Each joint axis z_i and origin p_i are kept for the Jacobian.
template <class Scalar, int N, class Derived>
void forward_pass(const serial_chain<Scalar, N>& chain, const Eigen::MatrixBase<Derived>& q,
                  chain_frames<Scalar, N>& out) {
  using vector3 = Eigen::Matrix<Scalar, 3, 1>;
  // Every sine and cosine first, in a loop of independent work the compiler can interleave:
  // the polynomial when every angle is in its range (one test for all joints, false for NaN),
  // else the standard library's.
  std::array<Scalar, N> theta, sin_theta, cos_theta;
  bool in_range = true;
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    theta[k] = Scalar(q[i]) + chain.joint(k).theta_offset;
    in_range = in_range && std::abs(theta[k]) <= Scalar(sincos_range);
  }
  if (in_range) {
    for (std::size_t k = 0; k < std::size_t(N); ++k) sincos(theta[k], sin_theta[k], cos_theta[k]);
  } else {
    for (std::size_t k = 0; k < std::size_t(N); ++k)
      sin_theta[k] = std::sin(theta[k]), cos_theta[k] = std::cos(theta[k]);
  }
  vector3 c0(1, 0, 0), c1(0, 1, 0), c2(0, 0, 1), p(0, 0, 0);
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const mdh_joint<Scalar>& j = chain.joint(k);
    const Scalar sa = chain.sin_alpha(k), ca = chain.cos_alpha(k);
    const Scalar st = sin_theta[k], ct = cos_theta[k];
    const vector3 u = ca * c1 + sa * c2;
    const vector3 z = ca * c2 - sa * c1;
    p += j.a * c0 + j.d * z;
    const vector3 x = ct * c0 + st * u;
    c1 = ct * u - st * c0;
    c0 = x;
    c2 = z;
    frame<Scalar>& f = out.links[k];
    f.rotation.col(0) = c0;
    f.rotation.col(1) = c1;
    f.rotation.col(2) = c2;
    f.translation = p;
  }
  const frame<Scalar>& last = out.links[static_cast<std::size_t>(N - 1)];
  out.flange = last * chain.flange();
  out.tcp = last * chain.tool();
}

}  // namespace detail

// Every link frame, the flange and the TCP at joint positions q (N entries; a dynamic vector
// of another size is a dimension_error). NaN in q gives NaN poses.
template <class Scalar, int N, class Derived>
void forward_kinematics(const serial_chain<Scalar, N>& chain, const Eigen::MatrixBase<Derived>& q,
                        chain_frames<Scalar, N>& out) {
  detail::check_size<N>("ltldiff::arm::forward_kinematics", q);
  detail::forward_pass(chain, q, out);
}

template <class Scalar, int N, class Derived>
[[nodiscard]] chain_frames<Scalar, N> forward_kinematics(const serial_chain<Scalar, N>& chain,
                                                         const Eigen::MatrixBase<Derived>& q) {
  chain_frames<Scalar, N> out;
  forward_kinematics(chain, q, out);
  return out;
}

// The TCP pose alone.
template <class Scalar, int N, class Derived>
[[nodiscard]] frame<Scalar> tcp_pose(const serial_chain<Scalar, N>& chain,
                                     const Eigen::MatrixBase<Derived>& q) {
  return forward_kinematics(chain, q).tcp;
}

// The frames and, in the same pass, the geometric Jacobian at `at` (flange or TCP origin) in
// the base frame: rows 0–2 the linear velocity of that point, rows 3–5 the angular velocity,
// column i the contribution of q̇_i, so [v; ω] = J q̇. Every joint is revolute: column i is
// [z_i × (p − p_i); z_i] with z_i and p_i the axis and origin of joint i's frame
// (Siciliano et al., "Robotics: Modelling, Planning and Control", §3.1.3).
template <class Scalar, int N, class Derived>
void forward_kinematics(const serial_chain<Scalar, N>& chain, const Eigen::MatrixBase<Derived>& q,
                        chain_frames<Scalar, N>& out, Eigen::Matrix<Scalar, 6, N>& jacobian,
                        jacobian_point at = jacobian_point::flange) {
  detail::check_size<N>("ltldiff::arm::forward_kinematics", q);
  detail::forward_pass(chain, q, out);
  const Eigen::Matrix<Scalar, 3, 1>& p =
      at == jacobian_point::flange ? out.flange.translation : out.tcp.translation;
  for (int i = 0; i < N; ++i) {
    const frame<Scalar>& f = out.links[static_cast<std::size_t>(i)];
    const auto z = f.rotation.col(2);
    jacobian.template block<3, 1>(0, i) = z.cross(p - f.translation);
    jacobian.template block<3, 1>(3, i) = z;
  }
}

}  // namespace ltldiff::arm

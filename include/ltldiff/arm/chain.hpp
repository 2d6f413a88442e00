// ltldiff/arm/chain.hpp — a serial chain of revolute joints in modified Denavit–Hartenberg form
// (Craig), with joint position and velocity limits, a flange and a tool centre point (TCP).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "ltldiff/arm/detail/checks.hpp"
#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/fwd.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

// One revolute joint in Craig's modified DH convention (Craig, "Introduction to Robotics",
// 3rd ed., §3.4): frame i−1 → frame i is Rot_x(alpha) · Trans_x(a) · Rot_z(theta) · Trans_z(d)
// with theta = q + theta_offset. So a and alpha are Craig's a_{i−1} and α_{i−1}, listed with
// the joint they lead to, as in the Panda's published table. Frame i turns about its own z.
template <class Scalar>
struct mdh_joint {
  Scalar a = 0;                                                     // m, along x_{i−1}
  Scalar alpha = 0;                                                 // rad, about x_{i−1}
  Scalar d = 0;                                                     // m, along z_i
  Scalar theta_offset = 0;                                          // rad, added to q
  Scalar lower = -std::numeric_limits<Scalar>::infinity();          // rad
  Scalar upper = std::numeric_limits<Scalar>::infinity();           // rad
  Scalar velocity_limit = std::numeric_limits<Scalar>::infinity();  // rad/s
};

// Invariants: every geometric parameter is finite, lower ≤ upper, velocity_limit > 0;
// sin_alpha_[i] and cos_alpha_[i] are the sine and cosine of joints_[i].alpha (the kinematics
// read them instead of calling sin/cos on constants), and tool_ = flange_ · tcp_ is link N → TCP.
// rest_ lies within the limits.
template <class Scalar, int N>
class serial_chain {
  static_assert(N >= 1, "a chain has at least one joint");

 public:
  using scalar = Scalar;
  static constexpr int dof = N;
  using vector = Eigen::Matrix<Scalar, N, 1>;

  // `flange` is link N → flange, `tcp` is flange → TCP. `rest` (default: every joint at 0,
  // clamped into its limits) is the posture the IK pulls toward unless told otherwise.
  serial_chain(const std::array<mdh_joint<Scalar>, N>& joints, const frame<Scalar>& flange,
               const frame<Scalar>& tcp)
      : serial_chain(joints, flange, tcp, clamped_zero(joints)) {}
  serial_chain(const std::array<mdh_joint<Scalar>, N>& joints, const frame<Scalar>& flange,
               const frame<Scalar>& tcp, const vector& rest)
      : joints_(joints), flange_(flange), tcp_(tcp), tool_(flange * tcp), rest_(rest) {
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      const mdh_joint<Scalar>& j = joints_[i];
      const std::string name = "ltldiff::arm::serial_chain: joint " + std::to_string(i + 1);
      if (!std::isfinite(j.a) || !std::isfinite(j.alpha) || !std::isfinite(j.d) ||
          !std::isfinite(j.theta_offset))
        throw error::create(name + ": a, alpha, d and theta_offset must be finite");
      if (!(j.lower <= j.upper)) throw error::create(name + ": lower limit above upper limit");
      if (!(j.velocity_limit > 0)) throw error::create(name + ": velocity limit must be > 0");
      sin_alpha_[i] = std::sin(j.alpha);
      cos_alpha_[i] = std::cos(j.alpha);
    }
    if (!flange.rotation.allFinite() || !flange.translation.allFinite() ||
        !tcp.rotation.allFinite() || !tcp.translation.allFinite())
      throw error::create("ltldiff::arm::serial_chain: flange and TCP frames must be finite");
    if (!within_limits(rest))
      throw error::create("ltldiff::arm::serial_chain: rest pose outside the joint limits");
  }

  [[nodiscard]] const std::array<mdh_joint<Scalar>, N>& joints() const noexcept { return joints_; }
  [[nodiscard]] const mdh_joint<Scalar>& joint(std::size_t i) const noexcept { return joints_[i]; }
  [[nodiscard]] Scalar sin_alpha(std::size_t i) const noexcept { return sin_alpha_[i]; }
  [[nodiscard]] Scalar cos_alpha(std::size_t i) const noexcept { return cos_alpha_[i]; }
  // Link N → flange, flange → TCP, and their product link N → TCP.
  [[nodiscard]] const frame<Scalar>& flange() const noexcept { return flange_; }
  [[nodiscard]] const frame<Scalar>& tcp() const noexcept { return tcp_; }
  [[nodiscard]] const frame<Scalar>& tool() const noexcept { return tool_; }
  [[nodiscard]] const vector& rest_pose() const noexcept { return rest_; }

  [[nodiscard]] vector lower() const { return column(&mdh_joint<Scalar>::lower); }
  [[nodiscard]] vector upper() const { return column(&mdh_joint<Scalar>::upper); }
  [[nodiscard]] vector velocity_limits() const {
    return column(&mdh_joint<Scalar>::velocity_limit);
  }
  // True if every q_i lies in [lower_i − tolerance, upper_i + tolerance] (false for NaN).
  template <class Derived>
  [[nodiscard]] bool within_limits(const Eigen::MatrixBase<Derived>& q,
                                   Scalar tolerance = 0) const {
    detail::check_size<N>("ltldiff::arm::serial_chain::within_limits", q);
    for (int i = 0; i < N; ++i) {
      const mdh_joint<Scalar>& j = joints_[static_cast<std::size_t>(i)];
      if (!(q[i] >= j.lower - tolerance && q[i] <= j.upper + tolerance)) return false;
    }
    return true;
  }
  // q with each joint clamped into its limits.
  template <class Derived>
  [[nodiscard]] vector clamp(const Eigen::MatrixBase<Derived>& q) const {
    detail::check_size<N>("ltldiff::arm::serial_chain::clamp", q);
    vector out;
    for (int i = 0; i < N; ++i) {
      const mdh_joint<Scalar>& j = joints_[static_cast<std::size_t>(i)];
      out[i] = std::min(std::max(Scalar(q[i]), j.lower), j.upper);
    }
    return out;
  }

  // The same chain in another scalar type (float for speed, double for checks).
  template <class To>
  [[nodiscard]] serial_chain<To, N> cast() const {
    std::array<mdh_joint<To>, N> j;
    for (std::size_t i = 0; i < j.size(); ++i) {
      const mdh_joint<Scalar>& s = joints_[i];
      j[i] = {To(s.a),     To(s.alpha),         To(s.d), To(s.theta_offset), To(s.lower),
              To(s.upper), To(s.velocity_limit)};
    }
    return serial_chain<To, N>(j, flange_.template cast<To>(), tcp_.template cast<To>(),
                               rest_.template cast<To>());
  }

 private:
  // One field of every joint as a vector.
  [[nodiscard]] vector column(Scalar mdh_joint<Scalar>::*field) const {
    vector v;
    for (int i = 0; i < N; ++i) v[i] = joints_[static_cast<std::size_t>(i)].*field;
    return v;
  }
  [[nodiscard]] static vector clamped_zero(const std::array<mdh_joint<Scalar>, N>& joints) {
    vector v;
    for (int i = 0; i < N; ++i) {
      const mdh_joint<Scalar>& j = joints[static_cast<std::size_t>(i)];
      v[i] = std::min(std::max(Scalar(0), j.lower), j.upper);
    }
    return v;
  }

  std::array<mdh_joint<Scalar>, N> joints_;
  std::array<Scalar, N> sin_alpha_{};
  std::array<Scalar, N> cos_alpha_{};
  frame<Scalar> flange_;
  frame<Scalar> tcp_;
  frame<Scalar> tool_;
  vector rest_;
};

}  // namespace ltldiff::arm

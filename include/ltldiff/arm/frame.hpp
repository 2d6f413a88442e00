// ltldiff/arm/frame.hpp — a rigid transform (rotation and translation) as the kinematics store
// it, wxyz quaternions, and the rotation error between two orientations.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ltldiff/arm/fwd.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

// Invariant: `rotation` is orthonormal with determinant +1 (callers that fill it keep it so).
// A point x in this frame is rotation * x + translation in the parent frame. Stored as 3×3 and
// 3 rather than a 4×4 matrix: the kinematics never multiply by the constant last row.
template <class Scalar>
struct frame {
  using matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using vector3 = Eigen::Matrix<Scalar, 3, 1>;

  matrix3 rotation = matrix3::Identity();
  vector3 translation = vector3::Zero();

  [[nodiscard]] static frame identity() { return {}; }
  [[nodiscard]] static frame offset(Scalar x, Scalar y, Scalar z) {
    frame f;
    f.translation = vector3(x, y, z);
    return f;
  }
  [[nodiscard]] static frame rotation_z(Scalar angle) {
    frame f;
    const Scalar c = std::cos(angle), s = std::sin(angle);
    f.rotation << c, -s, 0, s, c, 0, 0, 0, 1;
    return f;
  }
  [[nodiscard]] static frame rotation_x(Scalar angle) {
    frame f;
    const Scalar c = std::cos(angle), s = std::sin(angle);
    f.rotation << 1, 0, 0, 0, c, -s, 0, s, c;
    return f;
  }

  [[nodiscard]] frame inverse() const {
    frame f;
    f.rotation = rotation.transpose();
    f.translation = -(f.rotation * translation);
    return f;
  }
  [[nodiscard]] vector3 apply(const vector3& x) const { return rotation * x + translation; }
  [[nodiscard]] Eigen::Matrix<Scalar, 4, 4> matrix() const {
    Eigen::Matrix<Scalar, 4, 4> m = Eigen::Matrix<Scalar, 4, 4>::Identity();
    m.template topLeftCorner<3, 3>() = rotation;
    m.template topRightCorner<3, 1>() = translation;
    return m;
  }
  template <class To>
  [[nodiscard]] frame<To> cast() const {
    return {rotation.template cast<To>(), translation.template cast<To>()};
  }
};

template <class Scalar>
[[nodiscard]] frame<Scalar> operator*(const frame<Scalar>& a, const frame<Scalar>& b) {
  return {a.rotation * b.rotation, a.rotation * b.translation + a.translation};
}

// The rotation as a unit quaternion (w, x, y, z) with w ≥ 0, so each orientation prints one
// way. For a half turn w is 0 up to rounding and its sign would be the rounding's: there w is
// set to 0 and the sign taken so that the largest of |x|, |y|, |z| is positive (the rest
// pose's TCP, Rx(π), is (0, 1, 0, 0) on every toolchain).
template <class Scalar>
[[nodiscard]] Eigen::Matrix<Scalar, 4, 1> to_wxyz(const Eigen::Matrix<Scalar, 3, 3>& rotation) {
  Eigen::Quaternion<Scalar> q(rotation);
  q.normalize();
  Eigen::Matrix<Scalar, 4, 1> wxyz(q.w(), q.x(), q.y(), q.z());
  if (std::abs(wxyz[0]) <= 16 * std::numeric_limits<Scalar>::epsilon()) {
    wxyz[0] = 0;
    Eigen::Index k = 0;
    wxyz.template tail<3>().cwiseAbs().maxCoeff(&k);
    if (wxyz[1 + k] < 0) wxyz = -wxyz;
    wxyz.normalize();
  } else if (wxyz[0] < 0) {
    wxyz = -wxyz;
  }
  return wxyz;
}

// The rotation of the quaternion (w, x, y, z), normalised first. A quaternion that is not
// finite or whose norm is (near) zero has no rotation: ltldiff::error naming it.
template <class Scalar>
[[nodiscard]] Eigen::Matrix<Scalar, 3, 3> from_wxyz(Scalar w, Scalar x, Scalar y, Scalar z) {
  const Eigen::Matrix<Scalar, 4, 1> v(w, x, y, z);
  if (!v.allFinite()) throw error::create("ltldiff::arm::from_wxyz: quaternion is not finite");
  const Scalar n = v.stableNorm();  // no overflow for large finite entries
  if (n < Scalar(1e-6))
    throw error::create("ltldiff::arm::from_wxyz: quaternion of zero norm has no rotation");
  const Eigen::Matrix<Scalar, 4, 1> u = v / n;
  return Eigen::Quaternion<Scalar>(u[0], u[1], u[2], u[3]).toRotationMatrix();
}

// The rotation vector ω (axis × angle, angle in [0, π]) with exp([ω]×) · current = target,
// both in the parent frame: the orientation part of a pose error. Uses atan2 of the
// antisymmetric and symmetric parts, which keeps full precision near 0 (acos of the trace
// loses half the digits there); near π the axis comes from the symmetric part.
template <class Scalar>
[[nodiscard]] Eigen::Matrix<Scalar, 3, 1> rotation_error(
    const Eigen::Matrix<Scalar, 3, 3>& target, const Eigen::Matrix<Scalar, 3, 3>& current) {
  using vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const Eigen::Matrix<Scalar, 3, 3> r = target * current.transpose();
  const vector3 v(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));  // 2 sin θ · axis
  const Scalar s = v.norm();                                                 // 2 sin θ
  const Scalar c = r.trace() - 1;                                            // 2 cos θ
  const Scalar angle = std::atan2(s, c);
  if (s > Scalar(1e-3) || c > 0) {
    // θ / sin θ → 1 as θ → 0; its series keeps the ratio exact where s underflows.
    const Scalar ratio = s > Scalar(1e-6) ? angle / s : Scalar(0.5) + angle * angle / 12;
    return ratio * v;
  }
  // θ near π: R + Rᵀ = 2 cos θ I + 2 (1 − cos θ) a aᵀ; take the column of the largest diagonal,
  // and its sign from v (which is tiny but still points along the axis when not exactly π).
  const Eigen::Matrix<Scalar, 3, 3> sym =
      (r + r.transpose()) / 2 - (c / 2) * Eigen::Matrix<Scalar, 3, 3>::Identity();
  Eigen::Index k = 0;
  sym.diagonal().maxCoeff(&k);
  vector3 axis = sym.col(k).normalized();
  if (axis.dot(v) < 0) axis = -axis;
  return angle * axis;
}

}  // namespace ltldiff::arm

// ltldiff/arm/ik.hpp — inverse kinematics for a TCP pose: damped least squares within the
// joint limits, with a null-space pull toward a posture, and a result that says whether it
// converged.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "ltldiff/arm/chain.hpp"
#include "ltldiff/arm/detail/checks.hpp"
#include "ltldiff/arm/detail/uniform.hpp"
#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/fwd.hpp"
#include "ltldiff/arm/kinematics.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

// Defaults suit float and double alike: float resolves positions of a 1 m arm to ~1e-7 m.
template <class Scalar>
struct ik_options {
  Scalar position_tolerance = Scalar(1e-5);     // m, converged when below (and orientation too)
  Scalar orientation_tolerance = Scalar(1e-4);  // rad, angle of the remaining rotation
  int max_iterations = 100;                     // per attempt
  // Attempts from random configurations after the first one; only solve() with an engine
  // makes them.
  int restarts = 20;
  // λ² = damping² + ½‖e‖²: heavy damping far from the target and near singularities, little
  // close to it (Sugihara, "Solvability-unconcerned inverse kinematics by the
  // Levenberg–Marquardt method", IEEE T-RO 2011).
  Scalar damping = Scalar(1e-3);
  Scalar posture_gain = Scalar(0.1);  // fraction of (posture − q) pulled in per iteration
  // Below this pose error (‖[Δp; Δθ]‖, m and rad) the pull shrinks in proportion, to 0 at the
  // target: a full pull there keeps moving the arm along its self-motion and stalls the error.
  Scalar posture_fade = Scalar(0.05);
  Scalar max_joint_step = Scalar(0.5);     // rad, largest change of one joint per iteration
  Scalar max_position_step = Scalar(0.2);  // m, the position error is cut to this length
  Scalar max_rotation_step = Scalar(0.5);  // rad, the rotation error is cut to this angle
};

// The outcome of solve(). When `converged` is false, q is the attempt that came closest and
// the errors say how close: never a solution. q always lies within the joint limits.
template <class Scalar, int N>
struct ik_result {
  bool converged = false;
  Eigen::Matrix<Scalar, N, 1> q;
  Scalar position_error = std::numeric_limits<Scalar>::infinity();     // m, ‖p* − p‖
  Scalar orientation_error = std::numeric_limits<Scalar>::infinity();  // rad, angle of R* Rᵀ
  int iterations = 0;  // damped least-squares steps over all attempts
  int attempts = 0;    // 1 + the restarts used
};

// Invariant: the options are valid (tolerances > 0, counts ≥ 0, gains in range) and the
// posture lies within the chain's limits.
template <class Scalar, int N>
class ik_solver {
 public:
  using vector = Eigen::Matrix<Scalar, N, 1>;

  explicit ik_solver(serial_chain<Scalar, N> chain, const ik_options<Scalar>& options = {})
      : ik_solver(chain, options, chain.rest_pose()) {}
  ik_solver(serial_chain<Scalar, N> chain, const ik_options<Scalar>& options, const vector& posture)
      : chain_(std::move(chain)), options_(options), posture_(posture) {
    const auto bad = [](const char* what) {
      return error::create(std::string("ltldiff::arm::ik_solver: ") + what);
    };
    const ik_options<Scalar>& o = options_;
    if (!(o.position_tolerance > 0) || !(o.orientation_tolerance > 0))
      throw bad("tolerances must be > 0");
    if (o.max_iterations < 1 || o.restarts < 0)
      throw bad("max_iterations must be ≥ 1 and restarts ≥ 0");
    if (!(o.damping > 0) || !(o.posture_gain >= 0 && o.posture_gain <= 1) || !(o.posture_fade > 0))
      throw bad("damping and posture_fade must be > 0 and posture_gain in [0, 1]");
    if (!(o.max_joint_step > 0) || !(o.max_position_step > 0) || !(o.max_rotation_step > 0))
      throw bad("step bounds must be > 0");
    if (!chain_.within_limits(posture_)) throw bad("posture outside the joint limits");
  }

  [[nodiscard]] const serial_chain<Scalar, N>& chain() const noexcept { return chain_; }
  [[nodiscard]] const ik_options<Scalar>& options() const noexcept { return options_; }
  [[nodiscard]] const vector& posture() const noexcept { return posture_; }

  // One attempt from `start` (clamped into the limits). Throws for a target that is not a
  // finite pose with an orthonormal rotation, and for a start of the wrong size or not finite.
  template <class Derived>
  [[nodiscard]] ik_result<Scalar, N> solve(const frame<Scalar>& target,
                                           const Eigen::MatrixBase<Derived>& start) const {
    check(target, start);
    ik_result<Scalar, N> r;
    attempt(target, chain_.clamp(start), r);
    return r;
  }

  // The attempt from `start`, then up to options().restarts attempts from configurations drawn
  // uniformly within the limits (a joint without finite limits: within one turn, [−π, π]) from
  // `engine`, until one converges. The engine is the only
  // source of randomness: the same engine state gives the same result, bit for bit.
  template <class Derived>
  [[nodiscard]] ik_result<Scalar, N> solve(const frame<Scalar>& target,
                                           const Eigen::MatrixBase<Derived>& start,
                                           std::mt19937_64& engine) const {
    check(target, start);
    ik_result<Scalar, N> r;
    attempt(target, chain_.clamp(start), r);
    constexpr Scalar pi = std::numbers::pi_v<Scalar>;
    const vector lo = chain_.lower().cwiseMax(-pi), hi = chain_.upper().cwiseMin(pi);
    for (int k = 0; k < options_.restarts && !r.converged; ++k) {
      vector q;
      for (int i = 0; i < N; ++i) {
        const double u = detail::unit_draw(engine);
        q[i] = lo[i] + Scalar(u) * (hi[i] - lo[i]);
      }
      attempt(target, chain_.clamp(q), r);
    }
    return r;
  }

 private:
  template <class Derived>
  void check(const frame<Scalar>& target, const Eigen::MatrixBase<Derived>& start) const {
    detail::check_size<N>("ltldiff::arm::ik_solver::solve", start, "start configuration");
    if (!start.allFinite())
      throw error::create("ltldiff::arm::ik_solver::solve: start configuration is not finite");
    if (!target.rotation.allFinite() || !target.translation.allFinite())
      throw error::create("ltldiff::arm::ik_solver::solve: target pose is not finite");
    const Scalar off =
        (target.rotation.transpose() * target.rotation - Eigen::Matrix<Scalar, 3, 3>::Identity())
            .cwiseAbs()
            .maxCoeff();
    if (!(off < Scalar(1e-3)) || !(target.rotation.determinant() > 0))
      throw error::create("ltldiff::arm::ik_solver::solve: target rotation is not a rotation");
  }

  // Damped least squares: dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e + (I − J⁺ J) k (posture − q), J⁺ the damped
  // pseudo-inverse, then the step is cut to max_joint_step and q clamped into the limits. The
  // clamp keeps every iterate (and so every answer) within the limits. Keeps the best attempt
  // in r.
  void attempt(const frame<Scalar>& target, vector q, ik_result<Scalar, N>& r) const {
    using vector3 = Eigen::Matrix<Scalar, 3, 1>;
    using vector6 = Eigen::Matrix<Scalar, 6, 1>;
    const ik_options<Scalar>& o = options_;
    ++r.attempts;
    chain_frames<Scalar, N> f;
    Eigen::Matrix<Scalar, 6, N> j;
    Scalar best_p = std::numeric_limits<Scalar>::infinity(), best_o = best_p;
    vector best_q = q;
    for (int it = 0;; ++it) {
      forward_kinematics(chain_, q, f, j, jacobian_point::tcp);
      vector3 ep = target.translation - f.tcp.translation;
      vector3 eo = rotation_error(target.rotation, f.tcp.rotation);
      const Scalar np = ep.norm(), no = eo.norm();
      const bool done = np < o.position_tolerance && no < o.orientation_tolerance;
      // The converged iterate is kept even if an earlier one had a smaller sum of errors.
      if (done || np + no < best_p + best_o) best_p = np, best_o = no, best_q = q;
      if (done || it == o.max_iterations) {
        r.iterations += it;
        break;
      }
      if (np > o.max_position_step) ep *= o.max_position_step / np;
      if (no > o.max_rotation_step) eo *= o.max_rotation_step / no;
      vector6 e;
      for (int k = 0; k < 3; ++k)
        e[k] = ep[k], e[k + 3] = eo[k];  // comma init trips GCC 12's -Warray-bounds on float
      // The pull fades with the error: its null-space motion disturbs the task to second order.
      const Scalar gain = o.posture_gain * std::min(Scalar(1), e.norm() / o.posture_fade);
      // A joint at a limit whose step points out of range is locked (its column and its
      // posture term dropped) and the step solved again, so the free joints take up the whole
      // error instead of losing the locked joint's share to the clamp. At most N rounds.
      vector dq, free = vector::Ones();
      for (int round = 0; round <= N; ++round) {
        const Eigen::Matrix<Scalar, 6, N> jw = j * free.asDiagonal();
        const Eigen::Matrix<Scalar, 6, 6> jj = jw * j.transpose();
        Eigen::Matrix<Scalar, 6, 6> a = jj;
        a.diagonal().array() += o.damping * o.damping + e.squaredNorm() / 2;
        dq = jw.transpose() * Eigen::LLT<Eigen::Matrix<Scalar, 6, 6>>(a).solve(e);
        // The posture term through a projector damped only by damping², not by the error: a
        // projector damped like the task step leaks into the task near the target and stalls.
        const vector z = gain * free.cwiseProduct(posture_ - q);
        a = jj;
        a.diagonal().array() += o.damping * o.damping;
        dq += z - jw.transpose() * Eigen::LLT<Eigen::Matrix<Scalar, 6, 6>>(a).solve(j * z);
        bool locked = false;
        for (int i = 0; i < N; ++i) {
          const mdh_joint<Scalar>& jt = chain_.joint(static_cast<std::size_t>(i));
          if (free[i] != 0 && ((q[i] <= jt.lower && dq[i] < 0) || (q[i] >= jt.upper && dq[i] > 0)))
            free[i] = 0, locked = true;
        }
        if (!locked) break;
      }
      const Scalar biggest = dq.cwiseAbs().maxCoeff();
      if (biggest > o.max_joint_step) dq *= o.max_joint_step / biggest;
      q = chain_.clamp(q + dq);
    }
    const bool converged = best_p < o.position_tolerance && best_o < o.orientation_tolerance;
    if (converged || (!r.converged && best_p + best_o < r.position_error + r.orientation_error)) {
      r.converged = converged;
      r.q = best_q;
      r.position_error = best_p;
      r.orientation_error = best_o;
    }
  }

  serial_chain<Scalar, N> chain_;
  ik_options<Scalar> options_;
  vector posture_;
};

}  // namespace ltldiff::arm

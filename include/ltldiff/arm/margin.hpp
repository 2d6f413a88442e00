// ltldiff/arm/margin.hpp — signed margins of world predicates with their gradients with respect
// to every agent's joint positions, built from tracked points (a world point and its Jacobian)
// by a small algebra (differences, distances, min, max). One definition gives a proposition's
// verdict (margin > 0), its robustness (the margin) and its guidance gradient.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/kinematics.hpp"
#include "ltldiff/arm/shape.hpp"
#include "ltldiff/arm/world.hpp"

namespace ltldiff::arm {

// value > 0 means true; `gradient` is ∂value/∂q over all agents' joints, agent-major
// (7 per agent), in rad⁻¹ · (the margin's unit). Where the value is a min or max the gradient
// is that of the active term; where a distance is exactly zero, zero.
struct margin {
  double value = 0;
  Eigen::RowVectorXd gradient;

  [[nodiscard]] bool holds() const noexcept { return value > 0; }
};

// A world point and its 3 × (7 · agents) Jacobian with respect to the joint positions.
struct tracked_point {
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian;
};

namespace detail {

// [r]×: the matrix of r × ·.
[[nodiscard]] inline Eigen::Matrix3d skew(const Eigen::Vector3d& r) {
  Eigen::Matrix3d m;
  m << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return m;
}

// A shape's half extents along its own axes.
[[nodiscard]] inline Eigen::Vector3d half_extents(const shape& s) {
  switch (s.kind) {
    case shape_kind::box:
      return s.size / 2;
    case shape_kind::cylinder:
      return {s.radius, s.radius, s.length / 2};
    case shape_kind::capsule:
      return {s.radius, s.radius, s.length / 2 + s.radius};
  }
  return Eigen::Vector3d::Zero();
}

// Agent i's seven columns of a tracked point's Jacobian.
[[nodiscard]] inline auto agent_columns(tracked_point& p, std::size_t i) {
  return p.jacobian.middleCols<panda_dof>(panda_dof * Eigen::Index(i));
}

}  // namespace detail

// The Jacobians of one world state, computed once and shared by every predicate on it.
class margin_context {
 public:
  explicit margin_context(const world& w) : world_(&w) {
    jacobians_.resize(w.arms());
    for (std::size_t i = 0; i < w.arms(); ++i) {
      const arm_state& a = w.arm(i);
      chain_frames<double, panda_dof> f;
      Eigen::Matrix<double, 6, panda_dof> j;
      forward_kinematics(w.model().chain, a.q, f, j, jacobian_point::tcp);
      // Base frame → world: both the linear and the angular rows turn with the base.
      jacobians_[i].topRows<3>() = a.base.rotation * j.topRows<3>();
      jacobians_[i].bottomRows<3>() = a.base.rotation * j.bottomRows<3>();
    }
  }

  [[nodiscard]] const world& state() const noexcept { return *world_; }
  [[nodiscard]] Eigen::Index joints() const noexcept {
    return panda_dof * Eigen::Index(world_->arms());
  }
  [[nodiscard]] margin constant(double value) const {
    return {value, Eigen::RowVectorXd::Zero(joints())};
  }
  [[nodiscard]] tracked_point fixed(const Eigen::Vector3d& p) const {
    return {p, Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, joints())};
  }

  // Agent i's TCP.
  [[nodiscard]] tracked_point tcp(std::size_t i) const {
    tracked_point p = fixed(world_->arm(i).tcp.translation);
    detail::agent_columns(p, i) = jacobians_[i].topRows<3>();
    return p;
  }

  // Whether object j is carried (it has the hands it needs), and where they put it
  // (detail::carried_pose, as world::carry does).
  [[nodiscard]] bool carried(std::size_t j) const {
    const object_state& o = world_->object(j);
    return !o.holders.empty() && int(o.holders.size()) >= world_->object_spec_of(j).holders_needed;
  }
  [[nodiscard]] detail::carry_geometry carry(std::size_t j) const {
    std::vector<frame<>> tcps, grips;
    for (const grasp& g : world_->object(j).holders) {
      tcps.push_back(world_->arm(g.arm).tcp);
      grips.push_back(g.object_in_tcp);
    }
    return detail::carried_pose(tcps, grips);
  }

  // A point given in the object's frame (its origin by default), moving as world::carry moves
  // a carried object (detail/carry.hpp): x = R (local − c̄) + p̄, so dx = dp̄ − [R (local − c̄)]× Ω
  // with Ω the object's angular velocity (object_angular). For one holder this is the
  // rigid-body J_v − [x − p_tcp]× J_ω. An object not carried does not depend on the joints.
  [[nodiscard]] tracked_point object_point(
      std::size_t j, const Eigen::Vector3d& local = Eigen::Vector3d::Zero()) const {
    if (!carried(j)) return fixed(world_->object(j).pose.apply(local));
    return object_point(j, local, carried_motion(j));
  }

  // A carried object's geometry and angular velocity, computed once for several of its points.
  struct motion {
    detail::carry_geometry geometry;
    Eigen::Matrix<double, 3, Eigen::Dynamic> angular;
  };
  // Precondition: carried(j).
  [[nodiscard]] motion carried_motion(std::size_t j) const {
    motion m{carry(j), {}};
    m.angular = object_angular(j, m.geometry);
    return m;
  }
  // object_point of carried object j from its motion (carried_motion(j)).
  [[nodiscard]] tracked_point object_point(std::size_t j, const Eigen::Vector3d& local,
                                           const motion& m) const {
    const object_state& o = world_->object(j);
    tracked_point p = fixed(o.pose.apply(local));
    const double share = 1.0 / double(o.holders.size());
    for (const grasp& h : o.holders)
      detail::agent_columns(p, h.arm) += share * jacobians_[h.arm].topRows<3>();
    p.jacobian -= detail::skew(o.pose.rotation * (local - m.geometry.mean_grasp)) * m.angular;
    return p;
  }

  // The angular velocity of agent i's TCP frame, and of object j's frame, as 3 × (7 · agents)
  // Jacobians. A carried object turns with its first holder's hand, and about û as the hands'
  // heights part (the tilt α: dα = (v · dD + (v × D) · ω₀) / (|a| cos α), detail/carry.hpp); an
  // object not carried does not turn.
  [[nodiscard]] Eigen::Matrix<double, 3, Eigen::Dynamic> tcp_angular(std::size_t i) const {
    tracked_point p = fixed(Eigen::Vector3d::Zero());
    detail::agent_columns(p, i) = jacobians_[i].bottomRows<3>();
    return p.jacobian;
  }
  [[nodiscard]] Eigen::Matrix<double, 3, Eigen::Dynamic> object_angular(std::size_t j) const {
    if (!carried(j)) return Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, joints());
    return object_angular(j, carry(j));
  }
  // The same for carried object j from its geometry (carry(j)).
  [[nodiscard]] Eigen::Matrix<double, 3, Eigen::Dynamic> object_angular(
      std::size_t j, const detail::carry_geometry& g) const {
    const object_state& o = world_->object(j);
    const std::size_t first = o.holders.front().arm;
    Eigen::Matrix<double, 3, Eigen::Dynamic> omega = tcp_angular(first);
    if (g.tilt_rate != 0) {
      const std::size_t second = o.holders[1].arm;
      Eigen::RowVectorXd d_alpha = g.v.cross(g.d).transpose() * omega;
      d_alpha.middleCols<panda_dof>(panda_dof * Eigen::Index(second)) +=
          g.v.transpose() * jacobians_[second].topRows<3>();
      d_alpha.middleCols<panda_dof>(panda_dof * Eigen::Index(first)) -=
          g.v.transpose() * jacobians_[first].topRows<3>();
      omega += g.u * (g.tilt_rate * d_alpha);
    }
    return omega;
  }

  // ∂x/∂q_i of a point x fixed to agent i's TCP frame: J_v − [x − p_tcp]× J_ω.
  [[nodiscard]] Eigen::Matrix<double, 3, panda_dof> point_jacobian(std::size_t i,
                                                                   const Eigen::Vector3d& x) const {
    return jacobians_[i].topRows<3>() -
           detail::skew(x - world_->arm(i).tcp.translation) * jacobians_[i].bottomRows<3>();
  }

 private:
  const world* world_;
  std::vector<Eigen::Matrix<double, 6, panda_dof>> jacobians_;
};

// The algebra. Every operation carries the gradient along.
[[nodiscard]] inline margin operator-(margin a) {
  a.value = -a.value;
  a.gradient = -a.gradient;
  return a;
}
[[nodiscard]] inline margin operator+(margin a, const margin& b) {
  a.value += b.value;
  a.gradient += b.gradient;
  return a;
}
[[nodiscard]] inline margin operator-(margin a, const margin& b) {
  a.value -= b.value;
  a.gradient -= b.gradient;
  return a;
}
[[nodiscard]] inline margin operator+(margin a, double c) {
  a.value += c;
  return a;
}
[[nodiscard]] inline margin operator-(margin a, double c) {
  a.value -= c;
  return a;
}
[[nodiscard]] inline margin operator-(double c, margin a) {
  return -(std::move(a) - c);
}
[[nodiscard]] inline margin operator*(double c, margin a) {
  a.value *= c;
  a.gradient *= c;
  return a;
}
// The smaller (conjunction) and the larger (disjunction); ties take the first.
[[nodiscard]] inline margin min(const margin& a, const margin& b) {
  return b.value < a.value ? b : a;
}
[[nodiscard]] inline margin max(const margin& a, const margin& b) {
  return b.value > a.value ? b : a;
}
[[nodiscard]] inline margin min(std::initializer_list<margin> ms) {
  return *std::min_element(ms.begin(), ms.end(),
                           [](const margin& a, const margin& b) { return a.value < b.value; });
}

[[nodiscard]] inline margin abs(const margin& a) {
  return a.value < 0 ? -a : a;
}

// a − b as a tracked vector, and a · b.
[[nodiscard]] inline tracked_point operator-(const tracked_point& a, const tracked_point& b) {
  return {a.value - b.value, a.jacobian - b.jacobian};
}
[[nodiscard]] inline margin dot(const tracked_point& a, const tracked_point& b) {
  return {a.value.dot(b.value),
          a.value.transpose() * b.jacobian + b.value.transpose() * a.jacobian};
}

// One coordinate of a point (0 x, 1 y, 2 z).
[[nodiscard]] inline margin coordinate(const tracked_point& p, int axis) {
  return {p.value[axis], p.jacobian.row(axis)};
}
// ‖a − b‖, over all three axes or (xy) the horizontal ones only.
[[nodiscard]] inline margin distance(const tracked_point& a, const tracked_point& b,
                                     bool xy_only = false) {
  Eigen::Vector3d d = a.value - b.value;
  if (xy_only) d.z() = 0;
  const double n = d.norm();
  margin m{n, Eigen::RowVectorXd::Zero(a.jacobian.cols())};
  if (n > 0) m.gradient = (d / n).transpose() * (a.jacobian - b.jacobian);
  return m;
}
[[nodiscard]] inline margin xy_distance(const tracked_point& a, const tracked_point& b) {
  return distance(a, b, true);
}

// The signed distance from a point to a shape whose world pose is `pose` (m: > 0 outside,
// < 0 inside), with its gradient through the point.
[[nodiscard]] inline margin signed_distance(const shape& s, const frame<>& pose,
                                            const tracked_point& p) {
  const Eigen::Vector3d x = pose.rotation.transpose() * (p.value - pose.translation);
  Eigen::Vector3d n_local = Eigen::Vector3d::Zero();  // ∂distance/∂x in the shape's axes
  double value = 0;
  const auto radial = [&](const Eigen::Vector3d& v, double r) {
    const double len = v.norm();
    value = len - r;
    if (len > 0) n_local = v / len;
  };
  switch (s.kind) {
    case shape_kind::box: {
      const Eigen::Vector3d q = x.cwiseAbs() - s.size / 2;
      const Eigen::Vector3d out = q.cwiseMax(0.0);
      if (out.norm() > 0) {
        value = out.norm();
        n_local = out.cwiseProduct(x.cwiseSign()) / value;
      } else {
        Eigen::Index k = 0;
        value = q.maxCoeff(&k);
        n_local[k] = x[k] < 0 ? -1 : 1;
      }
      break;
    }
    case shape_kind::capsule: {
      const double z = std::clamp(x.z(), -s.length / 2, s.length / 2);
      radial(x - Eigen::Vector3d(0, 0, z), s.radius);
      break;
    }
    case shape_kind::cylinder: {
      const double rho = std::hypot(x.x(), x.y());
      const Eigen::Vector2d q(rho - s.radius, std::abs(x.z()) - s.length / 2);
      const Eigen::Vector3d side =
          rho > 0 ? Eigen::Vector3d(x.x() / rho, x.y() / rho, 0) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d cap(0, 0, x.z() < 0 ? -1 : 1);
      if (q.x() > 0 && q.y() > 0) {
        value = q.norm();
        n_local = (q.x() * side + q.y() * cap) / value;
      } else if (q.x() > q.y()) {
        value = q.x();
        n_local = side;
      } else {
        value = q.y();
        n_local = cap;
      }
      break;
    }
  }
  return {value, (pose.rotation * n_local).transpose() * p.jacobian};
}

namespace detail {

// Where grasp g implies its object to be, as a tracked point (its origin), and as a pose.
[[nodiscard]] inline tracked_point implied_origin(const margin_context& c, const grasp& g) {
  const arm_state& a = c.state().arm(g.arm);
  tracked_point p = c.fixed((a.tcp * g.object_in_tcp).translation);
  agent_columns(p, g.arm) = c.point_jacobian(g.arm, p.value);
  return p;
}

// How far a lone grasp g of a two-handed object waiting for its second hand is from slipping
// (world::carry): the smaller of slip_distance − the offset of the pose it implies from the
// object's and slip_angle − the turn, the angle scaled to metres by slip_distance / slip_angle;
// the angle's gradient to first order in the angle.
[[nodiscard]] inline margin waiting_slip_margin(const margin_context& c, const grasp& g,
                                                const frame<>& rest) {
  const world& w = c.state();
  const world_options& opt = w.options();
  const tracked_point here = implied_origin(c, g);
  const Eigen::Vector3d e =
      rotation_error(Eigen::Matrix3d((w.arm(g.arm).tcp * g.object_in_tcp).rotation), rest.rotation);
  margin turn = c.constant(e.norm());
  if (turn.value > 0) turn.gradient = (e / turn.value).transpose() * c.tcp_angular(g.arm);
  const double scale = opt.slip_distance / opt.slip_angle;
  return min(opt.slip_distance - distance(here, c.fixed(rest.translation)),
             scale * (opt.slip_angle - turn));
}

// How far carried object j is from slipping (world::carry, detail::drift): over its hands, the
// smallest of slip_distance − 2 · the grip's offset and slip_angle − its turn (scaled as
// above); the turn's gradient to first order in the angle.
[[nodiscard]] inline margin carried_slip_margin(const margin_context& c, std::size_t j) {
  const world& w = c.state();
  const world_options& opt = w.options();
  const double scale = opt.slip_distance / opt.slip_angle;
  // Its geometry and turn once for every hand (each would recompute them).
  const margin_context::motion motion = c.carried_motion(j);
  const carry_geometry& g = motion.geometry;
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& omega = motion.angular;
  margin m = c.constant(std::numeric_limits<double>::infinity());
  for (const grasp& h : w.object(j).holders) {
    const frame<>& tcp = w.arm(h.arm).tcp;
    const grip_drift d = drift(g, tcp, h.object_in_tcp);
    const margin offset =
        distance(c.tcp(h.arm), c.object_point(j, h.object_in_tcp.inverse().translation, motion));
    // d|e − (e·n) n| = ê⊥ · (de − (e·n) dn), de ≈ (ω_hand − Ω) dq, dn = ω_hand × n.
    margin turn = c.constant(d.turn.norm());
    if (turn.value > 0) {
      const Eigen::Vector3d u = d.turn / turn.value, n = tcp.rotation.col(1);
      const Eigen::Matrix<double, 3, Eigen::Dynamic> hand = c.tcp_angular(h.arm);
      turn.gradient = u.transpose() * (hand - omega) - d.pivot * n.cross(u).transpose() * hand;
    }
    m = min(m, min(opt.slip_distance - 2 * offset, scale * (opt.slip_angle - turn)));
  }
  return m;
}

}  // namespace detail

// "Agent i holds object j" as a margin whose sign is world::holds(i, j):
// - held: the smaller of 2 · release_slack − (opening − grasped width), zero where the fingers
//   open far enough to let go, and the slip margins of world::carry (detail::slip_margin), zero
//   where the grasp slips; a lone holder of a one-handed object never slips;
// - not held: −max(d − grasp_margin, opening − width − 2 · release_slack, 1e-6), with d the
//   TCP's signed distance to the nearest of the object's shapes and width that shape's width
//   across the closing axis: how far the TCP and the fingers are from closing on it (so the
//   margin passes through zero where a grasp is let go), and at least 1 µm, so the sign is
//   exactly the verdict. Both the TCP and the object may move (another agent may carry
//   it): the gradient reaches every agent involved.
[[nodiscard]] inline margin grasp_margin(const margin_context& c, std::size_t i, std::size_t j) {
  const world& w = c.state();
  const world_options& opt = w.options();
  const arm_state& a = w.arm(i);
  const double opening = 2 * a.finger;
  const object_state& o = w.object(j);
  for (const grasp& g : o.holders) {
    if (g.arm != i) continue;
    const margin open = c.constant(2 * opt.release_slack - (opening - g.width));
    // world::carry's slip rule: a waiting two-handed object against each grasp; a carried one
    // slips from every hand once one grip drifts too far.
    if (!c.carried(j)) return min(open, detail::waiting_slip_margin(c, g, o.pose));
    return min(open, detail::carried_slip_margin(c, j));
  }
  // Both sides move: the TCP with agent i, the object with its holders (another agent may be
  // carrying it). The TCP relative to the object's material point under it, and the closing
  // axis y relative to the object's frame, carry both.
  const object_spec& spec = w.object_spec_of(j);
  const frame<>& object_pose = w.object(j).pose;
  tracked_point tcp = c.tcp(i);
  tcp.jacobian -= c.object_point(j, object_pose.inverse().apply(tcp.value)).jacobian;
  const Eigen::Vector3d y = a.tcp.rotation.col(1);
  // dy = (ω_tcp − ω_object) × y = −[y]× (Ω_tcp − Ω_object) dq
  const Eigen::Matrix<double, 3, Eigen::Dynamic> dy =
      -detail::skew(y) * (c.tcp_angular(i) - c.object_angular(j));
  margin best = c.constant(std::numeric_limits<double>::infinity());
  margin width = c.constant(0);
  for (const shape& s : spec.shapes) {
    const frame<> pose = object_pose * s.pose;
    const margin d = signed_distance(s, pose, tcp);
    if (d.value < best.value) {
      best = d;
      // The shape's width across the closing axis u (in its axes), 2 Σ h_k u_k² over its half
      // extents h along its own axes: the exact width when the fingers close straight across
      // a face, and smooth in between (the support width, which the attach test uses, has a
      // kink exactly there). Only the margin's size depends on it, never its sign.
      const Eigen::Vector3d u = pose.rotation.transpose() * y;
      const Eigen::Vector3d h = detail::half_extents(s);
      width = {2 * h.dot(u.cwiseAbs2()),
               4 * h.cwiseProduct(u).transpose() * pose.rotation.transpose() * dy};
    }
  }
  return -max(max(best - opt.grasp_margin, opening - 2 * opt.release_slack - width),
              c.constant(1e-6));
}

}  // namespace ltldiff::arm

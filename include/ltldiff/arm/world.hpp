// ltldiff/arm/world.hpp — the kinematic arm world: Panda arms at base poses on a table,
// kinematic objects with proxy shapes, goal discs; a 0.05 s step that moves joints toward their
// targets within the velocity limits, a grasp model (attach, hold with one or two grippers,
// slip, release and settle), collision queries and per-agent observations. Deterministic: the
// same scene and actions give the same state, bit for bit.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/arm_model.hpp"
#include "ltldiff/arm/collision.hpp"
#include "ltldiff/arm/detail/carry.hpp"
#include "ltldiff/arm/detail/checks.hpp"
#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/kinematics.hpp"
#include "ltldiff/arm/panda.hpp"
#include "ltldiff/arm/shape.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

using joint_vector = Eigen::Matrix<double, panda_dof, 1>;

// Numbers per agent in an action: 7 absolute joint targets (rad) and the gripper command.
inline constexpr int action_size = panda_dof + 1;

// An arm's base on the table (z = 0): position and yaw (rad, about world z); its start
// configuration, fingers open.
struct arm_base {
  double x = 0, y = 0, yaw = 0;
  joint_vector q = panda_rest_pose();

  [[nodiscard]] frame<> pose() const { return frame<>::offset(x, y, 0) * frame<>::rotation_z(yaw); }
};

// A kinematic object: its proxy shapes in its own frame and its start pose. A free object is
// settled onto its support when the world is made; a fixed one (pedestal, pot body) never moves
// and is never grasped. `holders_needed` = 2 makes it two-handed: it moves only while two
// grippers hold it.
struct object_spec {
  std::string name;
  std::vector<shape> shapes;
  frame<> pose;
  bool fixed = false;
  int holders_needed = 1;
};

// A flat goal region (visual only: no collision).
struct goal_disc {
  std::string name;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.1;
};

// RoboFactory's table: a kinematic box whose top is z = 0 (robofactory-tasks.md §0). Objects
// settle onto the top of whatever table the scene has.
[[nodiscard]] inline shape robofactory_table() {
  return shape::box(3.0225, 6.045, 0.9196, frame<>::offset(-0.12, 0, -0.4598));
}

struct scene {
  std::vector<arm_base> arms;
  std::vector<object_spec> objects;
  std::vector<goal_disc> goals;
  shape table = robofactory_table();
};

struct world_options {
  double dt = 0.05;  // s per step (RoboFactory's control rate, 20 Hz)
  // A closing gripper takes an object when its TCP lies within one of the object's shapes
  // grown by `grasp_margin` and the shape's width along the closing axis fits the opening.
  double grasp_margin = 0.005;      // m
  double release_slack = 0.003;     // m per finger: opened this far past the object, it is let go
  double slip_distance = 0.02;      // m: a grasp point further than this from where it holds
  double slip_angle = 0.2;          // rad: or turned further than this, slips
  double support_tolerance = 0.01;  // m: a top at most this far above an object's bottom holds it
  double contact_margin = 1e-3;     // m: see collision_world
};

// One gripper's hold on an object: which arm, the object's pose in its TCP frame at the
// moment of attaching, and the width the fingers stopped at.
struct grasp {
  std::size_t arm = 0;
  frame<> object_in_tcp;
  double width = 0;
};

struct arm_state {
  joint_vector q;
  double finger = 0;                       // m, each finger (the opening is twice this)
  double command = 1;                      // the last gripper command g
  frame<> base;                            // world
  chain_frames<double, panda_dof> frames;  // in the base frame
  frame<> tcp;                             // world
};

struct object_state {
  frame<> pose;                    // world
  std::vector<grasp> holders;      // in the order they took it
  std::uint64_t ever_held_by = 0;  // latch: bit i once arm i has held it
};

// Invariants: arms_ and objects_ match the scene; every arm's q lies within the joint limits
// and its finger within the gripper's range; frames and tcp are the kinematics of q; a free
// object without holders rests on its support with only yaw in its rotation (after
// place_object: until the next step or place_arm); a holder's arm holds nothing else.
class world {
 public:
  explicit world(scene s, world_options options = {})
      : world(std::move(s), panda_model(), options) {}
  world(scene s, arm_model<panda_dof> model, world_options options = {})
      : scene_(std::move(s)), model_(std::move(model)), options_(options) {
    const auto bad = [](const std::string& what) {
      return error::create("ltldiff::arm::world: " + what);
    };
    if (scene_.arms.empty()) throw bad("a scene has at least one arm");
    if (scene_.arms.size() > 64) throw bad("at most 64 arms");
    const world_options& opt = options_;
    const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
    const auto non_negative = [](double v) { return v >= 0 && std::isfinite(v); };
    if (!positive(opt.dt) || !positive(opt.release_slack) || !positive(opt.slip_distance) ||
        !positive(opt.slip_angle) || !non_negative(opt.grasp_margin) ||
        !non_negative(opt.support_tolerance) ||
        !(opt.contact_margin >= 0 && opt.contact_margin < 0.01))
      throw bad(
          "options: dt, release_slack, slip_distance and slip_angle must be > 0, "
          "grasp_margin and support_tolerance >= 0, contact_margin in [0, 0.01) m");
    for (const arm_part& part : model_.parts)
      if (!valid(part.geometry) ||
          (part.attached == part_frame::link && (part.link < 1 || part.link > panda_dof)))
        throw bad("arm part '" + part.name + "': invalid shape, or link outside 1..7");
    if (!valid(scene_.table)) throw bad("the table's shape is invalid");
    for (std::size_t i = 0; i < scene_.arms.size(); ++i) {
      const arm_base& b = scene_.arms[i];
      if (!std::isfinite(b.x + b.y + b.yaw) || !model_.chain.within_limits(b.q))
        throw error::create("ltldiff::arm::world: arm " + agent_name(i) +
                            ": base pose not finite or start configuration outside the limits");
      arm_state a;
      a.q = b.q;
      a.finger = model_.gripper.finger_max;
      a.base = b.pose();
      arms_.push_back(a);
      update_kinematics(i);
    }
    for (const goal_disc& g : scene_.goals)
      if (!g.centre.allFinite() || !(g.radius > 0) || !std::isfinite(g.radius))
        throw error::create("ltldiff::arm::world: goal '" + g.name +
                            "': centre must be finite and radius > 0");
    table_top_ = scene_.table.pose.translation.z() +
                 half_extent(scene_.table, scene_.table.pose, Eigen::Vector3d::UnitZ());
    for (const object_spec& o : scene_.objects) {
      if (o.shapes.empty() || o.name.empty())
        throw error::create("ltldiff::arm::world: every object has a name and a shape");
      if (o.holders_needed < 1 || o.holders_needed > 2)
        throw error::create("ltldiff::arm::world: object " + o.name + ": 1 or 2 holders");
      if (!std::all_of(o.shapes.begin(), o.shapes.end(), [](const shape& x) { return valid(x); }) ||
          !valid(shape::box(1, 1, 1, o.pose)))
        throw error::create("ltldiff::arm::world: object " + o.name +
                            ": a shape or its pose is not finite, or a size is not > 0");
      object_state st;
      st.pose = o.pose;
      if (!o.fixed) st.pose.rotation = yaw_only(o.pose.rotation);
      objects_.push_back(st);
    }
    settle();
  }

  // Per agent in order, 8 numbers: joint targets (clamped into the limits) and the gripper
  // command (clamped into [−1, 1]). A non-finite entry, or a span of another length, throws
  // before anything moves.
  void step(std::span<const double> actions) {
    if (actions.size() != arms_.size() * action_size)
      throw dimension_error::create("ltldiff::arm::world::step", "actions",
                                    arms_.size() * action_size, actions.size());
    for (std::size_t k = 0; k < actions.size(); ++k)
      if (!std::isfinite(actions[k]))
        throw error::create("ltldiff::arm::world::step: action of " + agent_name(k / action_size) +
                            ", entry " + std::to_string(k % action_size) + ", is not finite");
    const double dt = options_.dt;
    previous_finger_.resize(arms_.size());
    for (std::size_t i = 0; i < arms_.size(); ++i) {
      arm_state& a = arms_[i];
      const double* act = actions.data() + i * action_size;
      const joint_vector target = model_.chain.clamp(Eigen::Map<const joint_vector>(act));
      const joint_vector reach = model_.chain.velocity_limits() * dt;
      a.q += (target - a.q).cwiseMax(-reach).cwiseMin(reach);
      a.q = model_.chain.clamp(a.q);
      a.command = std::clamp(act[panda_dof], -1.0, 1.0);
      const gripper_model& g = model_.gripper;
      const double goal = std::max(g.finger_min, g.finger_target(a.command));
      const double move = g.finger_speed * dt;
      previous_finger_[i] = a.finger;
      a.finger = std::clamp(goal, a.finger - move, a.finger + move);
      a.finger = std::clamp(a.finger, g.finger_min, g.finger_max);
      update_kinematics(i);
    }
    for (std::size_t i = 0; i < arms_.size(); ++i) update_grasp(i);
    carry();
    settle();
    ++steps_;
    collision_.invalidate();
  }
  void step(const Eigen::Ref<const Eigen::VectorXd>& actions) {
    step(std::span<const double>(actions.data(), static_cast<std::size_t>(actions.size())));
  }

  [[nodiscard]] std::size_t arms() const noexcept { return arms_.size(); }
  [[nodiscard]] std::size_t objects() const noexcept { return objects_.size(); }
  [[nodiscard]] const arm_state& arm(std::size_t i) const { return arms_.at(i); }
  [[nodiscard]] const object_state& object(std::size_t j) const { return objects_.at(j); }
  [[nodiscard]] const object_spec& object_spec_of(std::size_t j) const {
    return scene_.objects.at(j);
  }
  [[nodiscard]] const std::vector<goal_disc>& goals() const noexcept { return scene_.goals; }
  [[nodiscard]] const scene& scene_spec() const noexcept { return scene_; }
  [[nodiscard]] const arm_model<panda_dof>& model() const noexcept { return model_; }
  [[nodiscard]] const world_options& options() const noexcept { return options_; }
  [[nodiscard]] long steps() const noexcept { return steps_; }
  [[nodiscard]] double time() const noexcept { return double(steps_) * options_.dt; }

  // Puts arm i at joint positions q (clamped into the limits) at once, without a step: the
  // kinematics and the objects it carries follow (and a grasp pulled apart slips, as in a
  // step); no grasp starts. For finite differences and look-ahead on a copy of the world.
  template <class Derived>
  void place_arm(std::size_t i, const Eigen::MatrixBase<Derived>& q) {
    detail::check_size<panda_dof>("ltldiff::arm::world::place_arm", q);
    if (!q.allFinite()) throw error::create("ltldiff::arm::world::place_arm: joints not finite");
    arms_.at(i).q = model_.chain.clamp(q);
    update_kinematics(i);
    carry();
    settle();
    collision_.invalidate();
  }

  // Puts free object j at `pose` at once, without a step and without settling, as a recorded
  // state shows it (demonstration files): it stays there, rotation and all, until the next step
  // or place_arm settles it again. A fixed or held object, an index out of range and a pose that
  // is not finite or not a rotation are refused by name.
  void place_object(std::size_t j, const frame<>& pose) {
    const std::string where = "ltldiff::arm::world::place_object: ";
    if (j >= objects_.size())
      throw error::create(where + "object " + std::to_string(j) + " out of range (the scene has " +
                          std::to_string(objects_.size()) + ")");
    const object_spec& o = scene_.objects[j];
    if (o.fixed) throw error::create(where + "object " + o.name + " is fixed");
    if (!objects_[j].holders.empty())
      throw error::create(where + "object " + o.name + " is held (place its holder instead)");
    if (!valid(shape::box(1, 1, 1, pose)))
      throw error::create(where + "object " + o.name + ": pose not finite or not a rotation");
    objects_[j].pose = pose;
    collision_.invalidate();
  }

  // The object's index by name; ltldiff::error naming it and the scene's objects if absent.
  [[nodiscard]] std::size_t object_index(std::string_view name) const {
    for (std::size_t j = 0; j < scene_.objects.size(); ++j)
      if (scene_.objects[j].name == name) return j;
    std::string known;
    for (const object_spec& o : scene_.objects) known += (known.empty() ? "" : ", ") + o.name;
    throw error::create("ltldiff::arm::world: no object '" + std::string(name) +
                        "' (objects: " + known + ")");
  }
  [[nodiscard]] const goal_disc& goal(std::string_view name) const {
    for (const goal_disc& g : scene_.goals)
      if (g.name == name) return g;
    throw error::create("ltldiff::arm::world: no goal '" + std::string(name) + "'");
  }

  // True if arm i holds object j now.
  [[nodiscard]] bool holds(std::size_t arm, std::size_t object) const {
    for (const grasp& g : objects_.at(object).holders)
      if (g.arm == arm) return true;
    return false;
  }
  // The object arm i holds, or npos.
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
  [[nodiscard]] std::size_t held_by(std::size_t arm) const {
    for (std::size_t j = 0; j < objects_.size(); ++j)
      if (holds(arm, j)) return j;
    return npos;
  }

  // The object's lowest point and its shapes' highest point (world z).
  [[nodiscard]] double bottom(std::size_t j) const { return z_extent(j, -1); }
  [[nodiscard]] double top(std::size_t j) const { return z_extent(j, +1); }

  // World poses of arm i's collision proxies, in the order of model().parts.
  [[nodiscard]] std::vector<frame<>> part_poses(std::size_t i) const {
    std::vector<frame<>> poses;
    place_parts(model_, arms_.at(i).base, arms_[i].frames, arms_[i].finger, poses);
    return poses;
  }

  // Every contact that counts: arm–arm, arm–object (not an object with the arm holding it),
  // object–object (not two fixed ones), arm–table (not an arm's base, which stands on it).
  // Objects never count against the table: they rest on it, and fixed ones stand in it.
  [[nodiscard]] std::vector<collision_pair> collisions() const {
    return collision().collisions([this](const body_part& a, const body_part& b) {
      if (a.kind == body_kind::arm && b.kind == body_kind::table)
        return !model_.parts[std::size_t(a.part)].touches_table;
      if (a.kind == body_kind::arm && b.kind == body_kind::object)
        return !holds(std::size_t(a.body), std::size_t(b.body));
      if (a.kind == body_kind::object && b.kind == body_kind::object)
        return a.body != b.body && !(scene_.objects[std::size_t(a.body)].fixed &&
                                     scene_.objects[std::size_t(b.body)].fixed);
      if (a.kind == body_kind::object && b.kind == body_kind::table) return false;
      return true;
    });
  }
  // The smallest distance between the proxies of two arms (m; 0 when touching).
  [[nodiscard]] double arm_distance(std::size_t a, std::size_t b) const {
    return collision().arm_distance(a, b);
  }
  // "panda-1 hand", "cubeA", "pot (shape 2)", "table".
  [[nodiscard]] std::string describe(const body_part& p) const {
    switch (p.kind) {
      case body_kind::arm:
        return agent_name(std::size_t(p.body)) + ' ' + model_.parts.at(std::size_t(p.part)).name;
      case body_kind::object: {
        const object_spec& o = scene_.objects.at(std::size_t(p.body));
        return o.shapes.size() == 1 ? o.name : o.name + " (shape " + std::to_string(p.part) + ')';
      }
      case body_kind::table:
        return "table";
    }
    return {};
  }
  [[nodiscard]] std::string describe(const collision_pair& c) const {
    return describe(c.a) + " – " + describe(c.b);
  }

  // Agent i's observation (docs/arm.md, "Observations"): own joints (7), opening (1), TCP
  // position and wxyz quaternion (7); per object its position and quaternion (7) and whether
  // this agent holds it (1); per goal its centre (2). World frame throughout.
  [[nodiscard]] Eigen::VectorXd observation(std::size_t i) const {
    const arm_state& a = arms_.at(i);
    Eigen::VectorXd o(observation_size());
    Eigen::Index k = 0;
    const auto put = [&](const auto& v) {
      o.segment(k, v.size()) = v;
      k += v.size();
    };
    put(a.q);
    o[k++] = 2 * a.finger;
    put(a.tcp.translation);
    put(to_wxyz(a.tcp.rotation));
    for (std::size_t j = 0; j < objects_.size(); ++j) {
      put(objects_[j].pose.translation);
      put(to_wxyz(objects_[j].pose.rotation));
      o[k++] = holds(i, j) ? 1.0 : 0.0;
    }
    for (const goal_disc& g : scene_.goals) put(g.centre);
    return o;
  }
  // The names of observation(i)'s entries, in order: q1..q7, opening, tcp_x, tcp_y, tcp_z,
  // tcp_qw..tcp_qz, per object <name>_x.._z, <name>_qw.._qz, <name>_held, per goal <goal>_x, _y.
  [[nodiscard]] std::vector<std::string> observation_names() const {
    std::vector<std::string> names;
    static_assert(panda_dof < 10, "one digit per joint name");
    for (int k = 1; k <= panda_dof; ++k) names.push_back(std::string{'q', char('0' + k)});
    names.emplace_back("opening");
    const auto pose = [&names](const std::string& prefix) {
      for (const char* c : {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"})
        names.push_back(prefix + c);
    };
    pose("tcp");
    for (const object_spec& o : scene_.objects) {
      pose(o.name);
      names.push_back(o.name + "_held");
    }
    for (const goal_disc& g : scene_.goals) {
      names.push_back(g.name + "_x");
      names.push_back(g.name + "_y");
    }
    return names;
  }
  [[nodiscard]] Eigen::Index observation_size() const noexcept {
    return 15 + 8 * Eigen::Index(objects_.size()) + 2 * Eigen::Index(scene_.goals.size());
  }

  [[nodiscard]] static std::string agent_name(std::size_t i) {
    return "panda-" + std::to_string(i);
  }

 private:
  void update_kinematics(std::size_t i) {
    arm_state& a = arms_[i];
    forward_kinematics(model_.chain, a.q, a.frames);
    a.tcp = a.base * a.frames.tcp;
  }

  static Eigen::Matrix3d yaw_only(const Eigen::Matrix3d& r) {
    // The heading of the object's x axis, or of its y axis if x points (nearly) up.
    Eigen::Vector3d x = r.col(0);
    if (std::hypot(x.x(), x.y()) < 1e-6) x = r.col(1).cross(Eigen::Vector3d::UnitZ());
    return frame<>::rotation_z(std::atan2(x.y(), x.x())).rotation;
  }

  // The width of the shape between arm i's fingers (closing_width along its closing axis), if
  // its TCP lies within the shape (grown by the grasp margin); else a negative number.
  double bracketed_width(std::size_t i, std::size_t j, std::size_t& shape_index) const {
    const arm_state& a = arms_[i];
    const Eigen::Vector3d p = a.tcp.translation, closing = a.tcp.rotation.col(1),
                          across = a.tcp.rotation.col(0);
    double best = -1, best_distance = std::numeric_limits<double>::infinity();
    const object_spec& o = scene_.objects[j];
    for (std::size_t k = 0; k < o.shapes.size(); ++k) {
      const frame<> w = objects_[j].pose * o.shapes[k].pose;
      if (!contains(o.shapes[k], w, p, options_.grasp_margin)) continue;
      const double d = (w.translation - p).norm();
      if (d < best_distance) {
        best_distance = d;
        best = closing_width(o.shapes[k], w, p, closing, across, model_.gripper.pad_width);
        shape_index = k;
      }
    }
    return best;
  }

  void release(std::size_t j, std::size_t arm) {
    auto& h = objects_[j].holders;
    h.erase(std::remove_if(h.begin(), h.end(), [arm](const grasp& g) { return g.arm == arm; }),
            h.end());
  }

  // Attach, hold or release for arm i after its fingers moved.
  void update_grasp(std::size_t i) {
    arm_state& a = arms_[i];
    const std::size_t held = held_by(i);
    if (held != npos) {
      const grasp* g = nullptr;
      for (const grasp& h : objects_[held].holders)
        if (h.arm == i) g = &h;
      if (a.finger > g->width / 2 + options_.release_slack) {
        release(held, i);
      } else {
        a.finger = std::max(a.finger, g->width / 2);  // the object stops the fingers
      }
      return;
    }
    if (!(a.finger < previous_finger_[i])) return;  // only a closing gripper takes an object
    std::size_t best = npos;
    double best_width = 0, best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < objects_.size(); ++j) {
      if (scene_.objects[j].fixed) continue;
      std::size_t k = 0;
      const double w = bracketed_width(i, j, k);
      // It must have been clear of the fingers before they closed onto it (so a grasp that
      // slipped is not taken again by fingers still closed on the object's width).
      if (w <= 0 || w >= 2 * previous_finger_[i] || a.finger > w / 2) continue;
      const double d = (objects_[j].pose.translation - a.tcp.translation).norm();
      if (d < best_distance) best = j, best_width = w, best_distance = d;
    }
    if (best == npos) return;
    a.finger = best_width / 2;
    objects_[best].holders.push_back({i, a.tcp.inverse() * objects_[best].pose, best_width});
    objects_[best].ever_held_by |= std::uint64_t(1) << i;
  }

  // Held objects follow their holders; a two-handed object waits for its second holder, and
  // grasps that pull apart (or away from a waiting object) slip.
  void carry() {
    for (std::size_t j = 0; j < objects_.size(); ++j) {
      object_state& o = objects_[j];
      if (o.holders.empty()) continue;
      std::vector<frame<>> implied;
      for (const grasp& g : o.holders) implied.push_back(arms_[g.arm].tcp * g.object_in_tcp);
      const auto apart = [this](const frame<>& x, const frame<>& y) {
        return (x.translation - y.translation).norm() > options_.slip_distance ||
               rotation_error(x.rotation, y.rotation).norm() > options_.slip_angle;
      };
      if (int(o.holders.size()) < scene_.objects[j].holders_needed) {
        // Too few hands to move it: it rests where it is (settle), and a grasp that moves away
        // from it slips.
        for (std::size_t k = o.holders.size(); k-- > 0;)
          if (apart(implied[k], o.pose)) o.holders.erase(o.holders.begin() + std::ptrdiff_t(k));
        continue;
      }
      std::vector<frame<>> tcps, grips;
      for (const grasp& g : o.holders) {
        tcps.push_back(arms_[g.arm].tcp);
        grips.push_back(g.object_in_tcp);
      }
      const detail::carry_geometry c = detail::carried_pose(tcps, grips);
      bool held = true;
      for (std::size_t k = 0; k < tcps.size(); ++k) {
        const detail::grip_drift d = detail::drift(c, tcps[k], grips[k]);
        held = held && 2 * d.offset.norm() <= options_.slip_distance &&
               d.turn.norm() <= options_.slip_angle;
      }
      if (!held) {
        o.holders.clear();  // pulled apart: it slips from every hand and falls
        continue;
      }
      o.pose = c.pose;
    }
  }

  double z_extent(std::size_t j, int sign) const {
    const object_spec& o = scene_.objects.at(j);
    double z = sign > 0 ? -std::numeric_limits<double>::infinity()
                        : std::numeric_limits<double>::infinity();
    for (const shape& s : o.shapes) {
      const frame<> w = objects_[j].pose * s.pose;
      const double h = half_extent(s, w, Eigen::Vector3d::UnitZ());
      z = sign > 0 ? std::max(z, w.translation.z() + h) : std::min(z, w.translation.z() - h);
    }
    return z;
  }

  // Every free object with fewer holders than it needs (none, or one of a two-handed object's
  // two) comes to rest on the highest support under its footprint — the table top, or the
  // top of any shape of another object — at most `support_tolerance` above its bottom, with its
  // yaw kept. Lowest objects first, so a stack settles from the bottom up.
  void settle() {
    std::vector<std::size_t> order;
    for (std::size_t j = 0; j < objects_.size(); ++j)
      if (!scene_.objects[j].fixed &&
          int(objects_[j].holders.size()) < scene_.objects[j].holders_needed)
        order.push_back(j);
    for (std::size_t j : order) objects_[j].pose.rotation = yaw_only(objects_[j].pose.rotation);
    std::stable_sort(order.begin(), order.end(),
                     [this](std::size_t a, std::size_t b) { return bottom(a) < bottom(b); });
    for (std::size_t j : order) {
      const double low = bottom(j);
      std::vector<std::vector<Eigen::Vector2d>> mine;
      for (const shape& s : scene_.objects[j].shapes)
        mine.push_back(footprint(s, objects_[j].pose * s.pose));
      double support = table_top_;
      for (std::size_t m = 0; m < objects_.size(); ++m) {
        if (m == j) continue;
        for (const shape& s : scene_.objects[m].shapes) {
          const frame<> w = objects_[m].pose * s.pose;
          const double t = w.translation.z() + half_extent(s, w, Eigen::Vector3d::UnitZ());
          if (t <= support || t > low + options_.support_tolerance) continue;
          const std::vector<Eigen::Vector2d> theirs = footprint(s, w);
          for (const auto& f : mine)
            if (overlap(f, theirs)) {
              support = t;
              break;
            }
        }
      }
      objects_[j].pose.translation.z() += support - low;
    }
  }

  // The collision model, built on first use and reset by every step (poses change); copies of
  // the world rebuild their own.
  struct collision_cache {
    std::unique_ptr<collision_world> model;
    collision_cache() = default;
    collision_cache(const collision_cache&) {}
    collision_cache& operator=(const collision_cache&) {
      model.reset();
      return *this;
    }
    collision_cache(collision_cache&&) noexcept = default;
    collision_cache& operator=(collision_cache&&) noexcept = default;
    void invalidate() { dirty = true; }
    bool dirty = true;
  };
  const collision_world& collision() const {
    if (!collision_.model) {
      std::vector<std::vector<shape>> arm_shapes(arms_.size());
      for (auto& s : arm_shapes)
        for (const arm_part& p : model_.parts) s.push_back(p.geometry);
      std::vector<std::vector<shape>> object_shapes;
      for (const object_spec& o : scene_.objects) object_shapes.push_back(o.shapes);
      collision_.model = std::make_unique<collision_world>(arm_shapes, object_shapes, scene_.table,
                                                           options_.contact_margin);
      collision_.dirty = true;
    }
    if (collision_.dirty) {
      for (std::size_t i = 0; i < arms_.size(); ++i)
        collision_.model->set_arm_parts(i, part_poses(i));
      for (std::size_t j = 0; j < objects_.size(); ++j)
        collision_.model->set_object_pose(j, objects_[j].pose);
      collision_.dirty = false;
    }
    return *collision_.model;
  }

  scene scene_;
  arm_model<panda_dof> model_;
  world_options options_;
  std::vector<arm_state> arms_;
  std::vector<object_state> objects_;
  std::vector<double> previous_finger_;
  double table_top_ = 0;
  long steps_ = 0;
  mutable collision_cache collision_;
};

}  // namespace ltldiff::arm

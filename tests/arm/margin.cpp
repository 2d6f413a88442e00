#include "ltldiff/arm/margin.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <catch2/catch.hpp>

#include "ltldiff/arm/tasks/common.hpp"
#include "world_driver.hpp"

using namespace ltldiff::arm;
using namespace ltldiff::arm::test;

namespace {

// Central differences of f(world) over every joint of every arm, the world copied and each arm
// placed (carried objects follow), against the analytic gradient.
template <class F>
double worst_gradient_error(const world& w, F f, const Eigen::RowVectorXd& gradient) {
  const double h = 1e-6;
  double worst = 0;
  for (std::size_t i = 0; i < w.arms(); ++i)
    for (int k = 0; k < 7; ++k) {
      const double fd = (at_joint(w, f, i, k, h) - at_joint(w, f, i, k, -h)) / (2 * h);
      worst = std::max(worst, std::abs(fd - gradient[Eigen::Index(7 * i) + k]));
    }
  return worst;
}

const double pi = std::numbers::pi;

}  // namespace

TEST_CASE("points of a two-handed object move as the world carries it", "[arm][margin]") {
  object_spec bar{"bar",
                  {shape::box(0.5, 0.04, 0.1)},
                  frame<>::offset(0, 0, 0.05) * frame<>::rotation_z(pi / 2)};
  bar.holders_needed = 2;
  world w(scene{facing(), {bar}, {}});
  const Vector3d end0(0, -0.2, 0.07), end1(0, 0.2, 0.07), up(0, 0, 0.15);
  drive(w, {reach(w, 0, end0), reach(w, 1, end1)}, {1, 1});
  drive(w, {reach(w, 0, end0), reach(w, 1, end1)}, {-1, -1}, 20);
  // Lifted a little unevenly, so the bar is tilted and both hands turn it.
  move_linear(w, {end0 + up, end1 + up + Vector3d(0, 0, 0.01)}, {-1, -1});
  REQUIRE(w.object(0).holders.size() == 2);
  const Vector3d local(0.2, 0.01, 0.05);
  const tracked_point p = margin_context(w).object_point(0, local);
  CHECK(p.jacobian.leftCols<7>().norm() > 0.1);
  CHECK(p.jacobian.rightCols<7>().norm() > 0.1);
  for (int axis = 0; axis < 3; ++axis) {
    const auto coordinate_of = [&](const world& s) { return s.object(0).pose.apply(local)[axis]; };
    CHECK(worst_gradient_error(w, coordinate_of, p.jacobian.row(axis)) < 1e-6);
  }
  // Its tilt (Lift Barrier's "stable"): the angle of its local z from world z, and the margin's
  // gradient through both hands. The bar turns with its first holder: panda-0's wrist tilts it
  // (0.05 rad, within the slip limits).
  world v = w;
  joint_vector q0 = v.arm(0).q;
  q0[5] += 0.05;
  v.place_arm(0, q0);
  REQUIRE(v.object(0).holders.size() == 2);
  const margin stable = tasks::tilt_below(margin_context(v), 0, 10 * tasks::degree);
  const double tilt = std::acos(std::clamp(v.object(0).pose.rotation(2, 2), -1.0, 1.0));
  CHECK(tilt > 0.01);
  CHECK(stable.value == Approx(10 * tasks::degree - tilt).margin(1e-9));
  const auto stable_of = [](const world& s) {
    return tasks::tilt_below(margin_context(s), 0, 10 * tasks::degree).value;
  };
  CHECK(worst_gradient_error(v, stable_of, stable.gradient) < 1e-6);
}

TEST_CASE("the grasp margin's gradient through the TCP, the closing axis and a carrier",
          "[arm][margin]") {
  // Arm 1 carries a block in the air; arm 0's open gripper is 5 cm beside it (the distance
  // term) and then around it (the width term: the block is turned and not square, so its width
  // across the closing axis changes as either hand turns). Both wrists are tilted off top-down.
  const object_spec cube{"block",
                         {shape::box(0.03, 0.05, 0.04)},
                         frame<>::offset(0, 0.1, 0.02) * frame<>::rotation_z(0.3)};
  world w(scene{facing(), {cube}, {}});
  drive(w, {w.arm(0).q, reach(w, 1, Vector3d(0, 0.1, 0.02))}, {1, 1});
  drive(w, {w.arm(0).q, reach(w, 1, Vector3d(0, 0.1, 0.02))}, {1, -1}, 20);
  REQUIRE(w.holds(1, 0));
  move_linear(w, {w.arm(0).tcp.translation, Vector3d(0, 0.02, 0.2)}, {1, -1});
  joint_vector tilted = w.arm(1).q;
  tilted[4] += 0.1;
  w.place_arm(1, tilted);
  REQUIRE(w.holds(1, 0));
  const auto grasp_of_arm0 = [](const world& s) {
    return grasp_margin(margin_context(s), 0, 0).value;
  };
  for (const double gap : {0.05, 0.0}) {
    world v = w;
    joint_vector q = reach(v, 0, v.object(0).pose.translation + Vector3d(0, -gap, 0.005));
    q[4] += 0.08;
    v.place_arm(0, q);
    REQUIRE_FALSE(v.holds(0, 0));
    const margin m = grasp_margin(margin_context(v), 0, 0);
    INFO("gap " << gap << ", margin " << m.value);
    CHECK(m.value < 0);
    CHECK(m.gradient.leftCols<7>().norm() > 1e-3);
    CHECK(m.gradient.rightCols<7>().norm() > 1e-3);  // the carrier moves the cube
    CHECK(worst_gradient_error(v, grasp_of_arm0, m.gradient) < 1e-6);
  }
  // Held: the grasp's drift is 0 while carried rigidly, so the margin is the release slack.
  const margin held = grasp_margin(margin_context(w), 1, 0);
  CHECK(held.value == Approx(2 * w.options().release_slack));
  CHECK(held.gradient.norm() == 0);
}

TEST_CASE("signed distances to every shape kind, with gradients", "[arm][margin]") {
  world w(scene{{front_arm()}, {}, {}});
  const margin_context c(w);
  const tracked_point tcp = c.tcp(0);  // at (0, 0, 0.17)
  const frame<> below = frame<>::offset(0, 0, 0.07) * frame<>::rotation_x(0.4);
  for (const shape& s :
       {shape::box(0.1, 0.2, 0.1), shape::cylinder(0.05, 0.1), shape::capsule(0.05, 0.1)}) {
    const margin d = signed_distance(s, below, tcp);
    CHECK(d.value > 0);
    CHECK(d.value < 0.1);
    const auto distance_of = [&](const world& v) {
      return signed_distance(s, below, margin_context(v).tcp(0)).value;
    };
    CHECK(worst_gradient_error(w, distance_of, d.gradient) < 1e-6);
  }
  // Inside: negative, the depth to the nearest face.
  CHECK(signed_distance(shape::box(0.1, 0.1, 0.1), frame<>::offset(0, 0, 0.18), tcp).value ==
        Approx(-0.05 + (0.18 - tcp.value.z())));
}

TEST_CASE("the held margin crosses zero where a two-handed grasp slips", "[arm][margin]") {
  object_spec bar{"bar",
                  {shape::box(0.5, 0.04, 0.1)},
                  frame<>::offset(0, 0, 0.05) * frame<>::rotation_z(pi / 2)};
  bar.holders_needed = 2;
  world w(scene{facing(), {bar}, {}});
  const Vector3d end0(0, -0.2, 0.07), end1(0, 0.2, 0.07), up(0, 0, 0.2);
  drive(w, {reach(w, 0, end0), reach(w, 1, end1)}, {1, 1});
  drive(w, {reach(w, 0, end0), reach(w, 1, end1)}, {-1, -1}, 20);
  move_linear(w, {end0 + up, end1 + up}, {-1, -1});
  REQUIRE(w.object(0).holders.size() == 2);
  // Panda-1's TCP pulled away along y by s: the grasps' implied poses part by s. The margin of
  // both holds is slip_distance − s (within the release slack's cap) and turns negative exactly
  // where the world lets the bar go.
  for (const double s : {0.004, 0.010, 0.019, 0.021}) {
    world v = w;
    v.place_arm(1, reach(v, 1, end1 + up + Vector3d(0, s, 0)));
    const bool held = v.object(0).holders.size() == 2;
    INFO("pulled " << s);
    CHECK(held == (s < v.options().slip_distance));
    if (!held) continue;
    for (std::size_t i : {0u, 1u}) {
      const margin m = grasp_margin(margin_context(v), i, 0);
      CHECK(m.value ==
            Approx(std::min(2 * v.options().release_slack, v.options().slip_distance - s))
                .margin(2e-5));
    }
    const auto of = [](const world& x) { return grasp_margin(margin_context(x), 1, 0).value; };
    if (v.options().slip_distance - s < 2 * v.options().release_slack)
      CHECK(worst_gradient_error(v, of, grasp_margin(margin_context(v), 1, 0).gradient) < 1e-6);
  }
}

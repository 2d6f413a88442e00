#include "ltldiff/arm/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "world_driver.hpp"

using namespace ltldiff::arm;
using namespace ltldiff::arm::test;
using Eigen::Vector3d;

namespace {

const shape cube = shape::box(0.04, 0.04, 0.04);

object_spec cube_at(const char* name, double x, double y, double z, double yaw = 0) {
  return {name, {cube}, frame<>::offset(x, y, z) * frame<>::rotation_z(yaw)};
}

}  // namespace

TEST_CASE("joints move toward their targets within the velocity limits", "[arm][world]") {
  world w(scene{{front_arm()}, {}, {}});
  const joint_vector start = w.arm(0).q;
  joint_vector target = start;
  target[0] += 1.0;   // 2.175 rad/s · 0.05 s = 0.10875 a step
  target[5] -= 0.05;  // within one step: reached exactly
  target[3] = 10;     // beyond the limit: clamped to −0.0698 first
  std::vector<double> act(target.data(), target.data() + 7);
  act.push_back(1);
  w.step(act);
  CHECK(w.arm(0).q[0] == Approx(start[0] + 0.10875));
  CHECK(w.arm(0).q[5] == start[5] - 0.05);
  CHECK(w.arm(0).q[3] == Approx(start[3] + 0.10875));
  CHECK(w.arm(0).q[1] == start[1]);
  for (int n = 0; n < 40; ++n) w.step(act);
  CHECK(w.arm(0).q[0] == start[0] + 1.0);
  CHECK(w.arm(0).q[3] == -0.0698);
  CHECK(w.steps() == 41);
  CHECK(w.time() == Approx(2.05));
  // The TCP follows the joints.
  CHECK((w.arm(0).tcp.translation -
         (w.arm(0).base * tcp_pose(w.model().chain, w.arm(0).q)).translation)
            .norm() < 1e-12);
}

TEST_CASE("the gripper command maps to a finger target reached at 0.2 m/s", "[arm][world]") {
  world w(scene{{front_arm()}, {}, {}});
  CHECK(w.arm(0).finger == 0.04);
  const joint_vector rest = panda_rest_pose();
  std::vector<double> act(rest.data(), rest.data() + 7);
  act.push_back(-1);  // target −0.01: past the closed stop
  const double expected[] = {0.03, 0.02, 0.01, 0.0, 0.0};
  for (double f : expected) {
    w.step(act);
    CHECK(w.arm(0).finger == Approx(f).margin(1e-15));
  }
  act[7] = 0;  // target 0.015
  w.step(act);
  w.step(act);
  CHECK(w.arm(0).finger == Approx(0.015));
  CHECK(w.arm(0).command == 0);
  act[7] = 7;  // clamped to +1
  for (int n = 0; n < 5; ++n) w.step(act);
  CHECK(w.arm(0).finger == 0.04);
  CHECK(w.arm(0).command == 1);
}

TEST_CASE("grasp, lift, carry and release a cube", "[arm][world]") {
  world w(scene{{front_arm()}, {cube_at("cubeA", 0, 0, 0.3, 0.3)}, {}});
  // Made in the air, the cube settled onto the table with its yaw.
  CHECK(w.object(0).pose.translation.z() == Approx(0.02));
  CHECK(rotation_error(frame<>::rotation_z(0.3).rotation, w.object(0).pose.rotation).norm() <
        1e-12);
  const joint_vector above = reach(w, 0, Vector3d(0, 0, 0.12));
  drive(w, {above}, {1});
  const joint_vector at = reach(w, 0, Vector3d(0, 0, 0.02));
  drive(w, {at}, {1});
  CHECK(w.held_by(0) == world::npos);
  CHECK(w.collisions().empty());
  // Closing: the fingers stop at the width of the cube between their 0.02-wide pads. Turned
  // 0.3 against them, its faces cross the pads' strip |x| ≤ 0.01 as the lines
  // y cos 0.3 ∓ x sin 0.3 = ±0.02 (its corners lie outside the strip): 2 (0.02 + 0.01 sin 0.3) /
  // cos 0.3 between the strip's edges, less than its whole width 0.04 (cos 0.3 + sin 0.3).
  drive(w, {at}, {-1}, 20);
  REQUIRE(w.holds(0, 0));
  CHECK(2 * w.arm(0).finger == Approx(2 * (0.02 + 0.01 * std::sin(0.3)) / std::cos(0.3)));
  CHECK(w.object(0).ever_held_by == 1);
  // Lifted and carried 0.1 along y, it keeps its place in the hand.
  const frame<> in_hand = w.arm(0).tcp.inverse() * w.object(0).pose;
  drive(w, {reach(w, 0, Vector3d(0, 0.1, 0.2))}, {-1});
  CHECK(w.object(0).pose.translation.z() > 0.19);
  CHECK(((w.arm(0).tcp * in_hand).translation - w.object(0).pose.translation).norm() < 1e-12);
  CHECK(w.collisions().empty());
  // Opened: released, it falls onto the table below, yaw kept, and the latch stays.
  drive(w, {reach(w, 0, Vector3d(0, 0.1, 0.2))}, {1}, 20);
  CHECK_FALSE(w.holds(0, 0));
  CHECK(w.object(0).pose.translation.z() == Approx(0.02));
  CHECK(w.object(0).pose.translation.y() == Approx(0.1).margin(1e-3));
  CHECK(w.object(0).ever_held_by == 1);
}

TEST_CASE("what the gripper cannot take", "[arm][world]") {
  // Too wide for the 0.08 opening; and a cube the TCP is 1 cm beside.
  world w(scene{{front_arm()},
                {{"wide", {shape::box(0.09, 0.09, 0.04)}, frame<>::offset(0, 0, 0.02)},
                 cube_at("cubeA", 0.15, 0, 0.02)},
                {}});
  const joint_vector at = reach(w, 0, Vector3d(0, 0, 0.02));
  drive(w, {at}, {1});
  drive(w, {at}, {-1}, 20);
  CHECK(w.held_by(0) == world::npos);
  CHECK(w.arm(0).finger == 0);
  const joint_vector beside = reach(w, 0, Vector3d(0.15 + 0.02 + 0.01, 0, 0.02));
  drive(w, {beside}, {1});
  drive(w, {beside}, {-1}, 20);
  CHECK(w.held_by(0) == world::npos);
}

TEST_CASE("a released cube settles on the highest support under it", "[arm][world]") {
  const auto drop = [](double offset) {
    world w(
        scene{{front_arm()}, {cube_at("cubeA", 0, 0, 0.02), cube_at("cubeB", 0.12, 0, 0.02)}, {}});
    drive(w, {reach(w, 0, Vector3d(0, 0, 0.02))}, {1});
    drive(w, {reach(w, 0, Vector3d(0, 0, 0.02))}, {-1}, 20);
    REQUIRE(w.holds(0, 0));
    drive(w, {reach(w, 0, Vector3d(0.12 + offset, 0, 0.12))}, {-1});
    drive(w, {reach(w, 0, Vector3d(0.12 + offset, 0, 0.12))}, {1}, 20);
    REQUIRE_FALSE(w.holds(0, 0));
    return w.object(0).pose.translation;
  };
  CHECK(drop(0).z() == Approx(0.06));
  CHECK(drop(0.035).z() == Approx(0.06));  // off centre, still over B: it stays there
  CHECK(drop(0.035).x() == Approx(0.155).margin(1e-3));
  CHECK(drop(0.045).z() == Approx(0.02));  // beyond B's edge: onto the table
}

TEST_CASE("a two-handed object moves only with both hands", "[arm][world]") {
  // Two arms facing each other across y (LiftBarrier's bases), a bar between their rest TCPs.
  const shape bar = shape::box(0.04, 0.5, 0.1);
  object_spec barrier{"barrier", {bar}, frame<>::offset(0, 0, 0.05)};
  barrier.holders_needed = 2;
  const double pi = std::numbers::pi;
  world w(scene{{{0, -0.75, pi / 2, panda_rest_pose()}, {0, 0.75, -pi / 2, panda_rest_pose()}},
                {barrier},
                {}});
  const Vector3d end0(0, -0.2, 0.07), end1(0, 0.2, 0.07);
  drive(w, {reach(w, 0, end0), reach(w, 1, end1)}, {1, 1});
  drive(w, {reach(w, 0, end0), reach(w, 1, end1)}, {-1, -1}, 20);
  REQUIRE(w.holds(0, 0));
  REQUIRE(w.holds(1, 0));
  CHECK(2 * w.arm(0).finger == Approx(0.04));
  // Both lift 0.2: it rises with them.
  const Vector3d up(0, 0, 0.2);
  move_linear(w, {end0 + up, end1 + up}, {-1, -1});
  CHECK(w.object(0).pose.translation.z() == Approx(0.25).margin(1e-4));
  CHECK(w.collisions().empty());
  // One lets go: it falls, and the other hand's grasp slips.
  drive(w, {reach(w, 0, end0 + up), reach(w, 1, end1 + up)}, {1, -1}, 20);
  CHECK(w.object(0).pose.translation.z() == Approx(0.05));
  CHECK_FALSE(w.holds(1, 0));
  // One hand alone: it does not come up, and that grasp slips.
  world alone(scene{{{0, -0.75, pi / 2, panda_rest_pose()}, {0, 0.75, -pi / 2, panda_rest_pose()}},
                    {barrier},
                    {}});
  drive(alone, {reach(alone, 0, end0), alone.arm(1).q}, {1, 1});
  drive(alone, {reach(alone, 0, end0), alone.arm(1).q}, {-1, 1}, 20);
  REQUIRE(alone.holds(0, 0));
  drive(alone, {reach(alone, 0, end0 + up), alone.arm(1).q}, {-1, 1});
  CHECK(alone.object(0).pose.translation.z() == Approx(0.05));
  CHECK_FALSE(alone.holds(0, 0));
  CHECK(alone.object(0).ever_held_by == 1);
}

TEST_CASE("hands at different heights tilt a two-handed object; pulled apart, they lose it",
          "[arm][world]") {
  object_spec barrier{"barrier", {shape::box(0.04, 0.5, 0.1)}, frame<>::offset(0, 0, 0.05)};
  barrier.holders_needed = 2;
  const double pi = std::numbers::pi;
  world w(scene{{{0, -0.75, pi / 2, panda_rest_pose()}, {0, 0.75, -pi / 2, panda_rest_pose()}},
                {barrier},
                {}});
  const Vector3d end0(0, -0.2, 0.07), end1(0, 0.2, 0.07), up(0, 0, 0.2);
  drive(w, {reach(w, 0, end0), reach(w, 1, end1)}, {1, 1});
  drive(w, {reach(w, 0, end0), reach(w, 1, end1)}, {-1, -1}, 20);
  move_linear(w, {end0 + up, end1 + up}, {-1, -1});
  REQUIRE(w.object(0).holders.size() == 2);
  // Panda-1's end 8 cm higher: the bar pivots about the closing axes (world x) by
  // asin(0.08 / 0.4), its centre halfway up, and both hands keep it.
  move_linear(w, {end0 + up, end1 + up + Vector3d(0, 0, 0.08)}, {-1, -1});
  REQUIRE(w.object(0).holders.size() == 2);
  const frame<>& pose = w.object(0).pose;
  const double tilt = std::acos(std::clamp(pose.rotation(2, 2), -1.0, 1.0));
  CHECK(tilt == Approx(std::asin(0.08 / 0.4)).margin(2e-3));
  CHECK(pose.translation.z() == Approx(0.05 + 0.2 + 0.04).margin(2e-3));
  // The long axis (local y) rises toward panda-1.
  CHECK(pose.rotation.col(1).z() == Approx(0.08 / 0.4).margin(2e-3));
  // Pulling along the bar parts the grips: it falls back onto the table.
  move_linear(w, {end0 + up + Vector3d(0, -0.05, 0), end1 + up + Vector3d(0, 0, 0.08)}, {-1, -1});
  CHECK(w.object(0).holders.empty());
  CHECK(w.object(0).pose.translation.z() == Approx(0.05));
}

TEST_CASE("held objects do not count as collisions with their holder", "[arm][world]") {
  // A post tall enough that the hand overlaps it at a centre grasp.
  world w(scene{
      {front_arm()}, {{"post", {shape::box(0.04, 0.04, 0.16)}, frame<>::offset(0, 0, 0.08)}}, {}});
  const joint_vector at = reach(w, 0, Vector3d(0, 0, 0.08));
  drive(w, {at}, {1});
  std::vector<std::string> names;
  for (const collision_pair& c : w.collisions()) names.push_back(w.describe(c));
  CHECK(names == std::vector<std::string>{"panda-0 flange – post", "panda-0 hand – post"});
  drive(w, {at}, {-1}, 20);
  REQUIRE(w.holds(0, 0));
  CHECK(w.collisions().empty());
}

TEST_CASE("same scene and actions, same bits", "[arm][world]") {
  const auto run = [] {
    world w(scene{{front_arm()}, {cube_at("cubeA", 0, 0, 0.02, 1.0)}, {{"goal", {0.1, 0.1}, 0.1}}});
    drive(w, {reach(w, 0, Vector3d(0, 0, 0.02))}, {1}, 30);
    drive(w, {reach(w, 0, Vector3d(0, 0, 0.02))}, {-1}, 20);
    drive(w, {reach(w, 0, Vector3d(0.1, 0.1, 0.2))}, {-1}, 30);
    return w.observation(0);
  };
  const Eigen::VectorXd a = run(), b = run();
  REQUIRE(a.size() == 15 + 8 + 2);
  CHECK(std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())) == 0);
  // The layout: joints, opening, TCP, the cube (pose, held flag), the goal.
  CHECK(a[7] > 0.04);  // the opening, held at the turned cube's width
  CHECK(a[7] < 0.04 * std::sqrt(2.0));
  CHECK(a[15 + 7] == 1.0);
  CHECK(a[15 + 2] > 0.19);
  CHECK(a[23] == 0.1);
  CHECK(a[24] == 0.1);
}

TEST_CASE("bad actions and scenes are refused with their place", "[arm][world]") {
  world w(scene{{front_arm(), {0.6, 0, std::numbers::pi, panda_rest_pose()}}, {}, {}});
  CHECK_THROWS_AS(w.step(std::vector<double>(8)), ltldiff::dimension_error);
  std::vector<double> act(16, 0.0);
  act[8 + 3] = std::nan("");
  CHECK_THROWS_WITH(w.step(act), Catch::Contains("panda-1, entry 3, is not finite"));
  CHECK(w.steps() == 0);
  CHECK_THROWS_AS(world(scene{}), ltldiff::error);
  joint_vector bad = panda_rest_pose();
  bad[3] = 0;
  CHECK_THROWS_WITH(world(scene{{{0, 0, 0, bad}}, {}, {}}), Catch::Contains("panda-0"));
  CHECK_THROWS_WITH(w.object_index("cubeZ"), Catch::Contains("no object 'cubeZ'"));
}

TEST_CASE("a copied world answers collision queries for itself", "[arm][world]") {
  world a(scene{{front_arm()}, {cube_at("cubeA", 0, 0, 0.02)}, {}});
  CHECK(a.collisions().empty());  // builds a's FCL model
  world b = a;
  // b's arm comes down with a finger through the cube; a's stays.
  b.place_arm(0, reach(b, 0, Vector3d(0, 0.03, 0.03)));
  CHECK_FALSE(b.collisions().empty());
  CHECK(a.collisions().empty());
  a = b;
  CHECK_FALSE(a.collisions().empty());
}

TEST_CASE("a grasp turned too far from its partner slips", "[arm][world]") {
  object_spec barrier{"barrier", {shape::box(0.04, 0.5, 0.1)}, frame<>::offset(0, 0, 0.05)};
  barrier.holders_needed = 2;
  const double pi = std::numbers::pi;
  // A wide slip distance, so that turning a hand (which also moves the bar's implied centre,
  // 0.2 m away) slips by the angle first.
  world_options o;
  o.slip_distance = 0.05;
  o.slip_angle = 0.05;
  world w(scene{{{0, -0.75, pi / 2, panda_rest_pose()}, {0, 0.75, -pi / 2, panda_rest_pose()}},
                {barrier},
                {}},
          o);
  const Vector3d end0(0, -0.2, 0.07), end1(0, 0.2, 0.07), up(0, 0, 0.2);
  drive(w, {reach(w, 0, end0), reach(w, 1, end1)}, {1, 1});
  drive(w, {reach(w, 0, end0), reach(w, 1, end1)}, {-1, -1}, 20);
  move_linear(w, {end0 + up, end1 + up}, {-1, -1});
  REQUIRE(w.object(0).holders.size() == 2);
  // Panda-1's wrist (joint 7, about its TCP axis) turns: its TCP stays, its implied pose turns.
  joint_vector q = w.arm(1).q;
  q[6] += 0.04;  // 0.04 rad, the centre 8 mm off: held
  w.place_arm(1, q);
  CHECK(w.object(0).holders.size() == 2);
  q[6] += 0.03;  // 0.07 rad > 0.05, the centre 14 mm off: slips from both hands
  w.place_arm(1, q);
  CHECK(w.object(0).holders.empty());
  CHECK(w.object(0).pose.translation.z() == Approx(0.05));
}

TEST_CASE("scenes and options out of range are refused by name", "[arm][world]") {
  world_options o;
  o.slip_angle = 0;
  CHECK_THROWS_WITH(world(scene{{front_arm()}, {}, {}}, o), Catch::Contains("slip_angle"));
  o = {};
  o.contact_margin = 0.05;
  CHECK_THROWS_WITH(world(scene{{front_arm()}, {}, {}}, o), Catch::Contains("contact_margin"));
  object_spec flat{"flat", {shape{}}, frame<>::offset(0, 0, 0)};  // a zero box
  CHECK_THROWS_WITH(world(scene{{front_arm()}, {flat}, {}}), Catch::Contains("object flat"));
  object_spec lost = cube_at("cubeA", 0, 0, 0.02);
  lost.pose.translation.x() = std::nan("");
  CHECK_THROWS_WITH(world(scene{{front_arm()}, {lost}, {}}), Catch::Contains("object cubeA"));
  CHECK_THROWS_WITH(world(scene{{front_arm()}, {}, {{"goal", {0, 0}, -1}}}),
                    Catch::Contains("goal 'goal'"));
  arm_model<7> model = panda_model();
  model.parts[1].link = 0;
  CHECK_THROWS_WITH(world(scene{{front_arm()}, {}, {}}, model), Catch::Contains("shoulder"));
}

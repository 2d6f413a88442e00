#include "ltldiff/arm/collision.hpp"

#include <algorithm>
#include <vector>

#include <catch2/catch.hpp>

#include "ltldiff/arm/arm_model.hpp"
#include "ltldiff/arm/ik.hpp"
#include "ltldiff/arm/kinematics.hpp"
#include "ltldiff/arm/world.hpp"

using namespace ltldiff::arm;
using Eigen::Vector3d;

namespace {

std::vector<shape> part_shapes(const arm_model<7>& m) {
  std::vector<shape> s;
  for (const arm_part& p : m.parts) s.push_back(p.geometry);
  return s;
}

std::vector<frame<>> placed(const arm_model<7>& m, const frame<>& base, const joint_vector& q,
                            double finger = 0.04) {
  std::vector<frame<>> poses;
  place_parts(m, base, forward_kinematics(m.chain, q), finger, poses);
  return poses;
}

const shape cube_shape = shape::box(0.04, 0.04, 0.04);

}  // namespace

TEST_CASE("object pairs: apart, touching and overlapping", "[arm][collision]") {
  collision_world c({}, {{cube_shape}, {cube_shape}}, robofactory_table());
  c.set_object_pose(0, frame<>::offset(0, 0, 0.02));
  // Resting on the table and beside each other, touching: nothing counts (the margin).
  c.set_object_pose(1, frame<>::offset(0.04, 0, 0.02));
  CHECK(c.collisions().empty());
  // Stacked exactly: still nothing.
  c.set_object_pose(1, frame<>::offset(0, 0, 0.06));
  CHECK(c.collisions().empty());
  // 5 mm into each other: one pair, named in order.
  c.set_object_pose(1, frame<>::offset(0.035, 0, 0.02));
  const std::vector<collision_pair> hits = c.collisions();
  REQUIRE(hits.size() == 1);
  CHECK(hits[0] == collision_pair{{body_kind::object, 0, 0}, {body_kind::object, 1, 0}});
  // Pressed 5 mm into the table top.
  c.set_object_pose(1, frame<>::offset(0.5, 0, 0.015));
  REQUIRE(c.collisions().size() == 1);
  CHECK(c.collisions()[0] == collision_pair{{body_kind::object, 1, 0}, {body_kind::table, 0, 0}});
  // A filter decides what counts.
  CHECK(c.collisions([](const body_part&, const body_part& b) {
           return b.kind != body_kind::table;
         }).empty());
}

TEST_CASE("two arms: distance equals the gap between their widest proxies", "[arm][collision]") {
  const arm_model<7> m = panda_model();
  collision_world c({part_shapes(m), part_shapes(m)}, {}, robofactory_table());
  const joint_vector q = panda_rest_pose();
  // Side by side along y with the same pose, the closest points are the extremes along y of
  // the same part, so the gap is D minus twice the largest half extent along y (computed from
  // the shapes, not by FCL).
  const std::vector<frame<>> a = placed(m, {}, q);
  double widest = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    widest = std::max(widest, half_extent(m.parts[k].geometry, a[k], Vector3d::UnitY()));
  CHECK(widest > 0.1);
  c.set_arm_parts(0, a);
  for (const double gap : {0.5, 0.1, 0.01}) {
    c.set_arm_parts(1, placed(m, frame<>::offset(0, 2 * widest + gap, 0), q));
    CHECK(c.arm_distance(0, 1) == Approx(gap).margin(1e-6));
    CHECK(c.arm_distance(1, 0) == Approx(gap).margin(1e-6));
    // Arms are apart, and each arm is above the table except its base.
    for (const collision_pair& p : c.collisions())
      CHECK((p.a.kind == body_kind::arm && m.parts[std::size_t(p.a.part)].touches_table &&
             p.b.kind == body_kind::table));
  }
  // 1 cm into each other: distance 0 and an arm–arm pair.
  c.set_arm_parts(1, placed(m, frame<>::offset(0, 2 * widest - 0.01, 0), q));
  CHECK(c.arm_distance(0, 1) == 0);
  const auto hits = c.collisions();
  CHECK(std::any_of(hits.begin(), hits.end(), [](const collision_pair& p) {
    return p.a.kind == body_kind::arm && p.b.kind == body_kind::arm && p.a.body == 0 &&
           p.b.body == 1;
  }));
  // An arm never collides with itself, however its proxies overlap at the joints.
  for (const collision_pair& p : hits)
    CHECK_FALSE((p.a.kind == body_kind::arm && p.b.kind == body_kind::arm && p.a.body == p.b.body));
}

TEST_CASE("the fingers against the table and an object", "[arm][collision]") {
  const arm_model<7> m = panda_model();
  collision_world c({part_shapes(m)}, {{cube_shape}}, robofactory_table());
  c.set_object_pose(0, frame<>::offset(2, 0, 0.02));  // out of reach
  const auto finger_hits_table = [&](double tcp_z) {
    // The TCP pose straight down at height tcp_z, by IK.
    const ik_solver<double, 7> ik(m.chain);
    frame<> target = tcp_pose(m.chain, panda_rest_pose());
    target.translation.z() = tcp_z;
    const ik_result<double, 7> r = ik.solve(target, panda_rest_pose());
    REQUIRE(r.converged);
    c.set_arm_parts(0, placed(m, {}, r.q));
    for (const collision_pair& p : c.collisions())
      if (p.b.kind == body_kind::table &&
          m.parts[std::size_t(p.a.part)].name.find("finger") != std::string::npos)
        return true;
    return false;
  };
  // The finger tips reach 9 mm below the TCP; the table counts beyond the 1 mm margin.
  CHECK_FALSE(finger_hits_table(0.02));
  CHECK_FALSE(finger_hits_table(0.0095));
  CHECK(finger_hits_table(0.0070));
}

TEST_CASE("collision_world refuses bad indices and sizes", "[arm][collision]") {
  collision_world c({{cube_shape}}, {{cube_shape}}, robofactory_table());
  CHECK_THROWS_AS(c.set_arm_parts(1, std::vector<frame<>>(1)), ltldiff::error);
  CHECK_THROWS_AS(c.set_arm_parts(0, std::vector<frame<>>(2)), ltldiff::dimension_error);
  CHECK_THROWS_AS(c.set_object_pose(1, {}), ltldiff::error);
  CHECK_THROWS_AS(c.arm_distance(0, 0), ltldiff::error);
  CHECK_THROWS_AS(collision_world({}, {}, robofactory_table(), -1), ltldiff::error);
}

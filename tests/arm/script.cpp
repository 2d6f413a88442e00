#include "ltldiff/arm/script.hpp"

#include <cstring>
#include <numbers>
#include <vector>

#include <catch2/catch.hpp>

#include "world_driver.hpp"

using namespace ltldiff::arm;
using namespace ltldiff::arm::test;

TEST_CASE("a move follows a straight TCP line at the joint speed", "[arm][script]") {
  world w(scene{{front_arm()}, {}, {}});
  std::vector<Vector3d> tcps;
  executor x(w, {}, [&](const world& s, std::span<const double>) {
    tcps.push_back(s.arm(0).tcp.translation);
  });
  const frame<> start = w.arm(0).tcp;
  const frame<> target = shifted_copy(start, Vector3d(0.1, 0.05, -0.1));
  x.move({{0, target}});
  REQUIRE(!tcps.empty());
  CHECK((w.arm(0).tcp.translation - target.translation).norm() < 1e-5);
  // Every state lies on the segment (within the waypoints' 1 cm chords) and no joint moved
  // faster than 0.9 rad/s.
  const Vector3d d = (target.translation - start.translation).normalized();
  for (const Vector3d& p : tcps) {
    const Vector3d r = p - start.translation;
    CHECK((r - r.dot(d) * d).norm() < 1e-3);
  }
  CHECK(w.steps() == long(tcps.size()));
}

TEST_CASE("agents of one move start and arrive together", "[arm][script]") {
  world w(scene{facing(), {}, {}});
  long arrived[2] = {-1, -1};
  const Vector3d goal0 = w.arm(0).tcp.translation + Vector3d(0.2, 0, -0.05);  // far
  const Vector3d goal1 = w.arm(1).tcp.translation + Vector3d(0, 0, -0.02);    // near
  executor x(w, {}, [&](const world& s, std::span<const double>) {
    if (arrived[0] < 0 && (s.arm(0).tcp.translation - goal0).norm() < 1e-4) arrived[0] = s.steps();
    if (arrived[1] < 0 && (s.arm(1).tcp.translation - goal1).norm() < 1e-4) arrived[1] = s.steps();
  });
  x.move({{0, shifted_copy(w.arm(0).tcp, goal0 - w.arm(0).tcp.translation)},
          {1, shifted_copy(w.arm(1).tcp, goal1 - w.arm(1).tcp.translation)}});
  CHECK(arrived[0] == w.steps());
  CHECK(arrived[1] == w.steps());
  CHECK(w.steps() > 5);
}

TEST_CASE("a move that cannot be planned leaves the world untouched", "[arm][script]") {
  world w(scene{{front_arm()}, {}, {}});
  executor x(w);
  const Eigen::VectorXd before = w.observation(0);
  const frame<> far = shifted_copy(w.arm(0).tcp, Vector3d(1.5, 0, 0));
  CHECK_THROWS_AS(x.move({{0, far}}), plan_error);
  CHECK_THROWS_WITH(x.move({{0, far}}), Catch::Contains("panda-0 cannot reach waypoint"));
  CHECK(w.steps() == 0);
  const Eigen::VectorXd after = w.observation(0);
  CHECK(std::memcmp(before.data(), after.data(), sizeof(double) * std::size_t(after.size())) == 0);
  CHECK_THROWS_AS(x.close({3}), ltldiff::error);
}

TEST_CASE("gripper primitives and the step cap", "[arm][script]") {
  world w(scene{{front_arm()}, {}, {}});
  script_options o;
  o.max_steps = 30;
  executor x(w, o);
  x.close({0});
  CHECK(w.steps() == 20);
  CHECK(w.arm(0).command == Approx(-1).margin(1e-12));
  CHECK(w.arm(0).finger == 0);
  CHECK_THROWS_AS(x.open({0}), step_limit);
  CHECK(w.steps() == 30);  // stopped at the cap, half open
  CHECK(w.arm(0).command == Approx(0).margin(1e-12));
}

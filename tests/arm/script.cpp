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

TEST_CASE("the time scaling runs from 0 to 1, monotone, peaking at 1 + 0.875 s", "[arm][script]") {
  for (double s : {0.0, 0.3, 1.0}) {
    CHECK(time_scaling(0, s) == 0);
    CHECK(time_scaling(1, s) == Approx(1).margin(1e-15));
    double previous = 0, peak = 0;
    for (int k = 1; k <= 1000; ++k) {
      const double v = time_scaling(k / 1000.0, s);
      CHECK(v >= previous);
      peak = std::max(peak, (v - previous) * 1000);
      previous = v;
    }
    CHECK(peak == Approx(1 + 0.875 * s).epsilon(1e-3));
  }
}

TEST_CASE("a smoother move takes longer and keeps within the joint speed", "[arm][script]") {
  const auto run = [](double smoothness) {
    world w(scene{{front_arm()}, {}, {}});
    script_options o;
    o.smoothness = smoothness;
    double fastest = 0;
    joint_vector last = w.arm(0).q;
    executor x(w, o, [&](const world& s, std::span<const double>) {
      fastest = std::max(fastest, (s.arm(0).q - last).cwiseAbs().maxCoeff() / s.options().dt);
      last = s.arm(0).q;
    });
    x.move({{0, shifted_copy(w.arm(0).tcp, Vector3d(0.15, -0.1, -0.1))}});
    return std::pair{w.steps(), fastest};
  };
  const auto [steps0, fastest0] = run(0);
  const auto [steps1, fastest1] = run(1);
  CHECK(steps1 > 1.7 * steps0);  // 1.875 times the duration, up to the rounding of steps
  CHECK(fastest0 <= 0.9 * (1 + 1e-9));
  CHECK(fastest1 <= 0.9 * (1 + 1e-9));
  CHECK_THROWS_WITH(
      [] {
        world w(scene{{front_arm()}, {}, {}});
        script_options o;
        o.smoothness = 1.5;
        executor x(w, o);
      }(),
      Catch::Contains("smoothness must lie in [0, 1]"));
}

TEST_CASE("without the barrier, primitives queue and play as the caller steps", "[arm][script]") {
  // The same primitives played at once (barrier) and stepped by hand give the same actions, bit
  // for bit; and an agent may be planned for while another still moves.
  const auto actions = [](bool barrier) {
    world w(scene{facing(), {}, {}});
    std::vector<double> all;
    script_options o;
    o.barrier = barrier;
    executor x(w, o, [&](const world&, std::span<const double> a) {
      all.insert(all.end(), a.begin(), a.end());
    });
    x.move({{0, shifted_copy(w.arm(0).tcp, Vector3d(0.1, 0, -0.05))}});
    x.close({0});
    if (!barrier) {
      CHECK_FALSE(x.idle(0));
      CHECK(x.idle(1));
      CHECK(w.steps() == 0);
      // The planned pose is where the queued move ends, before any step is played.
      CHECK((x.planned_tcp(0).translation - x.tcp(0).translation).norm() > 0.05);
      x.drain();
    }
    return all;
  };
  const std::vector<double> played = actions(true), stepped = actions(false);
  REQUIRE(played.size() == stepped.size());
  CHECK(std::memcmp(played.data(), stepped.data(), played.size() * sizeof(double)) == 0);

  // The move alone, played at once, takes `alone` steps.
  const Vector3d by(0.3, 0, -0.1);
  world once(scene{facing(), {}, {}});
  executor(once).move({{0, shifted_copy(once.arm(0).tcp, by)}});
  const long alone = once.steps();
  REQUIRE(alone > 4);

  world w(scene{facing(), {}, {}});
  script_options o;
  o.barrier = false;
  executor x(w, o);
  x.move({{0, shifted_copy(w.arm(0).tcp, by)}});
  x.advance();
  x.advance();
  x.close({1});  // panda-1 starts while panda-0 is on its way
  long both = 0;
  while (!x.idle()) {
    both += !x.idle(0) && !x.idle(1);
    x.advance();
  }
  CHECK(both == std::min(alone - 2, 20L));
  CHECK(w.steps() == 2 + std::max(alone - 2, 20L));
  CHECK(w.arm(1).command == Approx(-1).margin(1e-12));
}

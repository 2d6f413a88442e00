#include "ltldiff/arm/ik.hpp"

#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/arm/kinematics.hpp"
#include "ltldiff/arm/panda.hpp"
#include "random_configuration.hpp"

using namespace ltldiff::arm;
using ltldiff::arm::test::random_configuration;

namespace {}  // namespace

// Targets: the TCP poses of 1000 configurations drawn uniformly within the limits (seed
// 2024). Each solve starts at the rest pose, then restarts from the engine (seed 7).
TEST_CASE("IK round trips from random configurations converge within the limits", "[arm][ik]") {
  const ik_solver<double, 7> solver(panda());
  std::mt19937_64 targets(2024), restarts(7);
  INFO("target seed 2024, restart seed 7");
  int converged = 0, within = 0;
  constexpr int n = 1000;
  for (int k = 0; k < n; ++k) {
    const frame<> target = tcp_pose(solver.chain(), random_configuration(solver.chain(), targets));
    const ik_result<double, 7> r = solver.solve(target, panda_rest_pose(), restarts);
    if (!r.converged) continue;
    const frame<> reached = tcp_pose(solver.chain(), r.q);
    const double p = (reached.translation - target.translation).norm();
    const double o = rotation_error(target.rotation, reached.rotation).norm();
    // The reported errors are the errors of the reported q.
    CHECK(p == Approx(r.position_error).margin(1e-12));
    CHECK(o == Approx(r.orientation_error).margin(1e-12));
    converged += p < 1e-4 && o < 1e-3;
    within += solver.chain().within_limits(r.q);
  }
  CHECK(converged >= 990);
  CHECK(within == converged);
}

TEST_CASE("IK reaches the pose of a configuration at a joint limit, and stays within them",
          "[arm][ik]") {
  // The elbow (joint 4) at its upper limit −0.0698, the arm nearly straight: on the way the
  // elbow is pushed against its limit and locked there while the other joints take the error.
  const ik_solver<double, 7> solver(panda());
  Eigen::Matrix<double, 7, 1> q = panda_rest_pose();
  q[3] = solver.chain().upper()[3];
  const frame<> target = tcp_pose(solver.chain(), q);
  std::mt19937_64 restarts(4);
  const ik_result<double, 7> r = solver.solve(target, panda_rest_pose(), restarts);
  REQUIRE(r.converged);
  CHECK(solver.chain().within_limits(r.q));
}

TEST_CASE("IK reports failure for an unreachable target", "[arm][ik]") {
  const ik_solver<double, 7> solver(panda());
  std::mt19937_64 restarts(1);
  const frame<> far = frame<>::offset(2, 0, 0.5);  // 2 m away: the Panda reaches about 0.86 m
  const ik_result<double, 7> r = solver.solve(far, panda_rest_pose(), restarts);
  CHECK_FALSE(r.converged);
  CHECK(r.position_error > 1);
  CHECK(r.attempts == 1 + solver.options().restarts);
  CHECK(r.iterations == r.attempts * solver.options().max_iterations);
  CHECK(solver.chain().within_limits(r.q));
}

TEST_CASE("IK at the current pose takes no step, and stays near its posture", "[arm][ik]") {
  const ik_solver<double, 7> solver(panda());
  const frame<> rest = tcp_pose(solver.chain(), panda_rest_pose());
  const ik_result<double, 7> same = solver.solve(rest, panda_rest_pose());
  CHECK(same.converged);
  CHECK(same.iterations == 0);
  CHECK(same.q == panda_rest_pose());
  // 5 cm along x and down: the redundant joint is pulled toward the rest pose on the way.
  frame<> moved = rest;
  moved.translation += Eigen::Vector3d(0.05, 0, -0.05);
  const ik_result<double, 7> r = solver.solve(moved, panda_rest_pose());
  REQUIRE(r.converged);
  CHECK((r.q - panda_rest_pose()).cwiseAbs().maxCoeff() < 0.3);
  // The pull matters: from a start away from the posture, the default solver ends nearer to
  // the posture than one without the pull (both converged).
  ik_options<double> none;
  none.posture_gain = 0;
  const ik_solver<double, 7> unpulled(panda(), none);
  Eigen::Matrix<double, 7, 1> start = panda_rest_pose();
  start[0] += 0.6;
  start[2] -= 0.6;
  const ik_result<double, 7> with = solver.solve(moved, start);
  const ik_result<double, 7> without = unpulled.solve(moved, start);
  REQUIRE(with.converged);
  REQUIRE(without.converged);
  CHECK((with.q - panda_rest_pose()).norm() < (without.q - panda_rest_pose()).norm());
}

TEST_CASE("IK is deterministic: the same engine state gives the same bits", "[arm][ik]") {
  // Five iterations an attempt: too few from the lower limits, so restarts are drawn.
  ik_options<double> short_attempts;
  short_attempts.max_iterations = 5;
  const ik_solver<double, 7> solver(panda(), short_attempts);
  std::mt19937_64 a(5), b(5), t(6);
  const frame<> target = tcp_pose(solver.chain(), random_configuration(solver.chain(), t));
  // A start far from the target, so restarts are likely to be used.
  Eigen::Matrix<double, 7, 1> start = solver.chain().lower();
  const ik_result<double, 7> ra = solver.solve(target, start, a);
  const ik_result<double, 7> rb = solver.solve(target, start, b);
  REQUIRE(ra.attempts > 1);  // the engine was used
  CHECK(ra.q == rb.q);
  CHECK(ra.attempts == rb.attempts);
  CHECK(ra.iterations == rb.iterations);
  CHECK(ra.position_error == rb.position_error);
  CHECK(ra.orientation_error == rb.orientation_error);
  CHECK(a() == b());
}

TEST_CASE("IK in float converges like double", "[arm][ik]") {
  const ik_solver<float, 7> solver(panda<float>());
  const panda_chain<> cd = panda();
  std::mt19937_64 targets(99), restarts(3);
  INFO("target seed 99, restart seed 3");
  int converged = 0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::Matrix<double, 7, 1> qd = random_configuration(cd, targets);
    const frame<float> target = tcp_pose(cd, qd).cast<float>();
    const ik_result<float, 7> r = solver.solve(target, panda_rest_pose<float>(), restarts);
    if (!r.converged) continue;
    // Checked in double: the float answer is a double-precision answer to float tolerance.
    const frame<> reached = tcp_pose(cd, r.q.cast<double>().eval());
    const frame<> goal = target.cast<double>();
    converged += (reached.translation - goal.translation).norm() < 1e-4 &&
                 rotation_error(goal.rotation, reached.rotation).norm() < 1e-3;
  }
  CHECK(converged >= 97);
}

TEST_CASE("IK refuses bad input, naming it", "[arm][ik]") {
  const ik_solver<double, 7> solver(panda());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  frame<> target = frame<>::offset(0.5, 0, 0.3);
  target.rotation = frame<>::rotation_x(3.14159).rotation;
  SECTION("a NaN target") {
    target.translation.x() = nan;
    CHECK_THROWS_AS(solver.solve(target, panda_rest_pose()), ltldiff::error);
    CHECK_THROWS_WITH(solver.solve(target, panda_rest_pose()),
                      "ltldiff::arm::ik_solver::solve: target pose is not finite");
  }
  SECTION("a rotation that is not one") {
    target.rotation(0, 0) = 2;
    CHECK_THROWS_AS(solver.solve(target, panda_rest_pose()), ltldiff::error);
    CHECK_THROWS_WITH(solver.solve(target, panda_rest_pose()),
                      "ltldiff::arm::ik_solver::solve: target rotation is not a rotation");
  }
  SECTION("a start of the wrong size") {
    CHECK_THROWS_AS(solver.solve(target, Eigen::VectorXd::Zero(6)), ltldiff::dimension_error);
    CHECK_THROWS_WITH(solver.solve(target, Eigen::VectorXd::Zero(6)),
                      "ltldiff::arm::ik_solver::solve: start configuration: expected 7, got 6");
  }
  SECTION("a NaN start") {
    Eigen::Matrix<double, 7, 1> q = panda_rest_pose();
    q[2] = nan;
    CHECK_THROWS_AS(solver.solve(target, q), ltldiff::error);
    CHECK_THROWS_WITH(solver.solve(target, q),
                      "ltldiff::arm::ik_solver::solve: start configuration is not finite");
  }
  SECTION("bad options and postures") {
    ik_options<double> o;
    o.position_tolerance = 0;
    CHECK_THROWS_AS((ik_solver<double, 7>(panda(), o)), ltldiff::error);
    CHECK_THROWS_WITH((ik_solver<double, 7>(panda(), o)),
                      "ltldiff::arm::ik_solver: tolerances must be > 0");
    CHECK_THROWS_AS((ik_solver<double, 7>(panda(), {}, Eigen::Matrix<double, 7, 1>::Zero())),
                    ltldiff::error);
    CHECK_THROWS_WITH((ik_solver<double, 7>(panda(), {}, Eigen::Matrix<double, 7, 1>::Zero())),
                      "ltldiff::arm::ik_solver: posture outside the joint limits");
  }
}

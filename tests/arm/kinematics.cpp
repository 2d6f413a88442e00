#include "ltldiff/arm/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/arm/panda.hpp"
#include "naive_kinematics.hpp"
#include "random_configuration.hpp"

using namespace ltldiff::arm;
using ltldiff::arm::test::random_configuration;
using vector7 = Eigen::Matrix<double, 7, 1>;
using jacobian7 = Eigen::Matrix<double, 6, 7>;

namespace {

// Central differences of the pose at `at`: linear rows from the position, angular rows from
// the rotation vector between the two perturbed orientations.
jacobian7 finite_difference_jacobian(const panda_chain<>& c, const vector7& q, jacobian_point at,
                                     double h) {
  jacobian7 j;
  for (int i = 0; i < 7; ++i) {
    vector7 qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const chain_frames<double, 7> fp = forward_kinematics(c, qp), fm = forward_kinematics(c, qm);
    const frame<>& a = at == jacobian_point::flange ? fp.flange : fp.tcp;
    const frame<>& b = at == jacobian_point::flange ? fm.flange : fm.tcp;
    j.block<3, 1>(0, i) = (a.translation - b.translation) / (2 * h);
    j.block<3, 1>(3, i) = rotation_error(a.rotation, b.rotation) / (2 * h);
  }
  return j;
}

}  // namespace

TEST_CASE("fused forward kinematics equal products of 4x4 DH matrices", "[arm][kinematics]") {
  const panda_chain<> c = panda();
  const std::uint64_t seed = GENERATE(10u, 11u, 12u);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  for (int n = 0; n < 50; ++n) {
    const vector7 q = random_configuration(c, rng);
    chain_frames<double, 7> f;
    jacobian7 j;
    forward_kinematics(c, q, f, j);
    const auto ref = test::naive_kinematics(c, q);
    for (std::size_t i = 0; i < 7; ++i) CHECK((f.links[i].matrix() - ref.links[i]).norm() < 1e-12);
    CHECK((f.flange.matrix() - ref.flange).norm() < 1e-12);
    CHECK((f.tcp.matrix() - ref.tcp).norm() < 1e-12);
    CHECK((j - ref.jacobian).norm() < 1e-12);
    // The FK-only overload and the TCP shortcut give the same frames.
    CHECK((forward_kinematics(c, q).tcp.matrix() - f.tcp.matrix()).norm() == 0);
    CHECK((tcp_pose(c, q).matrix() - f.tcp.matrix()).norm() == 0);
  }
}

TEST_CASE("the Jacobian equals central differences of forward kinematics", "[arm][kinematics]") {
  const panda_chain<> c = panda();
  const jacobian_point at = GENERATE(jacobian_point::flange, jacobian_point::tcp);
  const std::uint64_t seed = GENERATE(20u, 21u);
  INFO("seed " << seed << ", at the " << (at == jacobian_point::flange ? "flange" : "TCP"));
  std::mt19937_64 rng(seed);
  for (int n = 0; n < 50; ++n) {
    const vector7 q = random_configuration(c, rng);
    chain_frames<double, 7> f;
    jacobian7 j;
    forward_kinematics(c, q, f, j, at);
    const jacobian7 fd = finite_difference_jacobian(c, q, at, 1e-6);
    INFO("configuration " << q.transpose());
    CHECK((j.topRows<3>() - fd.topRows<3>()).cwiseAbs().maxCoeff() < 1e-8);
    CHECK((j.bottomRows<3>() - fd.bottomRows<3>()).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("float and double kinematics agree to float precision", "[arm][kinematics]") {
  const panda_chain<> c = panda();
  const panda_chain<float> cf = panda<float>();
  std::mt19937_64 rng(30);
  INFO("seed 30");
  for (int n = 0; n < 100; ++n) {
    const vector7 q = random_configuration(c, rng);
    chain_frames<double, 7> f;
    chain_frames<float, 7> ff;
    jacobian7 j;
    Eigen::Matrix<float, 6, 7> jf;
    forward_kinematics(c, q, f, j, jacobian_point::tcp);
    forward_kinematics(cf, q.cast<float>().eval(), ff, jf, jacobian_point::tcp);
    CHECK((ff.tcp.matrix().cast<double>() - f.tcp.matrix()).cwiseAbs().maxCoeff() < 2e-6);
    CHECK((jf.cast<double>() - j).cwiseAbs().maxCoeff() < 2e-6);
  }
}

TEST_CASE("a joint vector of the wrong size is a dimension_error", "[arm][kinematics]") {
  const panda_chain<> c = panda();
  CHECK_THROWS_AS(forward_kinematics(c, Eigen::VectorXd::Zero(6)), ltldiff::dimension_error);
  CHECK_THROWS_WITH(forward_kinematics(c, Eigen::VectorXd::Zero(6)),
                    "ltldiff::arm::forward_kinematics: joint vector: expected 7, got 6");
  // A dynamic vector of the right size is accepted, as are blocks and maps.
  const Eigen::VectorXd q = panda_rest_pose();
  CHECK((tcp_pose(c, q).translation - tcp_pose(c, panda_rest_pose()).translation).norm() == 0);
  const Eigen::Matrix<double, 8, 1> longer = Eigen::Matrix<double, 8, 1>::Zero();
  CHECK(tcp_pose(c, longer.head<7>()).translation.allFinite());
}

namespace {
// The largest difference of detail::sincos from std::sin and std::cos on [−20, 20] in steps
// of 1e-3, in Scalar.
template <class Scalar>
Scalar largest_sincos_difference() {
  Scalar worst = 0;
  for (Scalar x = -20; x <= 20; x += Scalar(1e-3)) {
    Scalar s = 0, c = 0;
    detail::sincos(x, s, c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  }
  return worst;
}
}  // namespace

TEST_CASE("the kinematics' sincos matches std::sin and std::cos on joint angles",
          "[arm][kinematics]") {
  const double worst = largest_sincos_difference<double>();
  INFO("largest difference " << worst);
  CHECK(worst < 2e-15);
  const float worst_float = largest_sincos_difference<float>();
  INFO("largest float difference " << worst_float);
  CHECK(worst_float < 1e-6f);
  double s = 0, c = 0;
  detail::sincos(999.9, s, c);  // the edge of its range
  CHECK(std::abs(s - std::sin(999.9)) < 1e-12);
  CHECK(std::abs(c - std::cos(999.9)) < 1e-12);
}

TEST_CASE("joint angles beyond the polynomial's range, or not finite, still give the right poses",
          "[arm][kinematics]") {
  const panda_chain<double> c = panda();
  Eigen::Matrix<double, 7, 1> q = panda_rest_pose<double>(), far = q;
  far[2] += 2 * std::numbers::pi * 1000;  // the same pose, 6283 rad away
  CHECK((tcp_pose(c, far).translation - tcp_pose(c, q).translation).norm() < 1e-9);
  far[2] = 1e300;
  CHECK(tcp_pose(c, far).translation.allFinite());
  far[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(tcp_pose(c, far).translation.allFinite());
  far[2] = std::numeric_limits<double>::infinity();
  CHECK_FALSE(tcp_pose(c, far).translation.allFinite());
}

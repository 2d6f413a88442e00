#include "ltldiff/arm/frame.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>

#include "draw.hpp"

using namespace ltldiff::arm;
using matrix3 = Eigen::Matrix3d;
using vector3 = Eigen::Vector3d;

namespace {

matrix3 exp_so3(const vector3& w) {
  return Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
}

}  // namespace

TEST_CASE("a frame composes, inverts and maps points like its 4x4 matrix", "[arm][frame]") {
  const frame<> a = frame<>::rotation_z(0.3) * frame<>::offset(1, 2, 3);
  const frame<> b = frame<>::rotation_x(-1.1) * frame<>::offset(-0.5, 0.25, 0);
  CHECK(((a * b).matrix() - a.matrix() * b.matrix()).norm() < 1e-15);
  CHECK(((a * a.inverse()).matrix() - Eigen::Matrix4d::Identity()).norm() < 1e-15);
  const vector3 x(0.1, -0.2, 0.7);
  CHECK((a.apply(x) - (a.matrix() * x.homogeneous()).head<3>()).norm() < 1e-15);
  CHECK((a.cast<float>().translation - a.translation.cast<float>()).norm() == 0);
}

TEST_CASE("quaternions are wxyz with w >= 0 and round-trip the rotation", "[arm][frame]") {
  const matrix3 r = frame<>::rotation_z(std::numbers::pi / 2).rotation;
  const Eigen::Vector4d q = to_wxyz(r);
  CHECK((q - Eigen::Vector4d(std::sqrt(0.5), 0, 0, std::sqrt(0.5))).norm() < 1e-15);
  // −q is the same rotation: w ≥ 0 picks one.
  CHECK(to_wxyz(frame<>::rotation_z(1.5 * std::numbers::pi).rotation)[0] >= 0);
  CHECK((from_wxyz(2 * q[0], 2 * q[1], 2 * q[2], 2 * q[3]) - r).norm() < 1e-15);
  CHECK_THROWS_AS(from_wxyz(0.0, 0.0, 0.0, 0.0), ltldiff::error);
  CHECK_THROWS_WITH(from_wxyz(0.0, 0.0, 0.0, 0.0),
                    "ltldiff::arm::from_wxyz: quaternion of zero norm has no rotation");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(from_wxyz(nan, 0.0, 0.0, 1.0), ltldiff::error);
  CHECK_THROWS_WITH(from_wxyz(nan, 0.0, 0.0, 1.0),
                    "ltldiff::arm::from_wxyz: quaternion is not finite");
}

TEST_CASE("a half turn has one quaternion whatever the rounding", "[arm][frame]") {
  // w = 0 up to rounding; the largest of x, y, z is made positive, from either sign of w.
  const matrix3 rx = frame<>::rotation_x(std::numbers::pi).rotation;
  CHECK(to_wxyz(rx) == Eigen::Vector4d(0, 1, 0, 0));
  for (const double residue : {1e-17, -1e-17}) {
    const Eigen::Vector4d q = to_wxyz(from_wxyz(residue, -1.0, 0.0, 0.0));
    CHECK(q == Eigen::Vector4d(0, 1, 0, 0));
  }
  // The rest pose's flange: a half turn about x composed with π/4 about z.
  const matrix3 flange = rx * frame<>::rotation_z(std::numbers::pi / 4).rotation;
  const Eigen::Vector4d q = to_wxyz(flange);
  CHECK(q[0] == 0);
  CHECK(q[1] > 0);
  CHECK(q[1] == Approx(std::cos(std::numbers::pi / 8)));
  CHECK(q[2] == Approx(-std::sin(std::numbers::pi / 8)));
  CHECK((from_wxyz(q[0], q[1], q[2], q[3]) - flange).norm() < 1e-15);
}

TEST_CASE("the rotation error is the rotation vector from current to target", "[arm][frame]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const matrix3 current = exp_so3(ltldiff::support::draw_vector3(u, rng) * 2);
  SECTION("over the whole range of angles, including near 0 and near pi") {
    for (const double angle :
         {0.0, 1e-9, 1e-4, 0.3, 2.0, std::numbers::pi - 1e-4, std::numbers::pi - 1e-9}) {
      const vector3 axis = ltldiff::support::draw_vector3(u, rng).normalized();
      const vector3 w = angle * axis;
      const matrix3 target = (angle == 0 ? matrix3::Identity() : exp_so3(w)) * current;
      INFO("angle " << angle);
      CHECK((rotation_error(target, current) - w).norm() < 1e-7);
    }
  }
  SECTION("exactly a half turn: the axis up to sign, the angle pi") {
    const vector3 axis = ltldiff::support::draw_vector3(u, rng).normalized();
    const matrix3 target = exp_so3(std::numbers::pi * axis) * current;
    const vector3 e = rotation_error(target, current);
    CHECK(e.norm() == Approx(std::numbers::pi));
    CHECK(std::abs(e.normalized().dot(axis)) == Approx(1.0));
  }
  SECTION("in float, to float precision") {
    const vector3 w(0.2, -0.1, 0.05);
    const matrix3 target = exp_so3(w) * current;
    const Eigen::Vector3f e = rotation_error<float>(target.cast<float>(), current.cast<float>());
    CHECK((e.cast<double>() - w).norm() < 1e-5);
  }
}

#include "ltldiff/arm/panda.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>

#include "ltldiff/arm/kinematics.hpp"

using namespace ltldiff::arm;
using vector3 = Eigen::Vector3d;

namespace {

constexpr double pi = std::numbers::pi;

// The angle between the TCP's z (the approach direction) and straight down, in degrees.
double tilt_degrees(const frame<>& tcp) {
  return std::acos(std::clamp(-tcp.rotation(2, 2), -1.0, 1.0)) * 180 / pi;
}

}  // namespace

TEST_CASE("the Panda preset holds the facts file's table", "[arm][panda]") {
  const panda_chain<> c = panda();
  CHECK(c.joint(0).d == 0.333);
  CHECK(c.joint(2).d == 0.316);
  CHECK(c.joint(3).a == 0.0825);
  CHECK(c.joint(4).a == -0.0825);
  CHECK(c.joint(4).d == 0.384);
  CHECK(c.joint(6).a == 0.088);
  CHECK(c.joint(3).lower == -3.0718);
  CHECK(c.joint(3).upper == -0.0698);
  CHECK(c.joint(5).upper == 3.7525);
  CHECK(c.joint(6).velocity_limit == 2.61);
  CHECK(c.flange().translation == vector3(0, 0, 0.107));
  CHECK((c.tool().translation - vector3(0, 0, 0.2104)).norm() < 1e-15);
  CHECK((panda_rest_pose() -
         Eigen::Matrix<double, 7, 1>(0, pi / 8, 0, -5 * pi / 8, 0, 3 * pi / 4, pi / 4))
            .norm() == 0);
  CHECK(c.rest_pose() == panda_rest_pose());
  CHECK(c.within_limits(panda_rest_pose()));
}

TEST_CASE("at rest the Panda's TCP is where the URDF puts it, pointing down", "[arm][panda]") {
  const frame<> tcp = tcp_pose(panda(), panda_rest_pose());
  CHECK((tcp.translation - vector3(0.615, 0, 0.170)).cwiseAbs().maxCoeff() < 5e-4);
  CHECK((tcp.rotation.col(2) - vector3(0, 0, -1)).norm() < 1e-12);
  CHECK((tcp.rotation.col(0) - vector3(1, 0, 0)).norm() < 1e-12);
  CHECK((tcp.rotation.col(1) - vector3(0, -1, 0)).norm() < 1e-12);
}

TEST_CASE("the task configs' j4 variants put the TCP where the facts file says", "[arm][panda]") {
  struct variant {
    double j4;
    vector3 tcp;
    double tilt;  // degrees
  };
  const variant v = GENERATE(variant{-pi / 2, {0.745, 0, 0.362}, 22.5},      // StrikeCube
                             variant{-3 * pi / 4, {0.421, 0, 0.042}, 22.5},  // PlaceFood
                             variant{-3 * pi / 8, {0.792, 0, 0.589}, 45});   // TakePhoto panda-3
  Eigen::Matrix<double, 7, 1> q = panda_rest_pose();
  q[3] = v.j4;
  const frame<> tcp = tcp_pose(panda(), q);
  INFO("j4 " << v.j4 << ": TCP " << tcp.translation.transpose());
  CHECK((tcp.translation - v.tcp).cwiseAbs().maxCoeff() < 5e-4);
  CHECK(tilt_degrees(tcp) == Approx(v.tilt).margin(1e-9));
}

TEST_CASE("the float preset is the double preset rounded", "[arm][panda]") {
  const frame<float> f = tcp_pose(panda<float>(), panda_rest_pose<float>());
  const frame<> d = tcp_pose(panda(), panda_rest_pose());
  CHECK((f.translation.cast<double>() - d.translation).norm() < 1e-6);
}

#include "ltldiff/arm/chain.hpp"

#include <array>
#include <limits>

#include <catch2/catch.hpp>

using namespace ltldiff::arm;

namespace {

std::array<mdh_joint<double>, 2> planar() {
  return {{{0, 0, 0, 0, -1, 1, 2}, {0.5, 0, 0, 0, -2, 0.5, 3}}};
}

}  // namespace

TEST_CASE("a chain keeps its joints, limits and precomputed sines of alpha", "[arm][chain]") {
  const serial_chain<double, 2> c(planar(), frame<>::offset(0.25, 0, 0), frame<>::identity());
  CHECK(c.lower() == Eigen::Vector2d(-1, -2));
  CHECK(c.upper() == Eigen::Vector2d(1, 0.5));
  CHECK(c.velocity_limits() == Eigen::Vector2d(2, 3));
  CHECK(c.cos_alpha(1) == 1);
  CHECK(c.sin_alpha(1) == 0);
  CHECK(c.tool().translation == Eigen::Vector3d(0.25, 0, 0));
  SECTION("the default rest pose is zero clamped into the limits") {
    CHECK(c.rest_pose() == Eigen::Vector2d(0, 0));
  }
  SECTION("limits clamp and test, NaN is never within them") {
    CHECK(c.clamp(Eigen::Vector2d(3, -3)) == Eigen::Vector2d(1, -2));
    CHECK(c.within_limits(Eigen::Vector2d(1, 0.5)));
    CHECK_FALSE(c.within_limits(Eigen::Vector2d(1.01, 0)));
    CHECK(c.within_limits(Eigen::Vector2d(1.01, 0), 0.02));
    CHECK_FALSE(c.within_limits(Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0)));
  }
  SECTION("a dynamic joint vector of the wrong size is a dimension_error") {
    CHECK_THROWS_AS(c.clamp(Eigen::VectorXd(3)), ltldiff::dimension_error);
    CHECK_THROWS_WITH(c.clamp(Eigen::VectorXd(3)),
                      "ltldiff::arm::serial_chain::clamp: joint vector: expected 2, got 3");
  }
  SECTION("cast to float keeps every number") {
    const serial_chain<float, 2> f = c.cast<float>();
    CHECK(f.joint(1).a == 0.5f);
    CHECK(f.upper() == Eigen::Vector2f(1, 0.5f));
  }
}

TEST_CASE("a chain refuses bad joints", "[arm][chain]") {
  auto j = planar();
  j[1].lower = 1;
  CHECK_THROWS_AS((serial_chain<double, 2>(j, frame<>{}, frame<>{})), ltldiff::error);
  CHECK_THROWS_WITH((serial_chain<double, 2>(j, frame<>{}, frame<>{})),
                    "ltldiff::arm::serial_chain: joint 2: lower limit above upper limit");
  j = planar();
  j[0].d = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS((serial_chain<double, 2>(j, frame<>{}, frame<>{})), ltldiff::error);
  CHECK_THROWS_WITH(
      (serial_chain<double, 2>(j, frame<>{}, frame<>{})),
      "ltldiff::arm::serial_chain: joint 1: a, alpha, d and theta_offset must be finite");
  j = planar();
  j[0].velocity_limit = 0;
  CHECK_THROWS_AS((serial_chain<double, 2>(j, frame<>{}, frame<>{})), ltldiff::error);
  CHECK_THROWS_WITH((serial_chain<double, 2>(j, frame<>{}, frame<>{})),
                    "ltldiff::arm::serial_chain: joint 1: velocity limit must be > 0");
  CHECK_THROWS_AS((serial_chain<double, 2>(planar(), frame<>{}, frame<>{}, {2, 0})),
                  ltldiff::error);
  CHECK_THROWS_WITH((serial_chain<double, 2>(planar(), frame<>{}, frame<>{}, {2, 0})),
                    "ltldiff::arm::serial_chain: rest pose outside the joint limits");
}

#include "ltldiff/arm/shape.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "draw.hpp"

using namespace ltldiff::arm;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

// A reference half extent: the largest projection of many surface samples on u.
double sampled_half_extent(const shape& s, const frame<>& w, const Vector3d& u) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  double best = -1e9;
  for (int n = 0; n < 20000; ++n) {
    Vector3d x = ltldiff::support::draw_vector3(unit, rng);
    if (s.kind == shape_kind::box) {
      x = x.cwiseProduct(s.size / 2);
    } else {
      const double a = std::numbers::pi * unit(rng);
      const Vector3d rim(std::cos(a), std::sin(a), 0);
      const double z = x.z() * s.length / 2;
      if (s.kind == shape_kind::cylinder) {
        x = s.radius * rim + Vector3d(0, 0, z);
      } else {
        const Vector3d dir = ltldiff::support::draw_vector3(unit, rng).normalized();
        x = Vector3d(0, 0, z) + s.radius * dir;
      }
    }
    best = std::max(best, (w.apply(x) - w.translation).dot(u));
  }
  return best;
}

}  // namespace

TEST_CASE("half extents agree with sampled surfaces", "[arm][shape]") {
  const frame<> turn = frame<>::rotation_z(0.4) * frame<>::rotation_x(0.9);
  const Vector3d u = Vector3d(0.3, -0.5, 0.8).normalized();
  for (const shape& s :
       {shape::box(0.04, 0.1, 0.2), shape::cylinder(0.05, 0.2), shape::capsule(0.03, 0.3)}) {
    const double exact = half_extent(s, turn, u);
    const double sampled = sampled_half_extent(s, turn, u);
    CHECK(sampled <= exact + 1e-12);
    CHECK(sampled > exact - 2e-3);
  }
  // Along its own axes a box's half extent is half its edge.
  CHECK(half_extent(shape::box(0.04, 0.1, 0.2), {}, Vector3d::UnitY()) == Approx(0.05));
  CHECK(half_extent(shape::capsule(0.03, 0.3), {}, Vector3d::UnitZ()) == Approx(0.18));
}

TEST_CASE("the width between the fingers is the box's within the pads' strip", "[arm][shape]") {
  // Reference: the extent along u of many samples of the box's volume inside the strip.
  const auto sampled = [](const shape& s, const frame<>& w, const Vector3d& p, const Vector3d& u,
                          const Vector3d& across, double pad) {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> unit(-1, 1);
    double lo = 1e9, hi = -1e9;
    for (int n = 0; n < 400000; ++n) {
      const Vector3d x =
          w.apply(ltldiff::support::draw_vector3(unit, rng).cwiseProduct(s.size / 2));
      if (std::abs(across.dot(x - p)) > pad / 2) continue;
      lo = std::min(lo, u.dot(x));
      hi = std::max(hi, u.dot(x));
    }
    return hi - lo;
  };
  const shape bar = shape::box(0.5, 0.04, 0.1);
  const Vector3d u = Vector3d::UnitY(), across = Vector3d::UnitX();
  // A long bar turned 1° across the fingers: its own thickness between them, where its whole
  // width along the closing axis is 0.04 cos 1° + 0.5 sin 1° ≈ 0.0487.
  const frame<> turned = frame<>::rotation_z(std::numbers::pi / 180);
  const Vector3d at(0.2, 0.003, 0.02);
  const double w = closing_width(bar, turned, at, u, across, 0.02);
  CHECK(w ==
        Approx(0.04 / std::cos(std::numbers::pi / 180) + 0.02 * std::tan(std::numbers::pi / 180)));
  CHECK(w < 2 * half_extent(bar, turned, u) - 0.008);
  // Turned further and tilted, off centre: against the sampled strip.
  const frame<> odd =
      frame<>::offset(0.01, 0, 0) * frame<>::rotation_z(0.5) * frame<>::rotation_x(0.3);
  const double exact = closing_width(bar, odd, at, u, across, 0.02);
  CHECK(sampled(bar, odd, at, u, across, 0.02) <= exact + 1e-12);
  CHECK(sampled(bar, odd, at, u, across, 0.02) > exact - 3e-3);
  // A strip that misses the box: nothing between the fingers. Round shapes: their whole width.
  CHECK(closing_width(bar, {}, Vector3d(0.3, 0, 0), u, across, 0.02) == 0);
  CHECK(closing_width(shape::cylinder(0.03, 0.2), {}, Vector3d::Zero(), u, across, 0.02) ==
        Approx(0.06));
}

TEST_CASE("containment with a margin", "[arm][shape]") {
  const shape cube = shape::box(0.04, 0.04, 0.04);
  const frame<> at = frame<>::offset(1, 2, 0.02) * frame<>::rotation_z(std::numbers::pi / 4);
  CHECK(contains(cube, at, Vector3d(1, 2, 0.02)));
  // The corner direction reaches 0.02·√2 along x after the 45° turn.
  CHECK(contains(cube, at, Vector3d(1.028, 2, 0.02)));
  CHECK_FALSE(contains(cube, at, Vector3d(1.0285, 2, 0.02)));
  CHECK_FALSE(contains(cube, at, Vector3d(1, 2, 0.045)));
  CHECK(contains(cube, at, Vector3d(1, 2, 0.045), 0.006));
  const shape cap = shape::capsule_between(Vector3d(0, 0, 0), Vector3d(0, 0.3, 0), 0.05);
  CHECK(contains(cap, cap.pose, Vector3d(0, 0.34, 0)));
  CHECK_FALSE(contains(cap, cap.pose, Vector3d(0, 0.36, 0)));
  CHECK(contains(cap, cap.pose, Vector3d(0.049, 0.15, 0)));
}

TEST_CASE("a capsule between two points: centred, its axis along the segment", "[arm][shape]") {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  std::vector<Vector3d> directions{Vector3d::UnitZ(), -Vector3d::UnitZ(), Vector3d::UnitX(),
                                   Vector3d(1e-7, 0, -1).normalized(), Vector3d(0, 1e-3, -1)};
  for (int k = 0; k < 200; ++k) directions.push_back(ltldiff::support::draw_vector3(normal, rng));
  for (const Vector3d& d : directions) {
    INFO("direction " << d.transpose());
    const Vector3d a(0.1, -0.2, 0.3), b = a + 0.4 * d.normalized();
    const shape cap = shape::capsule_between(a, b, 0.05);
    const Eigen::Matrix3d& r = cap.pose.rotation;
    CHECK((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(r.determinant() == Approx(1).margin(1e-12));
    CHECK((r.col(2) - d.normalized()).norm() < 1e-12);
    CHECK((cap.pose.translation - (a + b) / 2).norm() < 1e-15);
    CHECK(cap.length == Approx(0.4));
  }
}

TEST_CASE("footprints and their overlap", "[arm][shape]") {
  const shape cube = shape::box(0.04, 0.04, 0.04);
  const auto a = footprint(cube, frame<>::offset(0, 0, 0.02));
  REQUIRE(a.size() == 4);
  double area = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vector2d p = a[i], q = a[(i + 1) % a.size()];
    area += p.x() * q.y() - p.y() * q.x();
  }
  CHECK(area / 2 == Approx(0.0016));  // counter-clockwise: positive
  // Side by side: touching does not overlap, 1 mm of overlap does, a margin can exclude it.
  CHECK_FALSE(overlap(a, footprint(cube, frame<>::offset(0.04, 0, 0.02))));
  CHECK(overlap(a, footprint(cube, frame<>::offset(0.039, 0, 0.02))));
  CHECK_FALSE(overlap(a, footprint(cube, frame<>::offset(0.039, 0, 0.02)), 0.002));
  // A cube turned 45° whose corner pokes 1 mm into the other.
  const frame<> turned = frame<>::offset(0.02 + 0.02 * std::sqrt(2.0) - 0.001, 0, 0.02) *
                         frame<>::rotation_z(std::numbers::pi / 4);
  CHECK(overlap(a, footprint(cube, turned)));
  // A vertical cylinder's footprint is its disc.
  const auto disc = footprint(shape::cylinder(0.1, 0.05), {});
  double r_min = 1, r_max = 0;
  for (const Vector2d& p : disc)
    r_min = std::min(r_min, p.norm()), r_max = std::max(r_max, p.norm());
  CHECK(r_max == Approx(0.1));
  CHECK(r_min > 0.0999);
  // A lying capsule: a stadium 0.3 + 2r long.
  const shape cap = shape::capsule_between(Vector3d(0, 0, 0), Vector3d(0.3, 0, 0), 0.05);
  double x_min = 1, x_max = -1;
  for (const Vector2d& p : footprint(cap, cap.pose))
    x_min = std::min(x_min, p.x()), x_max = std::max(x_max, p.x());
  CHECK(x_min == Approx(-0.05));
  CHECK(x_max == Approx(0.35));
}

TEST_CASE("bad shapes are refused", "[arm][shape]") {
  CHECK_THROWS_AS(shape::box(0, 1, 1), ltldiff::error);
  CHECK_THROWS_AS(shape::cylinder(0.1, std::nan("")), ltldiff::error);
  CHECK_THROWS_AS(shape::capsule_between(Vector3d::Zero(), Vector3d::Zero(), 0.1), ltldiff::error);
}

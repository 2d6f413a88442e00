#include "ltldiff/trajectory/predicates.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

using namespace ltldiff::trajectory;

namespace {

const joint_layout two_agents{2, 3, 2, false};  // 2 agents, 3 steps, (x, y), column-major

// Central differences of the predicate at `step` with respect to every joint coordinate.
std::vector<double> numeric_gradient(const predicate<double>& p, std::vector<double> x,
                                     std::size_t step) {
  std::vector<double> g(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double keep = x[i], h = 1e-6;
    x[i] = keep + h;
    const double up = p.value(x, step, 0, nullptr);
    x[i] = keep - h;
    const double down = p.value(x, step, 0, nullptr);
    x[i] = keep;
    g[i] = (up - down) / (2 * h);
  }
  return g;
}

void check_gradient(const predicate<double>& p, const std::vector<double>& x, std::size_t step) {
  std::vector<double> g(x.size(), 0.0);
  (void)p.value(x, step, 2.0, g.data());  // seed 2: the gradient is added twice over
  const std::vector<double> fd = numeric_gradient(p, x, step);
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(g[i] == Approx(2 * fd[i]).margin(1e-6));
}

}  // namespace

TEST_CASE("the ball predicate is the signed distance to the sphere", "[trajectory][predicate]") {
  const predicate<double> p = ball<double>("near", two_agents, 1, {1.0, 0.0}, 0.5);
  std::vector<double> x(12, 0.0);
  // Agent 1, step 2: x at index 6 + 0·3 + 2, y at 6 + 1·3 + 2.
  x[8] = 1.0, x[11] = 0.3;
  CHECK(p.value(x, 2, 0, nullptr) == Approx(0.2));
  x[11] = 2.0;
  CHECK(p.value(x, 2, 0, nullptr) == Approx(-1.5));
  check_gradient(p, x, 2);
  CHECK_THROWS_WITH(p.value(std::vector<double>(10, 0.0), 0, 0, nullptr),
                    "predicate 'near': joint trajectory entries: expected 12, got 10");
  CHECK_THROWS_WITH(p.value(x, 3, 0, nullptr), "predicate 'near': step 3 past the horizon of 3");
  CHECK_THROWS_WITH(ball<double>("far", two_agents, 2, {0.0, 0.0}, 1.0),
                    "predicate 'far': agent 2 of 2");
  CHECK_THROWS_WITH(ball<double>("far", two_agents, 0, {0.0, 0.0}, 1.0, 1),
                    "predicate 'far': 2 coordinates from 1 past the state's 2");
  CHECK_THROWS_WITH(ball<double>("none", two_agents, 0, {}, 1.0),
                    "predicate 'none': no coordinates (an empty region)");
  CHECK_THROWS_WITH(ball<double>("wrap", two_agents, 0, {0.0}, 1.0, std::size_t(-1)),
                    "predicate 'wrap': 1 coordinates from 18446744073709551615 past the state's 2");
}

TEST_CASE("the box predicate is the signed distance to the box", "[trajectory][predicate]") {
  const predicate<double> p = box<double>("in", two_agents, 0, {0.0, 0.0}, {2.0, 1.0});
  std::vector<double> x(12, 0.0);
  x[1] = 0.5, x[4] = 0.25;  // step 1 inside: nearest face y = 0 at 0.25
  CHECK(p.value(x, 1, 0, nullptr) == Approx(0.25));
  check_gradient(p, x, 1);
  x[1] = 3.0, x[4] = 2.0;  // outside beyond the corner (2, 1): distance sqrt(2)
  CHECK(p.value(x, 1, 0, nullptr) == Approx(-std::sqrt(2.0)));
  check_gradient(p, x, 1);
  x[1] = 1.0, x[4] = -0.5;  // outside below one face
  CHECK(p.value(x, 1, 0, nullptr) == Approx(-0.5));
  check_gradient(p, x, 1);
  CHECK_THROWS_WITH(box<double>("bad", two_agents, 0, {0.0, 1.0}, {1.0, 1.0}),
                    "predicate 'bad': empty box in coordinate 1");
}

TEST_CASE("random points agree with a brute-force box distance", "[trajectory][predicate]") {
  const joint_layout one{1, 1, 2, false};
  const predicate<double> p = box<double>("in", one, 0, {-1.0, 0.0}, {1.0, 3.0});
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-3, 5);
  INFO("seed 9");
  for (int i = 0; i < 500; ++i) {
    const std::vector<double> x{u(rng), u(rng)};
    // Reference: the distance to the nearest point of the box boundary, by dense sampling.
    double best = 1e9;
    for (int k = 0; k <= 4000; ++k) {
      const double s = k / 4000.0;
      for (auto [bx, by] :
           {std::pair{-1 + 2 * s, 0.0}, {-1 + 2 * s, 3.0}, {-1.0, 3 * s}, {1.0, 3 * s}})
        best = std::min(best, std::hypot(x[0] - bx, x[1] - by));
    }
    const bool inside = x[0] > -1 && x[0] < 1 && x[1] > 0 && x[1] < 3;
    CHECK(p.value(x, 0, 0, nullptr) == Approx(inside ? best : -best).margin(2e-3));
  }
}

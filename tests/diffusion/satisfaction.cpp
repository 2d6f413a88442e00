#include "ltldiff/diffusion/satisfaction.hpp"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/evaluate.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/trace.hpp"

using namespace ltldiff::diffusion;
using namespace ltldiff::trajectory;
namespace ltlf = ltldiff::ltlf;

namespace {

const joint_layout layout2{2, 5, 2, false};

std::vector<predicate<double>> regions() {
  return {ball<double>("a", layout2, 0, {1.0, 1.0}, 0.5),
          box<double>("b", layout2, 1, {-2.0, 0.0}, {-1.0, 1.0})};
}

}  // namespace

TEST_CASE("the satisfaction gradient agrees with finite differences", "[diffusion][satisfaction]") {
  ltlf::formula_store s;
  satisfaction<double> sat(s, ltlf::parse(s, "!b U a & F G b"), regions(), layout2, {0.1, -10.0});
  std::mt19937_64 rng(21);
  std::normal_distribution<double> d(0.0, 1.0);
  INFO("seed 21");
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> x(20);
    for (double& v : x) v = d(rng);
    std::vector<double> g(20);
    const double rho = sat.gradient(x, g);
    for (std::size_t i = 0; i < x.size(); ++i) {
      std::vector<double> up = x, down = x;
      up[i] += 1e-6, down[i] -= 1e-6;
      std::vector<double> scratch(20);
      const double fd = (sat.gradient(up, scratch) - sat.gradient(down, scratch)) / 2e-6;
      CHECK(g[i] == Approx(fd).margin(1e-5));
    }
    std::vector<double> unit(20);
    CHECK(sat.target(x, unit) == rho);
    double n = 0;
    for (double v : unit) n += v * v;
    CHECK((n == Approx(1.0) || n == 0.0));
  }
}

TEST_CASE("the exact verdict agrees with evaluating the predicates' sign trace",
          "[diffusion][satisfaction]") {
  ltlf::formula_store s;
  const ltlf::formula f = ltlf::parse(s, "!b U a");
  satisfaction<double> sat(s, f, regions(), layout2);
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  INFO("seed 22");
  int yes = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<double> x(20);
    for (double& v : x) v = u(rng);
    const auto& table = sat.signals(x);
    ltlf::trace tr({"a", "b"}, 5);
    for (std::size_t h = 0; h < 5; ++h) {
      tr.set(0, h, table[2 * h] > 0);
      tr.set(1, h, table[2 * h + 1] > 0);
    }
    const bool expected = ltlf::holds(s, f, tr);
    CHECK(sat.satisfied(x) == expected);
    yes += expected;
  }
  CHECK(yes > 20);  // both verdicts occur
  CHECK(yes < 380);
  std::vector<predicate<double>> twice = regions();
  twice.push_back(twice.front());
  CHECK_THROWS_WITH(satisfaction<double>(s, f, twice, layout2),
                    "satisfaction: two predicates are named 'a'");
}

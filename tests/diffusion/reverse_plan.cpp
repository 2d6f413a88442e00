#include "ltldiff/diffusion/reverse_plan.hpp"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/nn/random.hpp"

using namespace ltldiff::diffusion;

namespace {

// The exact ε-predictor for data x_0 ~ N(m, v): E[ε | x_t] = sqrt(1 − ᾱ)(x_t − sqrt(ᾱ) m) /
// (ᾱ v + 1 − ᾱ). With it, a correct sampler must return N(m, v).
Eigen::ArrayXd oracle(const noise_schedule& s, std::size_t t, const Eigen::ArrayXd& x, double m,
                      double v) {
  const double ab = s.alpha_bar(t);
  return std::sqrt(1 - ab) * (x - std::sqrt(ab) * m) / (ab * v + 1 - ab);
}

std::pair<double, double> run(const noise_schedule& s, const reverse_plan& p, unsigned seed) {
  std::mt19937_64 rng(seed);
  ltldiff::nn::normal_generator<double> noise;
  Eigen::ArrayXd x(40000), z(40000);
  noise.fill(rng, x);
  for (const reverse_step& st : p.steps) {
    const Eigen::ArrayXd eps = oracle(s, st.t, x, 1.5, 0.25);
    x = st.c_x * x + st.c_eps * eps;
    if (st.sigma > 0) {
      noise.fill(rng, z);
      x += st.sigma * z;
    }
  }
  const double m = x.mean();
  return {m, (x - m).square().mean()};
}

}  // namespace

TEST_CASE("DDPM and DDIM with the exact noise predictor recover the data distribution",
          "[diffusion][sampler]") {
  // Few steps bias the variance (the reverse kernels are only approximately Gaussian with
  // these variances), so the checks use many steps; the bias must shrink with the step count.
  const noise_schedule s = noise_schedule::squared_cosine(1000);
  SECTION("DDPM, sigma^2 = beta (the paper's Algorithm 1)") {
    const auto [m, v] = run(s, ddpm_plan(s), 1);
    CHECK(m == Approx(1.5).margin(0.02));
    CHECK(v == Approx(0.25).epsilon(0.03));
  }
  SECTION("DDPM, posterior variance") {
    const auto [m, v] = run(s, ddpm_plan(s, ddpm_variance::posterior), 2);
    CHECK(m == Approx(1.5).margin(0.02));
    CHECK(v == Approx(0.25).epsilon(0.03));
  }
  SECTION("DDIM, 250 steps, eta = 0 and 0.5") {
    const double eta = GENERATE(0.0, 0.5);
    const auto [m, v] = run(s, ddim_plan(s, 250, eta), 3);
    CHECK(m == Approx(1.5).margin(0.02));
    CHECK(v == Approx(0.25).epsilon(0.03));
  }
  SECTION("DDIM's variance error shrinks with the step count") {
    const double e10 = std::abs(run(s, ddim_plan(s, 10), 4).second - 0.25);
    const double e50 = std::abs(run(s, ddim_plan(s, 50), 4).second - 0.25);
    const double e250 = std::abs(run(s, ddim_plan(s, 250), 4).second - 0.25);
    CHECK(e50 < e10);
    CHECK(e250 < e50);
  }
}

TEST_CASE("the paper's score-form update is the epsilon-form DDPM step", "[diffusion][sampler]") {
  // Algorithm 1: τ ← (τ + (1 − α) s) / sqrt(α) + sqrt(1 − α) ε with the score
  // s = −ε̂ / sqrt(1 − ᾱ): the coefficients of τ, ε̂ and the noise must match ddpm_plan's.
  const noise_schedule s = noise_schedule::linear(50);
  const reverse_plan p = ddpm_plan(s);
  for (const reverse_step& st : p.steps) {
    const double a = s.alpha(st.t), ab = s.alpha_bar(st.t);
    CHECK(st.c_x == Approx(1 / std::sqrt(a)));
    CHECK(st.c_eps == Approx((1 - a) / std::sqrt(a) * (-1 / std::sqrt(1 - ab))));
    CHECK(st.sigma == Approx(st.t == 0 ? 0.0 : std::sqrt(1 - a)));
  }
}

TEST_CASE("DDIM over every step with eta = 1 is DDPM with the posterior variance",
          "[diffusion][sampler]") {
  const noise_schedule s = noise_schedule::cosine(30);
  const reverse_plan a = ddim_plan(s, 30, 1.0), b = ddpm_plan(s, ddpm_variance::posterior);
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    CHECK(a.steps[k].t == b.steps[k].t);
    CHECK(a.steps[k].c_x == Approx(b.steps[k].c_x));
    CHECK(a.steps[k].c_eps == Approx(b.steps[k].c_eps));
    CHECK(a.steps[k].sigma == Approx(b.steps[k].sigma).margin(1e-12));
  }
}

TEST_CASE("DDIM visits evenly spaced steps, leading or trailing", "[diffusion][sampler]") {
  const noise_schedule s = noise_schedule::linear(100);
  CHECK(ddim_plan(s, 10).timesteps() ==
        std::vector<std::size_t>{90, 80, 70, 60, 50, 40, 30, 20, 10, 0});
  CHECK(ddim_plan(s, 10, 0.0, spacing::trailing).timesteps() ==
        std::vector<std::size_t>{99, 89, 79, 69, 59, 49, 39, 29, 19, 9});
  CHECK(ddim_plan(s, 3).timesteps() == std::vector<std::size_t>{66, 33, 0});
  CHECK(ddim_plan(s, 3, 0.0, spacing::trailing).timesteps() ==
        std::vector<std::size_t>{99, 66, 33});
  CHECK_THROWS_WITH(ddim_plan(s, 101), "ddim: 101 steps requested, the schedule has 100");
  CHECK_THROWS_WITH(ddim_plan(s, 0), "ddim: 0 steps requested, the schedule has 100");
  CHECK_THROWS_WITH(ddim_plan(s, 10, 1.5), "ddim: eta must be in [0, 1]");
}

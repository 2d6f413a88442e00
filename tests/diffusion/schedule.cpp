#include "ltldiff/diffusion/schedule.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/nn/random.hpp"

using namespace ltldiff::diffusion;

TEST_CASE("the linear schedule runs from beta_start to beta_end", "[diffusion][schedule]") {
  const noise_schedule s = noise_schedule::linear(1000);
  CHECK(s.beta(0) == Approx(1e-4));
  CHECK(s.beta(999) == Approx(0.02));
  CHECK(s.beta(500) == Approx(1e-4 + (0.02 - 1e-4) * 500 / 999.0));
  // ᾱ_T of the DDPM paper's schedule is about 4e-5: the last step is almost pure noise.
  CHECK(s.alpha_bar(999) == Approx(4.04e-5).epsilon(0.02));
}

TEST_CASE("cosine schedules follow their closed forms", "[diffusion][schedule]") {
  const std::size_t T = 100;
  const double s = 0.008;
  auto f = [&](double t, int p) {
    return std::pow(std::cos((t / T + s) / (1 + s) * std::numbers::pi / 2), p);
  };
  const noise_schedule c1 = noise_schedule::cosine(T), c2 = noise_schedule::squared_cosine(T);
  for (std::size_t t : {0u, 10u, 50u, 90u}) {
    CHECK(c1.alpha_bar(t) == Approx(f(double(t + 1), 1) / f(0, 1)).epsilon(1e-9));
    CHECK(c2.alpha_bar(t) == Approx(f(double(t + 1), 2) / f(0, 2)).epsilon(1e-9));
  }
  CHECK(c2.beta(T - 1) == 0.999);  // f(T) = 0: clipped
  for (std::size_t t = 1; t < T; ++t) CHECK(c2.alpha_bar(t) < c2.alpha_bar(t - 1));
}

TEST_CASE("bad schedules are rejected", "[diffusion][schedule]") {
  CHECK_THROWS_WITH(noise_schedule::linear(0), "noise schedule: needs at least one step");
  CHECK_THROWS_WITH(noise_schedule::from_betas({0.1, 1.5}),
                    "noise schedule: beta_1 = 1.500000 is not in (0, 1)");
  CHECK_THROWS_WITH(noise_schedule::from_betas(std::vector<double>(2000, 0.5)),
                    Catch::Contains("noise schedule: alpha_bar underflows to 0 at step"));
}

TEST_CASE("q_sample gives x_t the mean and variance of q(x_t | x_0)", "[diffusion][schedule]") {
  const noise_schedule s = noise_schedule::squared_cosine(100);
  std::mt19937_64 rng(3);
  ltldiff::nn::normal_generator<double> noise;
  const Eigen::Index B = 20000;
  Eigen::MatrixXd x0 = Eigen::MatrixXd::Constant(1, B, 2.0), eps(1, B), xt;
  noise.fill(rng, eps);
  const std::vector<std::size_t> t(static_cast<std::size_t>(B), 40);
  q_sample<double>(s, x0, eps, t, xt);
  const double m = xt.mean(), v = (xt.array() - m).square().mean();
  CHECK(m == Approx(2.0 * std::sqrt(s.alpha_bar(40))).epsilon(0.02));
  CHECK(v == Approx(1 - s.alpha_bar(40)).epsilon(0.03));
  CHECK_THROWS_WITH(
      q_sample<double>(s, x0, eps, std::vector<std::size_t>(static_cast<std::size_t>(B), 100), xt),
      "q_sample: step 100 is past the schedule's 100 steps");
}

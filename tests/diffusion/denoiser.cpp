#include "ltldiff/diffusion/denoiser.hpp"

#include <cmath>
#include <random>
#include <sstream>

#include <catch2/catch.hpp>

#include "ltldiff/diffusion/ltlmag.hpp"

using namespace ltldiff::diffusion;

namespace {

using point = Eigen::Matrix<float, 1, 2>;  // a "trajectory" of one 2-D step

// The mixture 0.3·N((−2, −1), 0.3²I) + 0.7·N((2, 1.5), 0.3²I).
const Eigen::Vector2f mode0{-2.0f, -1.0f}, mode1{2.0f, 1.5f};

Eigen::MatrixXf mixture(std::size_t n, std::mt19937_64& rng) {
  std::bernoulli_distribution second(0.7);
  std::normal_distribution<float> d(0.0f, 0.3f);
  Eigen::MatrixXf x(2, static_cast<Eigen::Index>(n));
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    const Eigen::Vector2f& m = second(rng) ? mode1 : mode0;
    x.col(j) << m.x() + d(rng), m.y() + d(rng);
  }
  return x;
}

denoiser<float> trained_on_mixture(std::ostream* log) {
  std::mt19937_64 rng(101);
  denoiser<float> net({2, 0, 0, 16, {64, 64}, ltldiff::nn::activation::mish}, rng);
  const denoiser_dataset<float> data{mixture(4000, rng), Eigen::MatrixXf(0, 1)};
  train_options o;
  o.steps = 3000;
  o.batch = 256;
  o.learning_rate = 2e-3;
  o.ema_decay = 0.995;
  o.log_every = 1000;
  o.log = log;
  (void)train(net, noise_schedule::squared_cosine(100), data, o, rng);
  return net;
}

// Trained once per process; GENERATE re-runs a test's body for each sampler.
std::ostringstream mixture_log;
const denoiser<float>& mixture_net() {
  static const denoiser<float> net = trained_on_mixture(&mixture_log);
  return net;
}

}  // namespace

TEST_CASE("a denoiser learns a 2-D Gaussian mixture: mode weights and means",
          "[diffusion][denoiser][statistical]") {
  const denoiser<float>& net = mixture_net();
  CHECK(mixture_log.str().find("step 3000/3000  loss ") != std::string::npos);
  const noise_schedule s = noise_schedule::squared_cosine(100);
  const auto plan = GENERATE(0, 1);
  ltlmag_sampler<point, 1> sampler({&net}, nullptr, plan == 0 ? ddpm_plan(s) : ddim_plan(s, 25));
  CHECK(sampler.kind() == method::base);
  std::mt19937_64 rng(202);
  const Eigen::MatrixXf& x =
      sampler.sample(rng, 2000, Eigen::MatrixXf(0, 1), Eigen::MatrixXf(0, 1));
  INFO((plan == 0 ? "DDPM" : "DDIM-25") << ", training seed 101, sampling seed 202");
  Eigen::Vector2f sum[2] = {Eigen::Vector2f::Zero(), Eigen::Vector2f::Zero()};
  int count[2] = {0, 0}, stray = 0;
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    const Eigen::Vector2f p = x.col(j);
    const int k = (p - mode0).norm() < (p - mode1).norm() ? 0 : 1;
    if ((p - (k ? mode1 : mode0)).norm() > 1.5f) ++stray;
    sum[k] += p, ++count[k];
  }
  CHECK(double(count[1]) / 2000 == Approx(0.7).margin(0.04));
  CHECK((sum[0] / float(count[0]) - mode0).norm() < 0.15f);
  CHECK((sum[1] / float(count[1]) - mode1).norm() < 0.15f);
  CHECK(stray < 40);  // under 2% of samples far from both modes
}

TEST_CASE("half-width weights sample the mixture as the float weights do",
          "[diffusion][denoiser][statistical][bf16]") {
  denoiser<float> half = mixture_net();
  half.set_half_weights(true);
  REQUIRE(half.half_weights());
  const noise_schedule s = noise_schedule::squared_cosine(100);
  const ltlmag_sampler<point, 1> exact({&mixture_net()}, nullptr, ddpm_plan(s));
  const ltlmag_sampler<point, 1> approx({&half}, nullptr, ddpm_plan(s));
  // One sample per call (batch 1, where the bfloat16 copy is used), the same seed for both.
  const int n = 500;
  int second[2] = {0, 0}, apart = 0;
  double distance = 0;
  for (int j = 0; j < n; ++j) {
    std::mt19937_64 a(5000 + j), b(5000 + j);
    const Eigen::Vector2f p = exact.sample(a, 1, Eigen::MatrixXf(0, 1), Eigen::MatrixXf(0, 1));
    const Eigen::Vector2f q = approx.sample(b, 1, Eigen::MatrixXf(0, 1), Eigen::MatrixXf(0, 1));
    second[0] += (p - mode1).norm() < (p - mode0).norm();
    second[1] += (q - mode1).norm() < (q - mode0).norm();
    distance += (p - q).norm();
    apart += (p - q).norm() > 0.5f;
  }
  INFO("sampling seeds 5000 ... 5499: second mode "
       << second[0] << " (float) vs " << second[1] << " (bfloat16) of " << n << "; mean distance "
       << distance / n << ", " << apart << " pairs more than 0.5 apart");
  CHECK(double(second[1]) / n == Approx(0.7).margin(0.06));
  CHECK(std::abs(second[0] - second[1]) <= 10);  // the same seed picks the same mode
  CHECK(distance / n < 0.05);
  CHECK(apart <= 10);
}

TEST_CASE("denoiser training is deterministic for a seed", "[diffusion][denoiser]") {
  auto run = [] {
    std::mt19937_64 rng(7);
    denoiser<float> net({2, 0, 1, 8, {16}, ltldiff::nn::activation::silu}, rng);
    Eigen::MatrixXf obs(1, 50);
    std::normal_distribution<float> d;
    for (Eigen::Index j = 0; j < 50; ++j) obs(0, j) = d(rng);
    const denoiser_dataset<float> data{mixture(50, rng), obs};
    train_options o;
    o.steps = 20;
    o.batch = 8;
    (void)train(net, noise_schedule::linear(10), data, o, rng);
    return net.network().mlp().parameters();
  };
  CHECK(run() == run());
}

TEST_CASE("denoiser training rejects data of the wrong shape", "[diffusion][denoiser]") {
  std::mt19937_64 rng(7);
  denoiser<float> net({2, 0, 1, 8, {16}, ltldiff::nn::activation::silu}, rng);
  const noise_schedule s = noise_schedule::linear(10);
  CHECK_THROWS_WITH(
      train(net, s,
            denoiser_dataset<float>{Eigen::MatrixXf::Zero(3, 4), Eigen::MatrixXf::Zero(1, 4)}, {},
            rng),
      "denoiser training: trajectory rows: expected 2, got 3");
  CHECK_THROWS_WITH(
      train(net, s,
            denoiser_dataset<float>{Eigen::MatrixXf::Zero(2, 4), Eigen::MatrixXf::Zero(2, 4)}, {},
            rng),
      "denoiser training: conditions (one column, or one per trajectory): expected 1×4, got 2×4");
  CHECK_THROWS_WITH(
      train(net, s,
            denoiser_dataset<float>{Eigen::MatrixXf::Zero(2, 0), Eigen::MatrixXf::Zero(1, 0)}, {},
            rng),
      "denoiser training: the dataset is empty");
}

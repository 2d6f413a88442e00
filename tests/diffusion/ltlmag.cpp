#include "ltldiff/diffusion/ltlmag.hpp"

#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/embedding.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "toy/two_agent_task.hpp"

using namespace ltldiff::diffusion;
namespace ltlf = ltldiff::ltlf;

namespace {

// Everything the toy task needs, trained once for all test cases.
struct toy_models {
  ltlf::formula_store store;
  ltlf::formula f = ltlf::parse(store, toy::formula_text);
  noise_schedule schedule = noise_schedule::squared_cosine(50);
  Eigen::MatrixXf z;
  std::mt19937_64 rng{2025};
  Eigen::MatrixXf demos = toy::demonstrations(2000, rng);
  satisfaction<float> sat{store, f, toy::predicates(), toy::layout()};
  std::vector<denoiser<float>> pi;
  regressor<float> g{regressor_config{2 * 16, 128, 32, {128, 128}, ltldiff::nn::activation::mish, true}, rng};

  toy_models() {
    const std::vector<float> e = ltlf::embed<float>(store, f, {"in_a", "in_b"}, 128);
    z = Eigen::Map<const Eigen::VectorXf>(e.data(), 128);
    train_options o;
    o.steps = 2000;
    o.batch = 128;
    o.learning_rate = 1e-3;
    o.ema_decay = 0.995;
    for (std::size_t n = 0; n < toy::agents; ++n) {
      pi.emplace_back(denoiser_config{16, 0, 0, 32, {128, 128}, ltldiff::nn::activation::mish}, rng);
      const denoiser_dataset<float> d{demos.middleRows(Eigen::Index(16 * n), 16), Eigen::MatrixXf(0, 1)};
      (void)train(pi.back(), schedule, d, o, rng);
    }
    regressor_data<float> data(demos, z, sat, schedule);
    (void)train(g, data, o, rng);
  }
  double rate(const Eigen::MatrixXf& joint) {
    int yes = 0;
    for (Eigen::Index j = 0; j < joint.cols(); ++j)
      yes += sat.satisfied(std::span<const float>(joint.col(j).data(), 32));
    return double(yes) / double(joint.cols());
  }
};

toy_models& models() {
  static toy_models m;
  return m;
}

}  // namespace

// One test case, two sections: the models are trained once per process (ctest runs each test
// case in its own), and training dominates the cost.
TEST_CASE("regressor guidance raises the satisfaction rate of a two-agent ordering",
          "[diffusion][ltlmag][statistical]") {
  toy_models& m = models();
  const Eigen::MatrixXf none(0, 2);
  std::array<const denoiser<float>*, 2> pi{&m.pi[0], &m.pi[1]};
  ltlmag_sampler<toy::trajectory, 2> base(pi, nullptr, ddpm_plan(m.schedule));
  ltlmag_sampler<toy::trajectory, 2> guided(pi, &m.g, ddpm_plan(m.schedule));
  CHECK(base.kind() == method::base);
  CHECK(guided.kind() == method::ltldog_r);

  SECTION("with the paper's guidance schedule") {
    std::mt19937_64 a(7), b(7);
    const double unguided = m.rate(base.sample(a, 1000, m.z, none));
    const double with_g = m.rate(guided.sample(b, 1000, m.z, none));
    INFO("training seed 2025, sampling seed 7: unguided " << unguided << ", guided " << with_g
         << ", demonstrations " << m.rate(m.demos));
    CHECK(unguided == Approx(m.rate(m.demos)).margin(0.1));
    CHECK(with_g > unguided + 0.05);
    // Stronger guidance (ξ = 0.3, still the paper's 2ξ → 0.1ξ shape) coordinates more samples.
    guided.guidance().xi = 0.3;
    std::mt19937_64 c(7);
    const double strong = m.rate(guided.sample(c, 1000, m.z, none));
    INFO("xi 0.3: " << strong);
    CHECK(strong > unguided + 0.1);
  }

  SECTION("with the implied clean trajectory clipped to the data's range") {
    guided.guidance().xi = 0.3;
    base.clip_sample() = guided.clip_sample() = 1.5;  // the demonstrations lie in [−1, 1]²
    std::mt19937_64 a(7), b(7);
    const Eigen::MatrixXf u = base.sample(a, 1000, m.z, none);
    const Eigen::MatrixXf& g = guided.sample(b, 1000, m.z, none);
    const double unguided = m.rate(u), with_g = m.rate(g);
    INFO("training seed 2025, sampling seed 7, clip 1.5: unguided " << unguided << ", guided "
         << with_g << ", largest coordinates " << u.cwiseAbs().maxCoeff() << " and "
         << g.cwiseAbs().maxCoeff());
    CHECK(u.cwiseAbs().maxCoeff() <= 1.5f);
    CHECK(g.cwiseAbs().maxCoeff() < 1.6f);  // guidance moves the last step by at most 0.03
    CHECK(unguided == Approx(m.rate(m.demos)).margin(0.1));
    CHECK(with_g > unguided + 0.15);
  }
}

namespace {

using small = Eigen::Matrix<double, 3, 2>;

denoiser<double> small_policy(std::size_t embedding, std::mt19937_64& rng) {
  return denoiser<double>({6, embedding, 1, 8, {8}, ltldiff::nn::activation::tanh}, rng);
}

}  // namespace

TEST_CASE("the sampler runs any agent count and unpacks joint samples", "[diffusion][ltlmag]") {
  std::mt19937_64 rng(3);
  std::vector<denoiser<double>> pi;
  for (int n = 0; n < 3; ++n) pi.push_back(small_policy(4, rng));
  regressor<double> g({18, 4, 8, {8}, ltldiff::nn::activation::tanh, true}, rng);
  const noise_schedule s = noise_schedule::linear(20);
  ltlmag_sampler<small> sampler({&pi[0], &pi[1], &pi[2]}, &g, ddim_plan(s, 5, 0.5));
  CHECK(sampler.agents() == 3);
  CHECK(sampler.kind() == method::ltldiff);
  const Eigen::MatrixXd z = Eigen::MatrixXd::Constant(4, 1, 0.5), obs = Eigen::MatrixXd::Ones(1, 3);
  std::mt19937_64 a(11), b(11);
  const Eigen::MatrixXd x = sampler.sample(a, 5, z, obs);
  const auto joint = sampler.sample_trajectories(b, 5, z, obs);  // same seed: same bits
  REQUIRE(joint.size() == 5);
  REQUIRE(joint[0].size() == 3);
  for (std::size_t j = 0; j < 5; ++j)
    for (std::size_t n = 0; n < 3; ++n)
      for (int h = 0; h < 3; ++h)
        for (int d = 0; d < 2; ++d)
          CHECK(joint[j][n](h, d) == x(Eigen::Index(6 * n + 3 * d + h), Eigen::Index(j)));
  ltlmag_sampler<small> unguided({&pi[0], &pi[1], &pi[2]}, nullptr, ddpm_plan(s));
  CHECK(unguided.kind() == method::ltldiff_unguided);
  CHECK(to_string(method::ltldog_r) == "LTLDoG-R");
  CHECK_THROWS_WITH((ltlmag_sampler<small, 2>::unpack(x, 3)),
                    "ltlmag: cannot unpack 18 rows as 3 agents of 6 numbers");
  CHECK_THROWS_WITH(ltlmag_sampler<small>::unpack(x, 2),
                    "ltlmag: cannot unpack 18 rows as 2 agents of 6 numbers");
}

TEST_CASE("the sampler rejects inconsistent parts with the reason", "[diffusion][ltlmag]") {
  std::mt19937_64 rng(3);
  denoiser<double> a = small_policy(4, rng), b = small_policy(0, rng);
  denoiser<double> wrong({5, 4, 1, 8, {8}, ltldiff::nn::activation::tanh}, rng);
  regressor<double> g({10, 4, 8, {8}, ltldiff::nn::activation::tanh, false}, rng);
  const reverse_plan p = ddpm_plan(noise_schedule::linear(10));
  using two = ltlmag_sampler<small, 2>;
  CHECK_THROWS_WITH(two({&a, &b}, nullptr, p),
                    "ltlmag: agents 0 and 1 disagree on their conditioning (embedding or observation size)");
  CHECK_THROWS_WITH(two({&a, &wrong}, nullptr, p),
                    "ltlmag: agent 1's policy denoises 5 numbers, the trajectory type has 6");
  CHECK_THROWS_WITH(two({&a, nullptr}, nullptr, p), "ltlmag: agent 1 has no policy");
  CHECK_THROWS_WITH(two({&a, &a}, &g, p), "ltlmag: the regressor reads 10 numbers, the joint trajectory has 12");
  CHECK_THROWS_WITH(two({&a, &a}, nullptr, reverse_plan{}), "ltlmag: the reverse plan has no steps");
  two ok({&a, &a}, nullptr, p);
  CHECK_THROWS_WITH(ok.sample(rng, 2, Eigen::MatrixXd::Zero(4, 1), Eigen::MatrixXd::Zero(1, 1)),
                    "ltlmag: observations are 1×1, expected 1×2 (one column per agent)");
  CHECK_THROWS_WITH(ok.sample(rng, 0, Eigen::MatrixXd::Zero(4, 1), Eigen::MatrixXd::Zero(1, 2)),
                    "ltlmag: the batch must have at least one sample");
  CHECK_THROWS_WITH(ok.sample(rng, 1, Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Zero(1, 2)),
                    Catch::Contains("denoiser: embedding has 3 rows"));
  CHECK_THROWS_WITH(ok.sample(rng, 1, Eigen::MatrixXd::Zero(4, 0), Eigen::MatrixXd::Zero(1, 2)),
                    Catch::Contains("denoiser: embedding has 0 columns, expected 1"));
}

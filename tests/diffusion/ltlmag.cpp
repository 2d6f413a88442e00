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

TEST_CASE("regressor guidance raises the satisfaction rate of a two-agent ordering",
          "[diffusion][ltlmag][statistical]") {
  toy_models& m = models();
  const Eigen::MatrixXf none(0, 2);
  std::array<const denoiser<float>*, 2> pi{&m.pi[0], &m.pi[1]};
  ltlmag_sampler<toy::trajectory, 2> base(pi, nullptr, ddpm_plan(m.schedule));
  ltlmag_sampler<toy::trajectory, 2> guided(pi, &m.g, ddpm_plan(m.schedule));
  CHECK(base.kind() == method::base);
  CHECK(guided.kind() == method::ltldog_r);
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

TEST_CASE("clipping the implied clean trajectory keeps samples in range and guidance effective",
          "[diffusion][ltlmag][statistical]") {
  toy_models& m = models();
  const Eigen::MatrixXf none(0, 2);
  std::array<const denoiser<float>*, 2> pi{&m.pi[0], &m.pi[1]};
  ltlmag_sampler<toy::trajectory, 2> base(pi, nullptr, ddpm_plan(m.schedule));
  ltlmag_sampler<toy::trajectory, 2> guided(pi, &m.g, ddpm_plan(m.schedule), {0.3, 2.0, 0.1});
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
  WARN("clip 1.5: unguided " << unguided << ", guided (xi 0.3) " << with_g);
}

#include "ltldiff/diffusion/ltlmag.hpp"

#include <array>
#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/embedding.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "two_agent_task.hpp"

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
  regressor<float> g{
      regressor_config{2 * 16, 128, 32, {128, 128}, ltldiff::nn::activation::mish, true}, rng};

  toy_models() {
    const std::vector<float> e = ltlf::embed<float>(store, f, {"in_a", "in_b"}, 128);
    z = Eigen::Map<const Eigen::VectorXf>(e.data(), 128);
    train_options o;
    o.steps = 2000;
    o.batch = 128;
    o.learning_rate = 1e-3;
    o.ema_decay = 0.995;
    for (std::size_t n = 0; n < toy::agents; ++n) {
      pi.emplace_back(denoiser_config{16, 0, 0, 32, {128, 128}, ltldiff::nn::activation::mish},
                      rng);
      const denoiser_dataset<float> d{demos.middleRows(Eigen::Index(16 * n), 16),
                                      Eigen::MatrixXf(0, 1)};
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
    INFO("training seed 2025, sampling seed 7: unguided "
         << unguided << ", guided " << with_g << ", demonstrations " << m.rate(m.demos));
    CHECK(unguided == Approx(m.rate(m.demos)).margin(0.1));
    CHECK(with_g > unguided + 0.05);
    // Stronger guidance (ξ = 0.3, still the paper's 2ξ → 0.1ξ shape) coordinates more samples.
    guided.set_options({.guidance = {.xi = 0.3}});
    std::mt19937_64 c(7);
    const double strong = m.rate(guided.sample(c, 1000, m.z, none));
    INFO("xi 0.3: " << strong);
    CHECK(strong > unguided + 0.1);
  }

  SECTION("with the implied clean trajectory clipped to the data's range") {
    // The demonstrations lie in [−1, 1]².
    guided.set_options({.guidance = {.xi = 0.3}, .clip_sample = 1.5});
    base.set_options({.clip_sample = 1.5});
    std::mt19937_64 a(7), b(7);
    const Eigen::MatrixXf u = base.sample(a, 1000, m.z, none);
    const Eigen::MatrixXf& g = guided.sample(b, 1000, m.z, none);
    const double unguided = m.rate(u), with_g = m.rate(g);
    INFO("training seed 2025, sampling seed 7, clip 1.5: unguided "
         << unguided << ", guided " << with_g << ", largest coordinates " << u.cwiseAbs().maxCoeff()
         << " and " << g.cwiseAbs().maxCoeff());
    CHECK(u.cwiseAbs().maxCoeff() <= 1.5f);
    CHECK(g.cwiseAbs().maxCoeff() < 1.6f);  // guidance moves the last step by at most 0.03
    CHECK(unguided == Approx(m.rate(m.demos)).margin(0.1));
    CHECK(with_g > unguided + 0.15);
  }
}

TEST_CASE("half-width weights keep the two-agent satisfaction rates",
          "[diffusion][ltlmag][statistical][bf16]") {
  toy_models& m = models();
  std::vector<denoiser<float>> half_pi = m.pi;
  for (auto& p : half_pi) p.set_half_weights(true);
  regressor<float> half_g = m.g;
  half_g.set_half_weights(true);
  const Eigen::MatrixXf none(0, 2);
  const ltlmag_sampler<toy::trajectory, 2> exact({&m.pi[0], &m.pi[1]}, &m.g, ddpm_plan(m.schedule),
                                                 {.guidance = {.xi = 0.3}});
  const ltlmag_sampler<toy::trajectory, 2> approx({&half_pi[0], &half_pi[1]}, &half_g,
                                                  ddpm_plan(m.schedule), {.guidance = {.xi = 0.3}});
  const ltlmag_sampler<toy::trajectory, 2> approx_base({&half_pi[0], &half_pi[1]}, nullptr,
                                                       ddpm_plan(m.schedule));
  // One sample per call (batch 1, where the bfloat16 copies are used), the same seeds.
  const int n = 400;
  int yes[3] = {0, 0, 0}, agree = 0;
  for (int j = 0; j < n; ++j) {
    std::mt19937_64 a(9000 + j), b(9000 + j), c(9000 + j);
    const bool e = m.rate(exact.sample(a, 1, m.z, none)) > 0.5;
    const bool h = m.rate(approx.sample(b, 1, m.z, none)) > 0.5;
    yes[0] += e, yes[1] += h, yes[2] += m.rate(approx_base.sample(c, 1, m.z, none)) > 0.5;
    agree += e == h;
  }
  INFO("sampling seeds 9000 ... 9399, xi 0.3: satisfied "
       << yes[0] << " (float) vs " << yes[1] << " (bfloat16), unguided bfloat16 " << yes[2]
       << ", same verdict " << agree << " of " << n);
  CHECK(std::abs(yes[0] - yes[1]) <= 16);  // within 0.04
  CHECK(agree >= n - 24);
  CHECK(yes[1] > yes[2] + 0.1 * n);  // guidance still works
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
                    "ltlmag: cannot unpack: agents (the sampler's count): expected 2, got 3");
  CHECK_THROWS_WITH(
      ltlmag_sampler<small>::unpack(x, 2),
      "ltlmag: cannot unpack: joint rows (agents × trajectory size): expected 12, got 18");
}

TEST_CASE("the sampler rejects inconsistent parts with the reason", "[diffusion][ltlmag]") {
  std::mt19937_64 rng(3);
  denoiser<double> a = small_policy(4, rng), b = small_policy(0, rng);
  denoiser<double> wrong({5, 4, 1, 8, {8}, ltldiff::nn::activation::tanh}, rng);
  regressor<double> g({10, 4, 8, {8}, ltldiff::nn::activation::tanh, false}, rng);
  const reverse_plan p = ddpm_plan(noise_schedule::linear(10));
  using two = ltlmag_sampler<small, 2>;
  CHECK_THROWS_WITH(
      two({&a, &b}, nullptr, p),
      "ltlmag: agents 0 and 1 disagree on their conditioning (embedding or observation size)");
  CHECK_THROWS_WITH(two({&a, &wrong}, nullptr, p),
                    "ltlmag: agent 1's policy's trajectory size (the type's): expected 6, got 5");
  CHECK_THROWS_WITH(two({&a, nullptr}, nullptr, p), "ltlmag: agent 1 has no policy");
  CHECK_THROWS_WITH(
      two({&a, &a}, &g, p),
      "ltlmag: the regressor's joint size (agents × trajectory size): expected 12, got 10");
  CHECK_THROWS_WITH(two({&a, &a}, nullptr, reverse_plan{}),
                    "ltlmag: the reverse plan has no steps");
  two ok({&a, &a}, nullptr, p);
  CHECK_THROWS_WITH(
      ok.sample(rng, 2, Eigen::MatrixXd::Zero(4, 1), Eigen::MatrixXd::Zero(1, 1)),
      "ltlmag: observations (agents·observation_size × batch, or × 1 for all samples; "
      "or observation_size × agents): expected 2×2, got 1×1");
  CHECK_THROWS_WITH(ok.sample(rng, 0, Eigen::MatrixXd::Zero(4, 1), Eigen::MatrixXd::Zero(1, 2)),
                    "ltlmag: the batch must have at least one sample");
  CHECK_THROWS_WITH(ok.sample(rng, 1, Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Zero(1, 2)),
                    "denoiser: embedding rows: expected 4, got 3");
  CHECK_THROWS_WITH(
      ok.sample(rng, 1, Eigen::MatrixXd::Zero(4, 0), Eigen::MatrixXd::Zero(1, 2)),
      "ltlmag: embedding columns (1 for all samples, or 1 per sample): expected 1, got 0");
  CHECK_THROWS_WITH(
      ok.sample(rng, 4, Eigen::MatrixXd::Zero(4, 3), Eigen::MatrixXd::Zero(1, 2)),
      "ltlmag: embedding columns (1 for all samples, or 1 per sample): expected 4, got 3");
}

namespace {

// Three guided, conditioned agents with one observation number each; DDIM with η = 0.5, so
// every step draws noise.
struct small_setup {
  std::mt19937_64 rng{3};
  std::vector<denoiser<double>> pi;
  regressor<double> g{{18, 4, 8, {8}, ltldiff::nn::activation::tanh, true}, rng};
  noise_schedule s = noise_schedule::linear(20);
  Eigen::MatrixXd z = Eigen::MatrixXd::Constant(4, 1, 0.5);
  small_setup() {
    for (int n = 0; n < 3; ++n) pi.push_back(small_policy(4, rng));
  }
  [[nodiscard]] ltlmag_sampler<small, 3> sampler(sampler_options o = {}) const {
    return {{&pi[0], &pi[1], &pi[2]}, &g, ddim_plan(s, 5, 0.5), o};
  }
};

}  // namespace

TEST_CASE("prepare, step and finish give the bits of sample()", "[diffusion][ltlmag]") {
  const small_setup m;
  const auto sampler = m.sampler({.guidance = {.xi = 0.3}, .clip_sample = 1.5});
  const Eigen::MatrixXd obs = Eigen::MatrixXd::Ones(1, 3);
  std::mt19937_64 a(11), b(11);
  const Eigen::MatrixXd x = sampler.sample(a, 4, m.z, obs);
  auto run = sampler.prepare(b, 4, m.z, obs);
  CHECK(run.steps() == 5);
  CHECK(run.batch() == 4);
  while (!run.done()) {
    const std::size_t k = run.next_step();
    sampler.step(run, b);
    CHECK(run.next_step() == k + 1);
  }
  CHECK(sampler.finish(std::move(run)) == x);
  CHECK(a() == b());  // and the engines drew the same numbers

  SECTION("a run cannot step past its end or finish early") {
    std::mt19937_64 c(1);
    auto s = sampler.prepare(c, 2, m.z, obs);
    sampler.step(s, c);
    CHECK_THROWS_WITH(sampler.finish(std::move(s)), "ltlmag: finish() after 1 of 5 steps");
    auto t = sampler.prepare(c, 2, m.z, obs);
    while (!t.done()) sampler.step(t, c);
    CHECK_THROWS_WITH(sampler.step(t, c), "ltlmag: step(): all 5 steps are done");
    const ltlmag_sampler<small, 3> other({&m.pi[0], &m.pi[1], &m.pi[2]}, &m.g, ddpm_plan(m.s));
    auto u = sampler.prepare(c, 2, m.z, obs);
    CHECK_THROWS_WITH(other.step(u, c),
                      "ltlmag: step(): the state was not prepared by this sampler");
    // The same plan and shapes over other networks (agents 0 and 1 swapped) are refused too.
    const ltlmag_sampler<small, 3> swapped({&m.pi[1], &m.pi[0], &m.pi[2]}, &m.g,
                                           ddim_plan(m.s, 5, 0.5));
    CHECK_THROWS_WITH(swapped.step(u, c),
                      "ltlmag: step(): the state was not prepared by this sampler");
  }
  SECTION("a run keeps the options it was prepared with") {
    auto changing = m.sampler({.guidance = {.xi = 0.3}, .clip_sample = 1.5});
    std::mt19937_64 c(11);
    auto s = changing.prepare(c, 4, m.z, obs);
    changing.set_options({.guidance = {.xi = 5}, .clip_sample = 0});
    while (!s.done()) changing.step(s, c);
    CHECK(changing.finish(std::move(s)) == x);
  }
  SECTION("a wrong number of engines is refused before the step changes anything") {
    std::vector<std::mt19937_64> two(2), four(4);
    auto s = sampler.prepare(std::span(four), m.z, obs);
    const Eigen::MatrixXd before = s.joint();
    CHECK_THROWS_WITH(sampler.step(s, std::span(two)),
                      "ltlmag: step: engines (one per sample): expected 4, got 2");
    CHECK(s.joint() == before);
    CHECK(s.next_step() == 0);
    std::array<std::mt19937_64, 4> fixed{};  // a std::array of engines steps like a span
    sampler.step(s, fixed);
    CHECK(s.next_step() == 1);
  }
  SECTION("runs in progress do not disturb each other") {
    std::mt19937_64 c(11), d(5);
    auto first = sampler.prepare(c, 4, m.z, obs);
    auto second = sampler.prepare(d, 3, m.z, obs);
    while (!first.done()) {
      sampler.step(first, c);
      if (!second.done()) sampler.step(second, d);
    }
    CHECK(sampler.finish(std::move(first)) == x);
  }
}

TEST_CASE("shared observations may be given per agent or as one joint column",
          "[diffusion][ltlmag]") {
  const small_setup m;
  const auto sampler = m.sampler();
  Eigen::MatrixXd per_agent(1, 3);
  per_agent << 0.1, -0.7, 1.3;
  const Eigen::MatrixXd joint = per_agent.reshaped(3, 1);
  std::mt19937_64 a(2), b(2);
  CHECK(sampler.sample(a, 3, m.z, per_agent) == sampler.sample(b, 3, m.z, joint));
}

// Draw order with one engine per sample: sample j draws only from engines[j], exactly what a
// one-sample run draws from that engine. The networks then run on the whole batch at once:
// Eigen's matrix-matrix product rounds differently from its matrix-vector product, so a
// batched sample agrees with its one-sample run to rounding, and bit for bit with itself
// whatever the other samples of a batch of the same size are.
TEST_CASE("per-sample observations and engines make each sample its own run",
          "[diffusion][ltlmag]") {
  const small_setup m;
  const auto sampler = m.sampler();
  constexpr Eigen::Index B = 4;
  Eigen::MatrixXd obs(3, B);   // agents · observation_size × batch
  obs << 0.1, -0.5, 0.9, 1.3,  //
      -0.7, 0.2, 0.0, -1.1,    //
      1.3, 0.4, -0.3, 0.6;
  auto engines_from = [](std::uint64_t seed) {
    std::vector<std::mt19937_64> e;
    for (Eigen::Index j = 0; j < B; ++j) e.emplace_back(seed + std::uint64_t(j));
    return e;
  };
  std::vector<std::mt19937_64> engines = engines_from(100);
  const auto run = sampler.prepare(std::span(engines), m.z, obs);
  const Eigen::MatrixXd x = sampler.sample(std::span(engines = engines_from(100)), m.z, obs);
  for (Eigen::Index j = 0; j < B; ++j) {
    INFO("sample " << j << ", engine seed " << 100 + j);
    std::mt19937_64 one(100 + std::uint64_t(j)), again(100 + std::uint64_t(j));
    // The noise is the one-sample run's, bit for bit.
    CHECK(run.joint().col(j) == sampler.prepare(one, 1, m.z, obs.col(j)).joint().col(0));
    const Eigen::MatrixXd single = sampler.sample(again, 1, m.z, obs.col(j));
    CHECK((single.col(0) - x.col(j)).cwiseAbs().maxCoeff() < 1e-12);
  }
  SECTION("changing one sample's observation and engine leaves the others' bits") {
    Eigen::MatrixXd other = obs;
    other.col(2) << 5, -5, 5;
    std::vector<std::mt19937_64> e = engines_from(100);
    e[2].seed(999);
    const Eigen::MatrixXd y = sampler.sample(std::span(e), m.z, other);
    CHECK(y.col(0) == x.col(0));
    CHECK(y.col(1) == x.col(1));
    CHECK(y.col(3) == x.col(3));
    CHECK(y.col(2) != x.col(2));
  }
  std::vector<std::mt19937_64> three = engines_from(1);
  three.pop_back();
  CHECK_THROWS_WITH(sampler.prepare(std::span(three), m.z, obs),
                    "ltlmag: observations (agents·observation_size × batch, or × 1 for all "
                    "samples; or observation_size × agents): expected 3×3, got 3×4");
}

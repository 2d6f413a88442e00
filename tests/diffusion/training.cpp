// The trainers' step() against a step assembled from the public pieces the way train() did
// before the trainers kept their buffers: a fresh input from conditioned_network::input, the
// tape's forward and backward, clip_grad_norm, adam::step and ema::update as three passes.
#include <algorithm>
#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

#include <catch2/catch.hpp>

#include "ltldiff/diffusion/denoiser.hpp"
#include "ltldiff/diffusion/regressor.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "two_agent_task.hpp"

using namespace ltldiff::diffusion;
namespace nn = ltldiff::nn;

namespace {

#if defined(__FP_FAST_FMA) || defined(__FP_FAST_FMAF)
constexpr bool may_contract = true;  // fused multiply-adds may round one formula two ways
#else
constexpr bool may_contract = false;
#endif

bool agree(const Eigen::VectorXf& a, const Eigen::VectorXf& b) {
  if (!may_contract) return a == b;
  return (a - b).cwiseAbs().maxCoeff() <= 1e-5f * std::max(1.0f, b.cwiseAbs().maxCoeff());
}
bool agree(double a, double b) {
  return may_contract ? std::abs(a - b) <= 1e-5 * std::abs(b) : a == b;
}

// Clip, AdamW, EMA as separate passes, with train_options' meaning.
struct reference_optimiser {
  nn::adam<float> opt;
  nn::ema<float> avg;
  Eigen::VectorXf grad;
  train_options o;

  reference_optimiser(const nn::mlp<float>& net, const train_options& options)
      : opt(net.parameters().size(),
            nn::adamw_options(float(options.learning_rate), float(options.weight_decay))),
        avg(net.parameters(), float(options.ema_decay)),
        grad(Eigen::VectorXf::Zero(net.parameters().size())),
        o(options) {}
  void update(nn::mlp<float>& net) {
    if (o.clip_norm > 0) (void)nn::clip_grad_norm(grad, float(o.clip_norm));
    opt.step(net.parameters(), grad);
    if (o.ema_decay > 0) avg.update(net.parameters());
  }
};

Eigen::MatrixXf normal(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  Eigen::MatrixXf m(rows, cols);
  nn::normal_generator<float>().fill(rng, m);
  return m;
}

train_options small_options() {
  train_options o;
  o.steps = 6;
  o.batch = 24;
  o.learning_rate = 3e-3;
  o.weight_decay = 1e-2;
  o.clip_norm = 0.5;  // small enough to clip
  o.ema_decay = 0.99;
  return o;
}

}  // namespace

static_assert(
    !std::is_constructible_v<denoiser_trainer<float>, denoiser<float>&, const noise_schedule&&,
                             const denoiser_dataset<float>&, const train_options&>,
    "a temporary schedule would dangle");
static_assert(
    !std::is_constructible_v<denoiser_trainer<float>, denoiser<float>&, const noise_schedule&,
                             const denoiser_dataset<float>&&, const train_options&>,
    "a temporary dataset would dangle");

TEST_CASE("a denoiser trainer step is the step built from the public pieces",
          "[diffusion][denoiser][training]") {
  const bool one_condition = GENERATE(false, true);
  INFO((one_condition ? "one condition column" : "a condition per trajectory") << ", seed 61");
  const denoiser_config cfg{6, 3, 2, 8, {32, 48}, nn::activation::mish};
  std::mt19937_64 init(61);
  const denoiser<float> start(cfg, init);
  const denoiser_dataset<float> data{normal(6, 40, init), normal(5, one_condition ? 1 : 40, init)};
  const noise_schedule s = noise_schedule::squared_cosine(30);
  const train_options o = small_options();

  denoiser<float> fast = start;
  denoiser_trainer<float> trainer(fast, s, data, o);
  std::mt19937_64 a(62);

  denoiser<float> slow = start;
  nn::mlp<float>& net = slow.network().mlp();
  reference_optimiser ref(net, o);
  std::mt19937_64 b(62);
  std::uniform_int_distribution<Eigen::Index> pick(0, 39);
  std::uniform_int_distribution<std::size_t> step(0, s.steps() - 1);
  nn::normal_generator<float> noise;
  nn::mlp_tape<float> tape;
  for (std::size_t k = 0; k < o.steps; ++k) {
    const double loss = trainer.step(a);

    Eigen::MatrixXf x0(6, 24), c(5, 24), eps(6, 24), xt;
    std::vector<std::size_t> t(24);
    for (Eigen::Index j = 0; j < 24; ++j) {
      const Eigen::Index i = pick(b);
      x0.col(j) = data.trajectories.col(i);
      c.col(j) = data.conditions.col(one_condition ? 0 : i);
      t[std::size_t(j)] = step(b);
    }
    noise.fill(b, eps);
    q_sample<float>(s, x0, eps, t, xt);
    const Eigen::MatrixXf diff = net.forward(tape, slow.network().input(xt, c, t)) - eps;
    ref.grad.setZero();
    net.backward(tape, (2.0f / float(diff.size())) * diff, ref.grad);
    ref.update(net);

    CHECK(agree(loss, double(diff.squaredNorm() / float(diff.size()))));
    CHECK(agree(fast.network().mlp().parameters(), net.parameters()));
  }
  trainer.finish();
  CHECK(agree(fast.network().mlp().parameters(), ref.avg.shadow()));
}

TEST_CASE("train() runs the trainer's steps and keeps the averaged weights",
          "[diffusion][denoiser][training]") {
  std::mt19937_64 init(71);
  const denoiser<float> start({4, 0, 1, 6, {16}, nn::activation::silu}, init);
  const denoiser_dataset<float> data{normal(4, 30, init), normal(1, 30, init)};
  const noise_schedule s = noise_schedule::linear(12);
  const train_options o = small_options();
  denoiser<float> by_train = start, by_steps = start;
  std::mt19937_64 a(72), b(72);
  const train_report r = train(by_train, s, data, o, a);
  denoiser_trainer<float> trainer(by_steps, s, data, o);
  std::vector<double> losses;
  for (std::size_t k = 0; k < o.steps; ++k) losses.push_back(trainer.step(b));
  trainer.finish();
  CHECK(r.losses == losses);
  CHECK(by_train.network().mlp().parameters() == by_steps.network().mlp().parameters());
  CHECK(a() == b());  // the engine was used the same way
}

TEST_CASE("a regressor trainer step is the step built from the public pieces",
          "[diffusion][regressor][training]") {
  ltldiff::ltlf::formula_store store;
  const ltldiff::ltlf::formula f = ltldiff::ltlf::parse(store, toy::formula_text);
  satisfaction<float> sat{store, f, toy::predicates(), toy::layout()};
  const noise_schedule s = noise_schedule::squared_cosine(40);
  std::mt19937_64 init(81);
  const Eigen::MatrixXf demos = toy::demonstrations(60, init);
  const regressor<float> start(regressor_config{32, 16, 16, {32, 48}, nn::activation::mish, true},
                               init);
  const Eigen::MatrixXf z = normal(16, 1, init);
  const train_options o = small_options();
  const regressor_loss_weights w{0.05, 0.2};

  regressor<float> fast = start;
  regressor_data<float> fast_data(demos, z, sat, s);
  regressor_trainer<float> trainer(fast, fast_data, o, w);
  std::mt19937_64 a(82);

  regressor<float> slow = start;
  nn::mlp<float>& net = slow.network().mlp();
  regressor_data<float> slow_data(demos, z, sat, s);
  reference_optimiser ref(net, o);
  std::mt19937_64 b(82);
  regressor_data<float>::batch batch;
  nn::mlp_tape<float> tape;
  Eigen::MatrixXf d;
  for (std::size_t k = 0; k < o.steps; ++k) {
    INFO("step " << k << ", seeds 81 and 82");
    const double loss = trainer.step(a);
    slow_data.draw(b, 24, batch);
    const Eigen::MatrixXf& out =
        net.forward(tape, slow.network().input(batch.noisy, slow_data.embedding(), batch.t));
    const float l = regressor_loss<float>(out, batch.target, batch.satisfied, d, w);
    ref.grad.setZero();
    net.backward(tape, d, ref.grad);
    ref.update(net);
    CHECK(agree(loss, double(l)));
    CHECK(agree(fast.network().mlp().parameters(), net.parameters()));
  }
  trainer.finish();
  CHECK(agree(fast.network().mlp().parameters(), ref.avg.shadow()));
}

TEST_CASE("regressor training rejects data of the wrong shape",
          "[diffusion][regressor][training]") {
  ltldiff::ltlf::formula_store store;
  satisfaction<float> sat{store, ltldiff::ltlf::parse(store, toy::formula_text), toy::predicates(),
                          toy::layout()};
  const noise_schedule s = noise_schedule::linear(10);
  std::mt19937_64 rng(91);
  regressor<float> r(regressor_config{33, 16, 8, {8}, nn::activation::relu, false}, rng);
  regressor_data<float> rows(Eigen::MatrixXf::Zero(32, 3), Eigen::MatrixXf::Zero(16, 1), sat, s);
  CHECK_THROWS_WITH(regressor_trainer<float>(r, rows, train_options{}),
                    "regressor training: trajectory rows: expected 33, got 32");
  regressor<float> g(regressor_config{32, 16, 8, {8}, nn::activation::relu, false}, rng);
  regressor_data<float> z(Eigen::MatrixXf::Zero(32, 3), Eigen::MatrixXf::Zero(8, 1), sat, s);
  CHECK_THROWS_WITH(
      regressor_trainer<float>(g, z, train_options{}),
      "regressor training: embedding (one column, or one per sample): expected 16×1, got 8×1");
}

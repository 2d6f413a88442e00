#include "ltldiff/diffusion/regressor.hpp"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/parse.hpp"

using namespace ltldiff::diffusion;
using namespace ltldiff::trajectory;
using matrix_d = Eigen::MatrixXd;

namespace {

// The loss written term by term for one sample, the way the paper states it.
double reference_loss(const Eigen::VectorXd& out, const Eigen::VectorXd& target, double s) {
  const Eigen::Index n = target.size();
  const Eigen::VectorXd g = out.head(n);
  double l = (g - target).squaredNorm() + 0.01 * std::pow(std::max(0.0, g.norm() - 1), 2);
  if (out.size() == n + 1) {
    const double p = 1 / (1 + std::exp(-out[n]));
    l += 0.1 * -(s * std::log(p) + (1 - s) * std::log(1 - p));
  }
  return l;
}

}  // namespace

TEST_CASE("the regressor loss is the paper's and its gradient is exact", "[diffusion][regressor]") {
  std::mt19937_64 rng(31);
  std::normal_distribution<double> d(0.0, 1.0);
  const bool logit = GENERATE(true, false);
  const Eigen::Index n = 5, B = 4;
  matrix_d out(n + (logit ? 1 : 0), B), target(n, B);
  for (Eigen::Index i = 0; i < out.size(); ++i) out.data()[i] = d(rng);
  for (Eigen::Index i = 0; i < target.size(); ++i) target.data()[i] = 0.3 * d(rng);
  out.col(0) *= 0.1;  // one sample inside the unit ball: the norm penalty is off
  const std::vector<double> sat{1, 0, 1, 0};
  matrix_d grad;
  const double loss = regressor_loss<double>(out, target, sat, grad);
  double expected = 0;
  for (Eigen::Index j = 0; j < B; ++j)
    expected += reference_loss(out.col(j), target.col(j), sat[std::size_t(j)]);
  CHECK(loss == Approx(expected / B));
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    matrix_d up = out, down = out, scratch;
    up.data()[i] += 1e-6, down.data()[i] -= 1e-6;
    const double fd = (regressor_loss<double>(up, target, sat, scratch) -
                       regressor_loss<double>(down, target, sat, scratch)) /
                      2e-6;
    CHECK(grad.data()[i] == Approx(fd).margin(1e-7));
  }
}

TEST_CASE("the regressor loss stays finite for extreme logits", "[diffusion][regressor]") {
  matrix_d out = matrix_d::Zero(3, 2), target = matrix_d::Zero(2, 2), grad;
  out(2, 0) = 800, out(2, 1) = -800;
  const std::vector<double> sat{0, 1};
  const double loss = regressor_loss<double>(out, target, sat, grad);
  CHECK(loss == Approx(0.1 * 800));  // each wrong by 800 nats, mean over 2, weight 0.1
  CHECK(grad.allFinite());
  CHECK_THROWS_WITH(
      regressor_loss<double>(matrix_d::Zero(4, 2), target, sat, grad),
      "regressor loss: output (the target's shape, or one row more): expected 2×2, got 4×2");
  CHECK_THROWS_WITH(regressor_loss<double>(matrix_d::Zero(3, 0), matrix_d::Zero(2, 0), {}, grad),
                    "regressor loss: empty batch");
}

TEST_CASE("regressor training data carries normalised targets and exact labels",
          "[diffusion][regressor]") {
  const joint_layout l{1, 4, 1, false};
  ltldiff::ltlf::formula_store s;
  satisfaction<float> sat(s, ltldiff::ltlf::parse(s, "F high"),
                          {ball<float>("high", l, 0, {2.0f}, 1.0f)}, l);
  const noise_schedule sched = noise_schedule::squared_cosine(50);
  Eigen::MatrixXf clean = Eigen::MatrixXf::Constant(4, 3, 2.0f);
  regressor_data<float> data(clean, Eigen::MatrixXf::Zero(8, 1), sat, sched);
  std::mt19937_64 a(4), b(4);
  regressor_data<float>::batch x, y;
  data.draw(a, 64, x);
  data.draw(b, 64, y);
  CHECK(x.noisy == y.noisy);  // seeded
  int labelled = 0;
  for (Eigen::Index j = 0; j < 64; ++j) {
    CHECK((x.target.col(j).norm() == Approx(1.0f).epsilon(1e-4) || x.target.col(j).norm() == 0));
    std::span<const float> col(x.noisy.col(j).data(), 4);
    CHECK((x.satisfied[std::size_t(j)] == 1.0f) == sat.satisfied(col));
    labelled += x.satisfied[std::size_t(j)] == 1.0f;
  }
  CHECK(labelled > 5);
  CHECK(labelled < 64);
  CHECK_THROWS_WITH(data.draw(a, 0, x), "regressor data: a batch needs at least one sample");
}

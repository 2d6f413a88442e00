#include "ltldiff/nn/mlp.hpp"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

using namespace ltldiff::nn;
using matrix = Eigen::MatrixXd;
using vector = Eigen::VectorXd;

namespace {

// Loss L = Σ w ⊙ y for fixed random weights w, so ∂L/∂y = w.
double loss(const mlp<double>& net, const matrix& x, const matrix* c, const matrix& w) {
  const matrix y = c != nullptr ? net.forward(x, *c) : net.forward(x);
  return (y.array() * w.array()).sum();
}

// Central difference of L in every entry of `v` (a parameter vector, input or conditioning).
template <class Touch>
vector finite_difference(Eigen::Index n, Touch&& touch, double h) {
  vector g(n);
  for (Eigen::Index i = 0; i < n; ++i) g[i] = (touch(i, h) - touch(i, -h)) / (2 * h);
  return g;
}

mlp<double> random_net(mlp_config cfg, unsigned seed) {
  std::mt19937_64 rng(seed);
  mlp<double> net(std::move(cfg), rng);
  // Non-zero biases and FiLM maps, so their gradients are exercised away from the identity.
  std::normal_distribution<double> d(0.0, 0.3);
  for (std::size_t l = 0; l < net.layers(); ++l) {
    for (Eigen::Index i = 0; i < net.bias(l).size(); ++i) net.bias(l)[i] = d(rng);
    if (net.film(l)) {
      for (Eigen::Index i = 0; i < net.film_weight(l).size(); ++i)
        net.film_weight(l).data()[i] = d(rng);
      for (Eigen::Index i = 0; i < net.film_bias(l).size(); ++i) net.film_bias(l)[i] = d(rng);
    }
  }
  return net;
}

}  // namespace

TEST_CASE("mlp backward agrees with finite differences for every layer and activation",
          "[nn][mlp]") {
  const activation act = GENERATE(activation::relu, activation::silu, activation::mish,
                                  activation::tanh, activation::identity);
  const std::size_t film = GENERATE(0, 3);
  INFO("activation " << to_string(act) << ", film_dim " << film << ", seed 7");
  mlp<double> net = random_net({{4, 6, 5, 3}, act, film}, 7);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> d;
  auto rand = [&](Eigen::Index r, Eigen::Index c) {
    matrix m(r, c);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = d(rng);
    return m;
  };
  matrix x = rand(4, 5), w = rand(3, 5);
  matrix c = film > 0 ? rand(static_cast<Eigen::Index>(film), 5) : matrix();
  const matrix* cp = film > 0 ? &c : nullptr;

  mlp_tape<double> tape;
  if (film > 0)
    (void)net.forward(tape, x, c);
  else
    (void)net.forward(tape, x);
  vector grad;
  matrix dx, dc;
  net.backward(tape, w, grad, &dx, film > 0 ? &dc : nullptr);

  const double h = 1e-6;
  const vector fd_params = finite_difference(
      net.parameters().size(),
      [&](Eigen::Index i, double e) {
        const double keep = net.parameters()[i];
        net.parameters()[i] = keep + e;
        const double l = loss(net, x, cp, w);
        net.parameters()[i] = keep;
        return l;
      },
      h);
  CHECK((grad - fd_params).cwiseAbs().maxCoeff() < 1e-6 * (1 + fd_params.cwiseAbs().maxCoeff()));

  const vector fd_x = finite_difference(
      x.size(),
      [&](Eigen::Index i, double e) {
        matrix xp = x;
        xp.data()[i] += e;
        return loss(net, xp, cp, w);
      },
      h);
  CHECK((dx.reshaped() - fd_x).cwiseAbs().maxCoeff() < 1e-6);

  if (film > 0) {
    const vector fd_c = finite_difference(
        c.size(),
        [&](Eigen::Index i, double e) {
          matrix cq = c;
          cq.data()[i] += e;
          return loss(net, x, &cq, w);
        },
        h);
    CHECK((dc.reshaped() - fd_c).cwiseAbs().maxCoeff() < 1e-6);
  }
}

TEST_CASE("backward accumulates into the gradient it is given", "[nn][mlp]") {
  const mlp<double> net = random_net({{3, 4, 2}, activation::tanh, 0}, 1);
  const matrix x = matrix::Random(3, 2), dy = matrix::Random(2, 2);
  mlp_tape<double> tape;
  (void)net.forward(tape, x);
  vector once, twice;
  net.backward(tape, dy, once);
  net.backward(tape, dy, twice);
  net.backward(tape, dy, twice);
  CHECK((twice - 2 * once).norm() < 1e-12);
}

TEST_CASE("a batch is the same as its columns run one at a time", "[nn][mlp]") {
  const mlp<float> net = [] {
    std::mt19937 rng(3);
    return mlp<float>({{5, 16, 16, 4}, activation::mish, 2}, rng);
  }();
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(5, 7), c = Eigen::MatrixXf::Random(2, 7);
  const Eigen::MatrixXf y = net.forward(x, c);
  for (Eigen::Index j = 0; j < 7; ++j)
    CHECK((net.forward(x.col(j), c.col(j)) - y.col(j)).cwiseAbs().maxCoeff() < 1e-5f);
}

TEST_CASE("a first layer computed from column blocks gives the full forward", "[nn][mlp]") {
  // The factored path samplers use: W_0 x = W_0[:, :k] x_head + W_0[:, k:] x_tail.
  std::mt19937 rng(4);
  const mlp<float> net({{6, 8, 3}, activation::silu, 0}, rng);
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(6, 3);
  mlp_workspace<float> ws;
  Eigen::MatrixXf& a = net.first_preactivation(ws, 3);
  a.noalias() = net.weight(0).leftCols(2) * x.topRows(2);
  a.noalias() += net.weight(0).rightCols(4) * x.bottomRows(4);
  a.colwise() += net.bias(0);
  const Eigen::MatrixXf y = net.forward_preactivated(ws);
  CHECK((y - net.forward(x)).cwiseAbs().maxCoeff() < 1e-5f);
}

TEST_CASE("initialisation is seeded, He or Xavier scaled, with zero biases", "[nn][mlp]") {
  std::mt19937_64 a(11), b(11);
  const mlp<double> n1({{400, 300, 10}, activation::relu, 0}, a);
  const mlp<double> n2({{400, 300, 10}, activation::relu, 0}, b);
  CHECK(n1.parameters() == n2.parameters());
  const auto w = n1.weight(0);
  const double sd = std::sqrt(w.array().square().mean());
  CHECK(sd == Approx(std::sqrt(2.0 / 400)).epsilon(0.02));
  CHECK(n1.bias(0).isZero());
  std::mt19937_64 c(11);
  const mlp<double> x({{400, 300, 10}, activation::tanh, 0}, c, init_scheme::automatic, 0.5);
  const double bound = std::sqrt(6.0 / 700);
  CHECK(x.weight(0).cwiseAbs().maxCoeff() <= bound);
  CHECK(x.weight(0).cwiseAbs().maxCoeff() > 0.99 * bound);
  CHECK(x.weight(1).cwiseAbs().maxCoeff() <= 0.5 * std::sqrt(6.0 / 310));
}

TEST_CASE("parameter blocks are 64-byte aligned in the flat vector", "[nn][mlp]") {
  std::mt19937 rng(1);
  const mlp<float> net({{7, 5, 3, 2}, activation::relu, 3}, rng);
  for (std::size_t l = 0; l < net.layers(); ++l) {
    CHECK((net.weight(l).data() - net.parameters().data()) % 16 == 0);
    CHECK((net.bias(l).data() - net.parameters().data()) % 16 == 0);
  }
  CHECK(net.film(0));
  CHECK(net.film(1));
  CHECK_FALSE(net.film(2));
  CHECK(net.film_weight(2).size() == 0);  // the output layer has no FiLM map
  CHECK(net.film_bias(2).size() == 0);
}

TEST_CASE("wrong shapes are rejected with the sizes named", "[nn][mlp]") {
  std::mt19937 rng(1);
  const mlp<float> net({{4, 8, 2}, activation::relu, 0}, rng);
  CHECK_THROWS_WITH(net.forward(Eigen::MatrixXf::Zero(3, 2)), "mlp: input rows: expected 4, got 3");
  CHECK_THROWS_WITH(net.forward(Eigen::MatrixXf::Zero(4, 0)), "mlp: empty batch");
  CHECK_THROWS_WITH(net.forward(Eigen::MatrixXf::Zero(4, 1), Eigen::MatrixXf::Zero(1, 1)),
                    "mlp: conditioning given to a network without FiLM");
  const mlp<float> film({{4, 8, 2}, activation::relu, 3}, rng);
  CHECK_THROWS_WITH(film.forward(Eigen::MatrixXf::Zero(4, 1)),
                    "mlp: the network has FiLM; pass its conditioning (3 rows)");
  CHECK_THROWS_WITH(film.forward(Eigen::MatrixXf::Zero(4, 2), Eigen::MatrixXf::Zero(3, 1)),
                    "mlp: conditioning (film_dim × batch): expected 3×2, got 3×1");
  CHECK_THROWS_WITH(mlp<float>(mlp_config{{4}, activation::relu, 0}),
                    "mlp: needs at least input and output widths");
  CHECK_THROWS_WITH(mlp<float>(mlp_config{{4, 0, 2}, activation::relu, 0}), "mlp: width 1 is 0");
  mlp_tape<float> tape;
  (void)net.forward(tape, Eigen::MatrixXf::Zero(4, 2));
  Eigen::VectorXf g;
  CHECK_THROWS_WITH(net.backward(tape, Eigen::MatrixXf::Zero(2, 3), g),
                    "mlp backward: output gradient: expected 2×2, got 2×3");
}

TEST_CASE("misused workspaces, tapes and layer indices are errors, not undefined behaviour",
          "[nn][mlp]") {
  std::mt19937 rng(1);
  const mlp<float> net({{4, 8, 2}, activation::relu, 0}, rng);
  const mlp<float> other({{3, 5, 2}, activation::relu, 0}, rng);
  mlp_workspace<float> ws;
  CHECK_THROWS_WITH(net.forward_preactivated(ws),
                    "mlp: the workspace holds no first-layer pre-activation of this network "
                    "(call first_preactivation first)");
  (void)other.first_preactivation(ws, 2);
  CHECK_THROWS_WITH(net.forward_preactivated(ws), Catch::Contains("holds no first-layer"));
  mlp_tape<float> tape;
  (void)other.forward(tape, Eigen::MatrixXf::Zero(3, 2));
  Eigen::VectorXf g;
  CHECK_THROWS_WITH(net.backward(tape, Eigen::MatrixXf::Zero(2, 2), g),
                    "mlp backward: the tape was not recorded by this network");
  CHECK_THROWS_WITH(net.weight(2), "mlp: layer 2 of 2");
  CHECK_THROWS_WITH(mlp<float>(mlp_config{{1u << 21, 1u << 20, 2}, activation::relu, 0}),
                    "mlp: more than 2^40 parameters");
}

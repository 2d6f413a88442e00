#include "ltldiff/diffusion/network.hpp"

#include <random>

#include <catch2/catch.hpp>

using namespace ltldiff::diffusion;
using matrix = Eigen::MatrixXf;

TEST_CASE("the factored sampling path equals the plain forward pass", "[diffusion][network]") {
  std::mt19937 rng(5);
  const conditioned_network<float> net({6, 3, 8, 6, {32, 32}, ltldiff::nn::activation::mish}, rng);
  const matrix x = matrix::Random(6, 4);
  const std::vector<std::size_t> steps{90, 45, 0};
  SECTION("one conditioning column for the whole batch") {
    const matrix c = matrix::Random(3, 1);
    conditioned_network<float>::workspace ws;
    net.prepare(ws, c, steps);
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const std::vector<std::size_t> t(4, steps[k]);
      CHECK((net.forward_prepared(ws, x, k) - net.forward(x, c, t)).cwiseAbs().maxCoeff() < 1e-5f);
    }
  }
  SECTION("one conditioning column per sample") {
    const matrix c = matrix::Random(3, 4);
    conditioned_network<float>::workspace ws;
    net.prepare(ws, c, steps);
    const std::vector<std::size_t> t(4, steps[1]);
    CHECK((net.forward_prepared(ws, x, 1) - net.forward(x, c, t)).cwiseAbs().maxCoeff() < 1e-5f);
    CHECK_THROWS_WITH(net.forward_prepared(ws, matrix::Zero(6, 2), 1),
                      "conditioned network: samples (as prepared): expected 4, got 2");
    CHECK_THROWS_WITH(net.forward_prepared(ws, x, 3), "conditioned network: step 3 of 3 prepared");
    std::mt19937 r2(6);
    const conditioned_network<float> other({6, 3, 8, 6, {16}, ltldiff::nn::activation::mish}, r2);
    CHECK_THROWS_WITH(other.forward_prepared(ws, x, 0),
                      "conditioned network: the workspace was not prepared by this network");
    CHECK_THROWS_WITH(
        net.prepare(ws, matrix::Zero(3, 0), steps),
        "conditioned network: conditioning (at least one column): expected 3×1, got 3×0");
  }
}

TEST_CASE("the network input is x, then c, then the step's embedding", "[diffusion][network]") {
  std::mt19937 rng(5);
  const conditioned_network<float> net({2, 1, 4, 2, {8}, ltldiff::nn::activation::relu}, rng);
  matrix x(2, 2), c(1, 1);
  x << 1, 2, 3, 4;
  c << 9;
  const std::vector<std::size_t> t{0, 5};
  const matrix in = net.input(x, c, t);
  REQUIRE(in.rows() == 7);
  CHECK(in.col(1).head(3) == Eigen::Vector3f(2, 4, 9));
  CHECK(in.col(0).tail(4) == Eigen::Vector4f(0, 0, 1, 1));  // e(0) = [sin 0, sin 0, cos 0, cos 0]
  CHECK_THROWS_WITH(
      net.input(x, matrix::Zero(2, 1), t),
      "conditioned network: conditioning (one column, or one per sample): expected 1×1, got 2×1");
  CHECK_THROWS_WITH(net.input(x, c, std::vector<std::size_t>{1}),
                    "conditioned network: steps (one per sample): expected 2, got 1");
  CHECK_THROWS_WITH(net.input(matrix::Zero(3, 2), c, t),
                    "conditioned network: input rows: expected 2, got 3");
}

#include "ltldiff/nn/activation.hpp"

#include <cmath>

#include <catch2/catch.hpp>

using namespace ltldiff::nn;

namespace {

// Reference definitions, written the textbook way.
double reference(activation f, double x) {
  switch (f) {
    case activation::identity:
      return x;
    case activation::relu:
      return x > 0 ? x : 0;
    case activation::silu:
      return x / (1 + std::exp(-x));
    case activation::mish:
      return x * std::tanh(std::log1p(std::exp(x)));
    case activation::tanh:
      return std::tanh(x);
  }
  return 0;
}

const Eigen::ArrayXd points = Eigen::ArrayXd::LinSpaced(81, -12.0, 12.0);

}  // namespace

TEST_CASE("activations agree with their textbook definitions", "[nn][activation]") {
  const activation f = GENERATE(activation::identity, activation::relu, activation::silu,
                                activation::mish, activation::tanh);
  Eigen::ArrayXd y = points;
  apply_activation(f, y);
  for (Eigen::Index i = 0; i < points.size(); ++i)
    CHECK(y[i] == Approx(reference(f, points[i])).margin(1e-12));
}

TEST_CASE("activation derivatives agree with central differences", "[nn][activation]") {
  const activation f = GENERATE(activation::identity, activation::silu, activation::mish,
                                activation::tanh, activation::relu);
  Eigen::ArrayXd d = Eigen::ArrayXd::Ones(points.size());
  activation_backward(f, points + 0.0123, d);  // off the relu kink
  for (Eigen::Index i = 0; i < points.size(); ++i) {
    const double x = points[i] + 0.0123, h = 1e-6;
    const double fd = (reference(f, x + h) - reference(f, x - h)) / (2 * h);
    CHECK(d[i] == Approx(fd).margin(1e-6));
  }
}

TEST_CASE("mish and silu stay finite and exact far out in float", "[nn][activation]") {
  Eigen::ArrayXf x(4);
  x << -200.0f, -30.0f, 30.0f, 200.0f;
  Eigen::ArrayXf m = x, s = x;
  apply_activation(activation::mish, m);
  apply_activation(activation::silu, s);
  CHECK(m.allFinite());
  CHECK(s.allFinite());
  CHECK(m[3] == 200.0f);
  CHECK(s[3] == 200.0f);
  CHECK(std::abs(m[0]) < 1e-30f);
  CHECK(std::abs(s[1]) < 1e-10f);
}

TEST_CASE("activation names round-trip and unknown names are rejected", "[nn][activation]") {
  for (activation a : {activation::identity, activation::relu, activation::silu, activation::mish,
                       activation::tanh})
    CHECK(parse_activation(to_string(a)) == a);
  CHECK_THROWS_WITH(parse_activation("gelu"),
                    "unknown activation 'gelu' (expected identity, relu, silu, mish or tanh)");
}

TEST_CASE("activations give the same values on blocks as on whole arrays", "[nn][activation]") {
  const activation f = GENERATE(activation::silu, activation::mish, activation::tanh);
  Eigen::MatrixXf whole = Eigen::MatrixXf::Zero(70, 3);  // 210 entries: chunks and a remainder
  for (Eigen::Index i = 0; i < whole.size(); ++i) whole.data()[i] = -9.0f + 0.09f * float(i);
  Eigen::MatrixXf blocky = Eigen::MatrixXf::Zero(72, 3);
  blocky.middleRows(1, 70) = whole;
  apply_activation(f, whole);
  auto block = blocky.middleRows(1, 70);
  apply_activation(f, block);
  CHECK((blocky.middleRows(1, 70) - whole).cwiseAbs().maxCoeff() < 1e-6f);
  CHECK(blocky.row(0).isZero());
}

#include "ltldiff/nn/time_embedding.hpp"

#include <cmath>

#include <catch2/catch.hpp>

using namespace ltldiff::nn;

TEST_CASE("the time embedding is sin then cos at geometric frequencies", "[nn][time]") {
  const Eigen::VectorXd e = sinusoidal_embedding<double>(7.0, 8);
  for (int k = 0; k < 4; ++k) {
    const double w = std::pow(10000.0, -k / 4.0);
    CHECK(e[k] == Approx(std::sin(7.0 * w)));
    CHECK(e[4 + k] == Approx(std::cos(7.0 * w)));
  }
  CHECK(sinusoidal_embedding<float>(0.0, 4) == Eigen::Vector4f(0, 0, 1, 1));
}

TEST_CASE("the time embedding writes into blocks and rejects odd sizes", "[nn][time]") {
  Eigen::MatrixXf m = Eigen::MatrixXf::Zero(6, 2);
  write_sinusoidal_embedding(3.0, m.col(1).head(4));
  CHECK(m.col(1).head(4) == sinusoidal_embedding<float>(3.0, 4));
  CHECK(m.col(0).isZero());
  CHECK_THROWS_WITH(sinusoidal_embedding<float>(1.0, 5),
                    "time embedding: dimension 5 is not even and positive");
}

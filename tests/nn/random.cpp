#include "ltldiff/nn/random.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

using namespace ltldiff::nn;

TEST_CASE("bulk normal noise has the moments and quantiles of N(0, 1)", "[nn][random]") {
  std::mt19937_64 rng(2024);
  normal_generator<float> gen;
  Eigen::VectorXf z(200001);  // odd: the last pair is cut
  gen.fill(rng, z);
  const double mean = z.cast<double>().mean();
  const double var = (z.cast<double>().array() - mean).square().mean();
  const double kurt = (z.cast<double>().array() - mean).pow(4).mean() / (var * var);
  INFO("seed 2024");
  CHECK(std::abs(mean) < 0.01);
  CHECK(var == Approx(1.0).epsilon(0.01));
  CHECK(kurt == Approx(3.0).epsilon(0.03));
  // Kolmogorov–Smirnov distance to Φ; the 0.1% critical value at n = 2·10^5 is about 0.0044.
  std::vector<float> s(z.data(), z.data() + z.size());
  std::sort(s.begin(), s.end());
  double ks = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double phi = 0.5 * std::erfc(-s[i] / std::sqrt(2.0));
    ks = std::max({ks, std::abs(phi - double(i) / double(s.size())),
                   std::abs(phi - double(i + 1) / double(s.size()))});
  }
  CHECK(ks < 0.0044);
}

TEST_CASE("bulk normal noise depends on the engine alone, bit for bit", "[nn][random]") {
  std::mt19937 a(5), b(5);
  normal_generator<double> g1, g2;
  Eigen::MatrixXd x(3, 5), y(3, 5);
  g1.fill(a, x);
  Eigen::VectorXd warm(7);
  g2.fill(b, warm);  // a different size first: the buffers must not leak into the values
  std::mt19937 c(5);
  g2.fill(c, y);
  CHECK(x == y);
  Eigen::MatrixXd big(8, 8);
  g1.fill(a, big.block(2, 2, 3, 5));  // a non-contiguous block is written in place
  CHECK(big.block(2, 2, 3, 5).allFinite());
}

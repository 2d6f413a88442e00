// The weight kernel (nn/detail/gemm.hpp): y = W x + b against a double-precision reference over
// shapes that cross every block and chunk boundary, strided operands, untouched padding, and
// the same numbers for a sample wherever it sits in a batch. Compiled twice, like bf16.cpp:
// into nn_tests with the project's flags (Eigen's product on a portable build) and into
// nn_native_tests with -march=native (this machine's AVX-512 or AVX2 kernel).
#include "ltldiff/nn/detail/gemm.hpp"
#include "ltldiff/nn/mlp.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <catch2/catch.hpp>

using ltldiff::nn::detail::weight_kernel;
using ltldiff::nn::detail::weight_product;

namespace {

Eigen::MatrixXf normal(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  std::normal_distribution<float> d(0.0f, 1.0f);
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index k = 0; k < m.size(); ++k) m.data()[k] = d(rng);
  return m;
}

}  // namespace

TEST_CASE("the weight product agrees with a double-precision reference in every shape",
          "[nn][gemm]") {
  INFO("kernel " << weight_kernel());
  std::mt19937 rng(17);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Rows around the 16- and 32-row blocks, depths around the 256-column chunk, batches around
  // the 6- and 8-column blocks and below the kernel's smallest batch.
  for (const int rows : {1, 15, 16, 17, 31, 32, 33, 100, 257})
    for (const int cols : {0, 1, 7, 256, 257, 600})
      for (const int batch : {1, 2, 3, 6, 7, 8, 9, 13, 17}) {
        INFO(rows << " x " << cols << ", batch " << batch);
        // Every operand inside a larger matrix: leading dimensions past the used rows, and a
        // frame of NaN around y that the product must not write.
        // One spare column: a block of a matrix without columns would offset its null pointer.
        const Eigen::MatrixXf wall = normal(rows + 5, cols + 1, rng);
        const Eigen::MatrixXf xall = normal(cols + 3, batch, rng);
        const Eigen::VectorXf b = normal(rows, 1, rng);
        const auto w = wall.middleRows(2, rows);
        const auto x = xall.middleRows(1, cols);
        for (const bool with_bias : {false, true}) {
          Eigen::MatrixXf yall = Eigen::MatrixXf::Constant(rows + 7, batch + 1, nan);
          weight_product(w.data(), wall.outerStride(), rows, cols, x.data(), xall.outerStride(),
                         batch, yall.data() + 3, yall.outerStride(),
                         with_bias ? b.data() : nullptr);
          for (Eigen::Index j = 0; j < yall.cols(); ++j)
            for (Eigen::Index i = 0; i < yall.rows(); ++i) {
              const bool inside = j < batch && i >= 3 && i < 3 + rows;
              if (!inside) {
                REQUIRE(std::isnan(yall(i, j)));
                continue;
              }
              double ref = with_bias ? double(b(i - 3)) : 0.0, scale = std::abs(ref);
              for (int k = 0; k < cols; ++k) {
                ref += double(w(i - 3, k)) * double(x(k, j));
                scale += std::abs(double(w(i - 3, k)) * double(x(k, j)));
              }
              // Float accumulation: at most cols + 1 roundings of partial sums ≤ scale.
              REQUIRE(std::abs(double(yall(i, j)) - ref) <=
                      double(cols + 2) * std::ldexp(scale, -24) + 1e-30);
            }
        }
      }
}

TEST_CASE("a sample's products are the same wherever it sits in a batch", "[nn][gemm]") {
  // The kernel sums each entry in one fixed order, so from its smallest batch up a column's
  // numbers depend on that column alone — not on the batch size or its place. (Eigen's product,
  // the portable build's, promises no such thing.)
  INFO("kernel " << weight_kernel());
  if (std::string(weight_kernel()) == "eigen") return;
  std::mt19937 rng(19);
  const Eigen::MatrixXf w = normal(300, 520, rng), x = normal(520, 64, rng);
  const Eigen::VectorXf b = normal(300, 1, rng);
  Eigen::MatrixXf all(300, 64);
  weight_product(w.data(), 300, 300, 520, x.data(), 520, 64, all.data(), 300, b.data());
  for (const auto& [first, count] : {std::pair{0, 2}, {5, 3}, {17, 9}, {40, 24}, {62, 2}}) {
    INFO("columns " << first << " … " << first + count - 1);
    Eigen::MatrixXf part(300, count);
    weight_product(w.data(), 300, 300, 520, x.col(first).data(), 520, count, part.data(), 300,
                   b.data());
    REQUIRE(part.cwiseEqual(all.middleCols(first, count)).all());
  }
}

TEST_CASE("an mlp's inference and training passes run their layers on the weight product",
          "[nn][gemm]") {
  // forward(ws, x) is weight_product and the activation, layer by layer, bit for bit; the
  // recording forward(tape, x) multiplies the same way; both agree with the network in double.
  INFO("kernel " << weight_kernel());
  using ltldiff::nn::activation;
  std::mt19937_64 rng(23);
  ltldiff::nn::mlp<double> reference({{70, 300, 40, 9}, activation::mish}, rng);
  for (std::size_t l = 0; l < reference.layers(); ++l) reference.bias(l).setRandom();
  ltldiff::nn::mlp<float> net(reference.config());
  net.parameters() = reference.parameters().cast<float>();
  std::mt19937 xr(29);
  const Eigen::MatrixXf x = normal(70, 37, xr);

  const ltldiff::nn::mlp<float>& fixed = net;
  Eigen::MatrixXf h = x, pre0;
  for (std::size_t l = 0; l < net.layers(); ++l) {
    const auto w = fixed.weight(l);
    Eigen::MatrixXf a(w.rows(), h.cols());
    weight_product(w.data(), w.rows(), w.rows(), w.cols(), h.data(), h.rows(), h.cols(), a.data(),
                   a.rows(), fixed.bias(l).data());
    if (l == 0) pre0 = a;
    if (l + 1 < net.layers()) ltldiff::nn::apply_activation(activation::mish, a);
    h = a;
  }
  ltldiff::nn::mlp_workspace<float> ws;
  const Eigen::MatrixXf y = net.forward(ws, x);
  CHECK(y.cwiseEqual(h).all());

  ltldiff::nn::mlp_tape<float> tape;
  const Eigen::MatrixXf recorded = net.forward(tape, x);
  CHECK(tape.pre[0].cwiseEqual(pre0).all());
  CHECK((recorded - y).cwiseAbs().maxCoeff() <= 1e-6f * y.cwiseAbs().maxCoeff());
  const Eigen::MatrixXd exact = reference.forward(x.cast<double>());
  CHECK((y.cast<double>() - exact).cwiseAbs().maxCoeff() <= 1e-4 * exact.cwiseAbs().maxCoeff());
}

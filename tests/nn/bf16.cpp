// bfloat16 weights (nn/detail/bf16.hpp): rounding, the packed layout, and the product against a
// double-precision reference on the same rounded numbers. Compiled twice: into nn_tests with
// the project's flags, and into nn_native_tests with -march=native, so the kernel this
// machine's flags select (AVX512-BF16, AVX-512 or AVX2 widening) is the one tested.
#include "ltldiff/nn/detail/bf16.hpp"
#include "ltldiff/nn/detail/gemm.hpp"
#include "ltldiff/nn/mlp.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

using ltldiff::nn::detail::bf16_matrix;
using ltldiff::nn::detail::from_bf16;
using ltldiff::nn::detail::to_bf16;

namespace {

float from_bits(std::uint32_t u) {
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

}  // namespace

TEST_CASE("float to bfloat16 rounds to nearest even", "[nn][bf16]") {
  INFO("kernel " << ltldiff::nn::detail::bf16_kernel());
  CHECK(to_bf16(1.0f) == 0x3F80);
  CHECK(to_bf16(-2.0f) == 0xC000);
  CHECK(to_bf16(0.0f) == 0x0000);
  CHECK(to_bf16(-0.0f) == 0x8000);
  // Halfway cases go to the even mantissa; above halfway rounds up.
  CHECK(to_bf16(from_bits(0x3F808000u)) == 0x3F80);
  CHECK(to_bf16(from_bits(0x3F818000u)) == 0x3F82);
  CHECK(to_bf16(from_bits(0x3F808001u)) == 0x3F81);
  CHECK(to_bf16(from_bits(0x3F807FFFu)) == 0x3F80);
  // Infinities stay, the largest floats overflow to infinity, NaN stays NaN.
  CHECK(to_bf16(std::numeric_limits<float>::infinity()) == 0x7F80);
  CHECK(to_bf16(std::numeric_limits<float>::max()) == 0x7F80);
  CHECK(std::isnan(from_bf16(to_bf16(std::numeric_limits<float>::quiet_NaN()))));
  CHECK(std::isnan(from_bf16(to_bf16(from_bits(0x7F800001u)))));  // a NaN that truncates to inf
  // Every bfloat16 round-trips, and the relative error of rounding is at most 2^-8 (half an ulp of
  // a 7-bit fraction).
  for (std::uint32_t h = 0; h < 0x10000u; ++h) {
    const float f = from_bf16(static_cast<std::uint16_t>(h));
    if (!std::isnan(f)) REQUIRE(to_bf16(f) == h);
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(-100.0f, 100.0f);
  for (int i = 0; i < 10000; ++i) {
    const float f = d(rng);
    REQUIRE(std::abs(from_bf16(to_bf16(f)) - f) <= std::ldexp(std::abs(f), -8));
  }
}

TEST_CASE("bf16_matrix stores every weight rounded, in any shape", "[nn][bf16]") {
  std::mt19937 rng(5);
  for (const auto& [rows, cols] : {std::pair{1, 1}, {16, 2}, {17, 3}, {33, 64}, {5, 129}}) {
    const Eigen::MatrixXf w = Eigen::MatrixXf::Random(rows, cols);
    const bf16_matrix m(w);
    REQUIRE(m.rows() == rows);
    REQUIRE(m.cols() == cols);
    for (int j = 0; j < cols; ++j)
      for (int i = 0; i < rows; ++i) REQUIRE(m.coeff(i, j) == from_bf16(to_bf16(w(i, j))));
    // Rows padded to blocks of 16, columns to pairs.
    CHECK(m.bytes() == std::size_t((rows + 15) / 16 * 16) * std::size_t((cols + 1) / 2 * 2) * 2);
  }
}

TEST_CASE("the bfloat16 product agrees with a double-precision reference", "[nn][bf16]") {
  INFO("kernel " << ltldiff::nn::detail::bf16_kernel());
  std::mt19937 rng(11);
  std::normal_distribution<float> d(0.0f, 1.0f);
  for (const auto& [rows, cols] : {std::pair{1, 1}, {16, 2}, {31, 7}, {256, 352}, {128, 257}}) {
    Eigen::MatrixXf w(rows, cols);
    for (Eigen::Index k = 0; k < w.size(); ++k) w.data()[k] = d(rng);
    const bf16_matrix m(w);
    for (const int batch : {1, 2, 3, 4, 5, 9}) {
      INFO(rows << " x " << cols << ", batch " << batch);
      // x as the middle rows of a taller matrix: a leading dimension past cols.
      Eigen::MatrixXf tall(cols + 3, batch);
      for (Eigen::Index k = 0; k < tall.size(); ++k) tall.data()[k] = d(rng);
      const auto x = tall.middleRows(1, cols);
      Eigen::MatrixXf y = Eigen::MatrixXf::Constant(rows, batch, 7.0f);
      m.multiply(x.data(), tall.outerStride(), batch, y.data(), y.outerStride());
      for (int b = 0; b < batch; ++b)
        for (int i = 0; i < rows; ++i) {
          // The reference: the stored weights and the inputs as the kernel reads them, exactly.
          double ref = 0, scale = 0;
          for (int j = 0; j < cols; ++j) {
            const float xi =
                ltldiff::nn::detail::bf16_rounds_input() ? from_bf16(to_bf16(x(j, b))) : x(j, b);
            ref += double(m.coeff(i, j)) * double(xi);
            scale += std::abs(double(m.coeff(i, j)) * double(xi));
          }
          // Float accumulation: within a few units of float rounding of the absolute sum.
          REQUIRE(std::abs(double(y(i, b)) - ref) <=
                  1e-6 * scale * std::sqrt(double(cols)) + 1e-30);
          // Against the unrounded float product: the bfloat16 rounding, 2^-8 per factor.
          const double exact = double(w.row(i).cast<double>() * x.col(b).cast<double>());
          REQUIRE(std::abs(double(y(i, b)) - exact) <= std::ldexp(scale, -6) + 1e-30);
        }
    }
  }
}

TEST_CASE("an mlp with half-width weights computes with its weights rounded to bfloat16",
          "[nn][bf16]") {
  using ltldiff::nn::mlp;
  std::mt19937_64 rng(21);
  mlp<float> net(ltldiff::nn::mlp_config{{40, 64, 33, 5}, ltldiff::nn::activation::mish}, rng);
  for (std::size_t l = 0; l < net.layers(); ++l) net.bias(l).setRandom();
  // The reference: the same network with every weight rounded, run in float.
  mlp<float> rounded = net;
  for (std::size_t l = 0; l < rounded.layers(); ++l) {
    auto w = rounded.weight(l);
    for (Eigen::Index k = 0; k < w.size(); ++k) w.data()[k] = from_bf16(to_bf16(w.data()[k]));
  }
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(40, 12);
  const Eigen::MatrixXf full = net.forward(x);
  const Eigen::MatrixXf single = net.forward(x.leftCols(1));  // a product of another shape
  CHECK_FALSE(net.half_weights());
  net.set_half_weights(true);
  REQUIRE(net.half_weights());
  CHECK(net.half_weight(1).rows() == 33);
  for (const Eigen::Index batch : {1, 3, 8}) {
    INFO("batch " << batch);
    const Eigen::MatrixXf y = net.forward(x.leftCols(batch));
    const Eigen::MatrixXf ref = rounded.forward(x.leftCols(batch));
    // The kernel may also round the layer inputs (vdpbf16ps): allow that rounding, 2^-8 each.
    const float tolerance = ltldiff::nn::detail::bf16_rounds_input()
                                ? 0.02f * ref.cwiseAbs().maxCoeff() + 1e-3f
                                : 1e-4f;
    CHECK((y - ref).cwiseAbs().maxCoeff() <= tolerance);
    CHECK((y - full.leftCols(batch)).cwiseAbs().maxCoeff() > 0);  // it did use the copy
  }
  // Past half_batch_max the float weights serve, bit for bit.
  CHECK(net.forward(x).cwiseEqual(full).all());
  // Any mutable access may change the weights, so it drops the copy; off drops it too.
  (void)net.weight(0);
  CHECK_FALSE(net.half_weights());
  CHECK(net.forward(x.leftCols(1)).cwiseEqual(single).all());
  net.set_half_weights(true);
  net.set_half_weights(false);
  CHECK_FALSE(net.half_weights());
  // A first layer copied in part: only products over exactly those columns use it.
  net.set_half_weights(true, 16);
  CHECK(net.half_weight(0).cols() == 16);
  const mlp<float>& view = net;  // const access keeps the copy
  const Eigen::MatrixXf xs = x.topRows(16).leftCols(2);
  Eigen::MatrixXf a(64, 2);
  view.first_columns_product(xs, a);
  const Eigen::MatrixXf float_product = view.weight(0).leftCols(16) * xs;
  const Eigen::MatrixXf rounded_product = rounded.weight(0).leftCols(16) * xs;
  CHECK((a - rounded_product).cwiseAbs().maxCoeff() <=
        0.02f * rounded_product.cwiseAbs().maxCoeff());
  CHECK_FALSE(a.cwiseEqual(float_product).all());
  view.first_columns_product(x.topRows(20).leftCols(2), a);  // other columns: the float weights
  Eigen::MatrixXf by_kernel(64, 2);
  const Eigen::MatrixXf x20 = x.topRows(20).leftCols(2);
  ltldiff::nn::detail::weight_product(view.weight(0).data(), 64, 64, 20, x20.data(), 20, 2,
                                      by_kernel.data(), 64, nullptr);
  CHECK(a.cwiseEqual(by_kernel).all());
  // A product into a buffer of the wrong shape is refused, not written past its end.
  Eigen::MatrixXf small(64, 1);
  CHECK_THROWS_WITH(view.first_columns_product(xs, small),
                    "mlp: layer 0 output buffer: expected 64×2, got 64×1");
  CHECK_THROWS_AS(view.first_columns_product(Eigen::MatrixXf::Zero(41, 2), a),
                  ltldiff::dimension_error);
  // Double networks have no bfloat16 path.
  mlp<double> twin(ltldiff::nn::mlp_config{{3, 4, 2}, ltldiff::nn::activation::mish}, rng);
  CHECK_THROWS_WITH(twin.set_half_weights(true), "mlp: bfloat16 weights are for float networks");
}

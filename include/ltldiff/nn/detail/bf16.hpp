// ltldiff/nn/detail/bf16.hpp — bfloat16 weight matrices for memory-bound products: at batch 1 a
// layer's cost is reading its weights, and half-width weights halve it. Accumulation is in float.
// The kernel is chosen at compile time from the flags the user builds with: AVX512-BF16
// (vdpbf16ps, which also rounds the input vector to bfloat16), an AVX-512 or AVX2 widening
// kernel (input kept in float), or plain loops.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include <Eigen/Core>

#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif

namespace ltldiff::nn::detail {

// float → bfloat16, rounded to nearest even (NaN stays NaN).
[[nodiscard]] inline std::uint16_t to_bf16(float f) noexcept {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  if ((u & 0x7FFFFFFFu) > 0x7F800000u) return static_cast<std::uint16_t>((u >> 16) | 0x40u);
  u += 0x7FFFu + ((u >> 16) & 1u);
  return static_cast<std::uint16_t>(u >> 16);
}
[[nodiscard]] inline float from_bf16(std::uint16_t h) noexcept {
  const std::uint32_t u = std::uint32_t{h} << 16;
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

// Which kernel this translation unit's flags select ("avx512bf16", "avx512", "avx2", "scalar").
[[nodiscard]] constexpr const char* bf16_kernel() noexcept {
#if defined(__AVX512BF16__) && defined(__AVX512F__)
  return "avx512bf16";
#elif defined(__AVX512F__)
  return "avx512";
#elif defined(__AVX2__) && defined(__FMA__)
  return "avx2";
#else
  return "scalar";
#endif
}
// Does the kernel round the input to bfloat16 too (vdpbf16ps multiplies bfloat16 pairs)?
[[nodiscard]] constexpr bool bf16_rounds_input() noexcept {
#if defined(__AVX512BF16__) && defined(__AVX512F__)
  return true;
#else
  return false;
#endif
}

// A rows × cols float matrix stored as bfloat16 for y = W x. Layout: blocks of 16 rows; within a
// block, for each pair of columns (2p, 2p + 1), 32 values with row r's two entries at 2r and
// 2r + 1 — one 64-byte load per block and column pair, the operand order of vdpbf16ps. Rows are
// padded to a multiple of 16 and columns to an even count, with zeros.
class bf16_matrix {
 public:
  static constexpr Eigen::Index block_rows = 16;

  bf16_matrix() = default;
  template <class Derived>
  explicit bf16_matrix(const Eigen::MatrixBase<Derived>& w)
      : rows_(w.rows()),
        cols_(w.cols()),
        pairs_((w.cols() + 1) / 2),
        blocks_((w.rows() + block_rows - 1) / block_rows),
        data_(static_cast<std::size_t>(blocks_ * pairs_)) {
    for (Eigen::Index j = 0; j < cols_; ++j)
      for (Eigen::Index i = 0; i < rows_; ++i) {
        const auto [k, slot] = locate(i, j);
        data_[k].v[slot] = to_bf16(float(w(i, j)));
      }
  }

  [[nodiscard]] Eigen::Index rows() const noexcept { return rows_; }
  [[nodiscard]] Eigen::Index cols() const noexcept { return cols_; }
  [[nodiscard]] bool empty() const noexcept { return data_.empty(); }
  // The stored weight, widened back to float.
  [[nodiscard]] float coeff(Eigen::Index i, Eigen::Index j) const noexcept {
    const auto [k, slot] = locate(i, j);
    return from_bf16(data_[k].v[slot]);
  }
  // Bytes of weights a product reads.
  [[nodiscard]] std::size_t bytes() const noexcept { return data_.size() * sizeof(line); }

  // y = W x: x is cols × B, y rows × B (both column-major with contiguous columns; y already
  // sized). Columns are taken four at a time, so each weight load serves up to four samples.
  void multiply(const float* x, Eigen::Index ldx, Eigen::Index batch, float* y,
                Eigen::Index ldy) const {
    for (Eigen::Index b = 0; b < batch; b += 4) {
      const float* xb = x + b * ldx;
      float* yb = y + b * ldy;
      switch (std::min<Eigen::Index>(4, batch - b)) {
        case 1:
          columns<1>(xb, ldx, yb, ldy);
          break;
        case 2:
          columns<2>(xb, ldx, yb, ldy);
          break;
        case 3:
          columns<3>(xb, ldx, yb, ldy);
          break;
        default:
          columns<4>(xb, ldx, yb, ldy);
          break;
      }
    }
  }
  template <class X, class Y>
  void multiply(const X& x, Y&& y) const {
    multiply(x.data(), x.outerStride(), x.cols(), y.data(), y.outerStride());
  }

 private:
  // One block's column pair: a cache line, so every load is aligned.
  struct alignas(64) line {
    std::uint16_t v[2 * block_rows] = {};
  };

  // The line and slot of W(i, j).
  [[nodiscard]] std::pair<std::size_t, Eigen::Index> locate(Eigen::Index i,
                                                            Eigen::Index j) const noexcept {
    const Eigen::Index block = i / block_rows, r = i % block_rows, p = j / 2;
    return {static_cast<std::size_t>(block * pairs_ + p), r * 2 + j % 2};
  }

  // One pass over the weights for NB columns of x.
  template <int NB>
  void columns(const float* x, Eigen::Index ldx, float* y, Eigen::Index ldy) const {
    // The input pairs (x[2p], x[2p + 1]), the odd column's partner zero.
    thread_local std::vector<float> pairs;
    pairs.assign(static_cast<std::size_t>(NB * pairs_ * 2), 0.0f);
    for (int b = 0; b < NB; ++b)
      std::copy(x + b * ldx, x + b * ldx + cols_, pairs.begin() + b * pairs_ * 2);
#if defined(__AVX512BF16__) && defined(__AVX512F__)
    // vdpbf16ps multiplies bfloat16 pairs: one 32-bit word per input pair.
    thread_local std::vector<std::uint32_t> words;
    words.resize(static_cast<std::size_t>(NB * pairs_));
    for (std::size_t k = 0; k < words.size(); ++k)
      words[k] = std::uint32_t{to_bf16(pairs[2 * k])} | std::uint32_t{to_bf16(pairs[2 * k + 1])}
                                                            << 16;
    const std::uint32_t* xp = words.data();
#else
    const float* xp = pairs.data();
#endif
    const std::uint16_t* w = data_.data()->v;
    for (Eigen::Index block = 0; block < blocks_; ++block, w += pairs_ * 2 * block_rows) {
      float out[NB][block_rows];
      block_product<NB>(w, xp, out);
      const Eigen::Index n = std::min(block_rows, rows_ - block * block_rows);
      for (int b = 0; b < NB; ++b) std::copy(out[b], out[b] + n, y + b * ldy + block * block_rows);
    }
  }

  // One block of 16 rows for NB inputs (as columns() prepared them). Consecutive column pairs
  // go to U independent accumulators per input, so the multiply-adds do not wait on each
  // other's latency (NB · U chains in flight).
  template <int NB, class Input>
  void block_product(const std::uint16_t* w, const Input* xp, float (&out)[NB][block_rows]) const {
    const Eigen::Index P = pairs_;
#if defined(__AVX512F__)
    constexpr int U = NB == 1 ? 8 : NB == 2 ? 4 : 3;
    __m512 acc[NB][U];
    for (int b = 0; b < NB; ++b)
      for (int c = 0; c < U; ++c) acc[b][c] = _mm512_setzero_ps();
#if defined(__AVX512BF16__)
    const auto pair = [&](Eigen::Index p, int c) {
      const __m512bh wp = (__m512bh)_mm512_load_si512(w + p * 2 * block_rows);
      for (int b = 0; b < NB; ++b)
        acc[b][c] =
            _mm512_dpbf16_ps(acc[b][c], wp, (__m512bh)_mm512_set1_epi32(int(xp[b * P + p])));
    };
#else
    // Widening: a 32-bit lane holds (W(r, 2p), W(r, 2p + 1)); shifting left gives the first as a
    // float, masking the low half the second.
    const __m512i high = _mm512_set1_epi32(int(0xFFFF0000u));
    const auto pair = [&](Eigen::Index p, int c) {
      const __m512i wp = _mm512_load_si512(w + p * 2 * block_rows);
      const __m512 even = _mm512_castsi512_ps(_mm512_slli_epi32(wp, 16));
      const __m512 odd = _mm512_castsi512_ps(_mm512_and_si512(wp, high));
      for (int b = 0; b < NB; ++b) {
        acc[b][c] = _mm512_fmadd_ps(even, _mm512_set1_ps(xp[(b * P + p) * 2]), acc[b][c]);
        acc[b][c] = _mm512_fmadd_ps(odd, _mm512_set1_ps(xp[(b * P + p) * 2 + 1]), acc[b][c]);
      }
    };
#endif
    Eigen::Index p = 0;
    for (; p + U <= P; p += U)
      for (int c = 0; c < U; ++c) pair(p + c, c);
    for (; p < P; ++p) pair(p, 0);
    for (int b = 0; b < NB; ++b) {
      for (int c = 1; c < U; ++c) acc[b][0] = _mm512_add_ps(acc[b][0], acc[b][c]);
      _mm512_storeu_ps(out[b], acc[b][0]);
    }
#elif defined(__AVX2__) && defined(__FMA__)
    // The same widening on two halves of 8 rows.
    constexpr int U = NB == 1 ? 4 : NB == 2 ? 2 : 1;
    const __m256i high = _mm256_set1_epi32(int(0xFFFF0000u));
    __m256 acc[NB][2][U];
    for (int b = 0; b < NB; ++b)
      for (int c = 0; c < U; ++c) acc[b][0][c] = acc[b][1][c] = _mm256_setzero_ps();
    const auto pair = [&](Eigen::Index p, int c) {
      for (int half = 0; half < 2; ++half) {
        const __m256i wp = _mm256_loadu_si256(
            reinterpret_cast<const __m256i*>(w + p * 2 * block_rows + half * block_rows));
        const __m256 even = _mm256_castsi256_ps(_mm256_slli_epi32(wp, 16));
        const __m256 odd = _mm256_castsi256_ps(_mm256_and_si256(wp, high));
        for (int b = 0; b < NB; ++b) {
          __m256& a = acc[b][half][c];
          a = _mm256_fmadd_ps(even, _mm256_set1_ps(xp[(b * P + p) * 2]), a);
          a = _mm256_fmadd_ps(odd, _mm256_set1_ps(xp[(b * P + p) * 2 + 1]), a);
        }
      }
    };
    Eigen::Index p = 0;
    for (; p + U <= P; p += U)
      for (int c = 0; c < U; ++c) pair(p + c, c);
    for (; p < P; ++p) pair(p, 0);
    for (int b = 0; b < NB; ++b)
      for (int half = 0; half < 2; ++half) {
        for (int c = 1; c < U; ++c)
          acc[b][half][0] = _mm256_add_ps(acc[b][half][0], acc[b][half][c]);
        _mm256_storeu_ps(out[b] + 8 * half, acc[b][half][0]);
      }
#else
    for (int b = 0; b < NB; ++b) std::fill(out[b], out[b] + block_rows, 0.0f);
    for (Eigen::Index p = 0; p < P; ++p)
      for (int r = 0; r < block_rows; ++r) {
        const float even = from_bf16(w[(p * block_rows + r) * 2]);
        const float odd = from_bf16(w[(p * block_rows + r) * 2 + 1]);
        for (int b = 0; b < NB; ++b)
          out[b][r] += even * xp[(b * P + p) * 2] + odd * xp[(b * P + p) * 2 + 1];
      }
#endif
  }

  Eigen::Index rows_ = 0, cols_ = 0, pairs_ = 0, blocks_ = 0;
  std::vector<line> data_;
};

}  // namespace ltldiff::nn::detail

// ltldiff/nn/detail/gemm.hpp — y = W x (+ b) for float weights: the layer products of
// inference and of the training forward pass. Eigen's general product packs both operands into
// its own layouts on every call; at the networks' shapes (W up to 512 × 512, batches of 8 to 256)
// that costs about as much as the multiply-adds. This kernel reads W in place — a column-major
// column holds 2·lanes consecutive rows of a block, loaded as two vectors — broadcasts x's
// entries, keeps a block of 2·lanes rows × NR columns of y in registers over a chunk of W's
// columns, and adds the bias as it stores. The instruction set is chosen at compile time from
// the flags the user builds with: AVX-512 or AVX2 with FMA; elsewhere (and for double) Eigen's
// product. Each output entry is one sequential multiply-add chain over k (per chunk), so the
// numbers are the same from run to run.
#pragma once

#include <algorithm>

#include <Eigen/Core>

#if defined(__AVX512F__) || (defined(__AVX2__) && defined(__FMA__))
#include <immintrin.h>
#define LTLDIFF_WEIGHT_KERNEL 1
#endif

namespace ltldiff::nn::detail {

// Which kernel this translation unit's flags select ("avx512", "avx2", "eigen").
[[nodiscard]] constexpr const char* weight_kernel() noexcept {
#if defined(__AVX512F__)
  return "avx512";
#elif defined(LTLDIFF_WEIGHT_KERNEL)
  return "avx2";
#else
  return "eigen";
#endif
}

// A single column is a matrix–vector product, bound by reading W, and Eigen's (several
// independent sums per row) is the faster one.
inline constexpr Eigen::Index weight_kernel_min_batch = 2;

#if defined(LTLDIFF_WEIGHT_KERNEL)
namespace gemm {

#if defined(__clang__)
#define LTLDIFF_UNROLL _Pragma("unroll")
#elif defined(__GNUC__)
#define LTLDIFF_UNROLL _Pragma("GCC unroll 16")
#else
#define LTLDIFF_UNROLL
#endif

#if defined(__AVX512F__)
struct isa {
  using reg = __m512;
  static constexpr int lanes = 16;
  static constexpr int nr = 8;  // 2 × 8 accumulators of the 32 registers
  static reg zero() noexcept { return _mm512_setzero_ps(); }
  static reg load(const float* p) noexcept { return _mm512_loadu_ps(p); }
  static reg load(const float* p, int n) noexcept {
    return _mm512_maskz_loadu_ps(static_cast<__mmask16>((1u << n) - 1u), p);
  }
  static void store(float* p, reg v) noexcept { _mm512_storeu_ps(p, v); }
  static void store(float* p, reg v, int n) noexcept {
    _mm512_mask_storeu_ps(p, static_cast<__mmask16>((1u << n) - 1u), v);
  }
  static reg broadcast(const float* p) noexcept { return _mm512_set1_ps(*p); }
  static reg fma(reg a, reg b, reg c) noexcept { return _mm512_fmadd_ps(a, b, c); }
  static reg add(reg a, reg b) noexcept { return _mm512_add_ps(a, b); }
};
#else
struct isa {
  using reg = __m256;
  static constexpr int lanes = 8;
  static constexpr int nr = 6;  // 2 × 6 accumulators of the 16 registers
  static reg zero() noexcept { return _mm256_setzero_ps(); }
  static reg load(const float* p) noexcept { return _mm256_loadu_ps(p); }
  static __m256i mask(int n) noexcept {
    return _mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  }
  static reg load(const float* p, int n) noexcept { return _mm256_maskload_ps(p, mask(n)); }
  static void store(float* p, reg v) noexcept { _mm256_storeu_ps(p, v); }
  static void store(float* p, reg v, int n) noexcept { _mm256_maskstore_ps(p, mask(n), v); }
  static reg broadcast(const float* p) noexcept { return _mm256_broadcast_ss(p); }
  static reg fma(reg a, reg b, reg c) noexcept { return _mm256_fmadd_ps(a, b, c); }
  static reg add(reg a, reg b) noexcept { return _mm256_add_ps(a, b); }
};
#endif

constexpr int block_rows = 2 * isa::lanes;
// Columns of W per pass: x's slice for a column block (256 × nr floats) stays in the first-level
// cache while every row block of W streams past it, and W's slice (rows × 256) in the second.
constexpr Eigen::Index chunk = 256;

// y[0:rows, 0:NR] (+)= W[0:rows, 0:depth] x[0:depth, 0:NR] for rows ≤ block_rows; Full: rows ==
// block_rows (plain loads), else masked. add_to: y holds a partial sum to add to; else bias (if
// any) is added.
template <int NR, bool Full>
inline void block(const float* w, Eigen::Index ldw, Eigen::Index depth, const float* x,
                  Eigen::Index ldx, float* y, Eigen::Index ldy, int rows, bool add_to,
                  const float* bias) noexcept {
  constexpr int L = isa::lanes;
  const int r0 = Full ? L : std::min(rows, L), r1 = Full ? L : std::max(rows - L, 0);
  typename isa::reg acc0[NR], acc1[NR];
  // Unrolled (at -O1 and above) whatever the compiler's heuristics: the accumulators must live
  // in registers.
  LTLDIFF_UNROLL
  for (int j = 0; j < NR; ++j) acc0[j] = acc1[j] = isa::zero();
  for (Eigen::Index k = 0; k < depth; ++k) {
    const float* wk = w + k * ldw;
    const typename isa::reg a0 = Full ? isa::load(wk) : isa::load(wk, r0);
    const typename isa::reg a1 = Full ? isa::load(wk + L) : isa::load(wk + L, r1);
    LTLDIFF_UNROLL
    for (int j = 0; j < NR; ++j) {
      const typename isa::reg b = isa::broadcast(x + k + j * ldx);
      acc0[j] = isa::fma(a0, b, acc0[j]);
      acc1[j] = isa::fma(a1, b, acc1[j]);
    }
  }
  const float* base = add_to ? nullptr : bias;
  LTLDIFF_UNROLL
  for (int j = 0; j < NR; ++j) {
    float* yj = y + j * ldy;
    if (add_to) base = yj;
    if (base != nullptr) {
      acc0[j] = isa::add(acc0[j], Full ? isa::load(base) : isa::load(base, r0));
      acc1[j] = isa::add(acc1[j], Full ? isa::load(base + L) : isa::load(base + L, r1));
    }
    if (Full) {
      isa::store(yj, acc0[j]);
      isa::store(yj + L, acc1[j]);
    } else {
      isa::store(yj, acc0[j], r0);
      isa::store(yj + L, acc1[j], r1);
    }
  }
}

template <int NR>
inline void column_block(const float* w, Eigen::Index ldw, Eigen::Index rows, Eigen::Index depth,
                         const float* x, Eigen::Index ldx, float* y, Eigen::Index ldy, bool add_to,
                         const float* bias) noexcept {
  Eigen::Index i = 0;
  for (; i + block_rows <= rows; i += block_rows)
    block<NR, true>(w + i, ldw, depth, x, ldx, y + i, ldy, block_rows, add_to,
                    bias != nullptr ? bias + i : nullptr);
  if (i < rows)
    block<NR, false>(w + i, ldw, depth, x, ldx, y + i, ldy, static_cast<int>(rows - i), add_to,
                     bias != nullptr ? bias + i : nullptr);
}

template <int NR>
inline void tail_columns(int n, const float* w, Eigen::Index ldw, Eigen::Index rows,
                         Eigen::Index depth, const float* x, Eigen::Index ldx, float* y,
                         Eigen::Index ldy, bool add_to, const float* bias) noexcept {
  if constexpr (NR > 0) {
    if (n == NR) return column_block<NR>(w, ldw, rows, depth, x, ldx, y, ldy, add_to, bias);
    tail_columns<NR - 1>(n, w, ldw, rows, depth, x, ldx, y, ldy, add_to, bias);
  }
}

}  // namespace gemm
#endif

// y = W x, plus bias (rows entries) if not null. All column-major with column strides: W is
// rows × cols (ldw ≥ rows), x cols × batch (ldx ≥ cols), y rows × batch (ldy ≥ rows); y must not
// overlap W or x. cols may be 0 (y = bias or 0).
inline void weight_product(const float* w, Eigen::Index ldw, Eigen::Index rows, Eigen::Index cols,
                           const float* x, Eigen::Index ldx, Eigen::Index batch, float* y,
                           Eigen::Index ldy, const float* bias) {
  using stride = Eigen::OuterStride<>;
  using cmap = Eigen::Map<const Eigen::MatrixXf, Eigen::Unaligned, stride>;
  Eigen::Map<Eigen::MatrixXf, Eigen::Unaligned, stride> out(y, rows, batch, stride(ldy));
  if (rows == 0 || batch == 0) return;
#if defined(LTLDIFF_WEIGHT_KERNEL)
  if (batch >= weight_kernel_min_batch && cols > 0) {
    constexpr int NR = gemm::isa::nr;
    for (Eigen::Index k0 = 0; k0 < cols; k0 += gemm::chunk) {
      const Eigen::Index depth = std::min(gemm::chunk, cols - k0);
      const bool add_to = k0 > 0;
      const float* wk = w + k0 * ldw;
      Eigen::Index j = 0;
      for (; j + NR <= batch; j += NR)
        gemm::column_block<NR>(wk, ldw, rows, depth, x + k0 + j * ldx, ldx, y + j * ldy, ldy,
                               add_to, bias);
      if (j < batch)
        gemm::tail_columns<NR - 1>(static_cast<int>(batch - j), wk, ldw, rows, depth,
                                   x + k0 + j * ldx, ldx, y + j * ldy, ldy, add_to, bias);
    }
    return;
  }
#endif
  if (cols > 0)
    out.noalias() = cmap(w, rows, cols, stride(ldw)) * cmap(x, cols, batch, stride(ldx));
  else
    out.setZero();
  if (bias != nullptr) out.colwise() += Eigen::Map<const Eigen::VectorXf>(bias, rows);
}

}  // namespace ltldiff::nn::detail

#undef LTLDIFF_UNROLL
#undef LTLDIFF_WEIGHT_KERNEL

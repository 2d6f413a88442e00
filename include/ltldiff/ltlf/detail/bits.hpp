// ltldiff/ltlf/detail/bits.hpp — the word layout shared by traces and the bit-parallel evaluator.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ltldiff::ltlf::detail {

// Step t of a trace lives in word t / 64 at bit 63 - t % 64: later steps sit at lower bits,
// so the backward recursions of U, R, W, F, G become ordinary carry propagation (low → high)
// and X is a left shift. Bits of steps ≥ T ("padding") are always zero.
using word = std::uint64_t;
inline constexpr std::size_t word_bits = 64;

[[nodiscard]] constexpr std::size_t word_count(std::size_t steps) noexcept {
  return (steps + word_bits - 1) / word_bits;
}
[[nodiscard]] constexpr word step_bit(std::size_t step) noexcept {
  return word{1} << (word_bits - 1 - step % word_bits);
}
// Mask of the valid (non-padding) bits of the last word of a `steps`-long trace.
[[nodiscard]] constexpr word last_word_mask(std::size_t steps) noexcept {
  const std::size_t r = steps % word_bits;
  return r == 0 ? ~word{0} : ~word{0} << (word_bits - r);
}

static_assert(step_bit(0) == word{1} << 63 && step_bit(65) == word{1} << 62);
static_assert(last_word_mask(1) == word{1} << 63 && last_word_mask(64) == ~word{0});

}  // namespace ltldiff::ltlf::detail

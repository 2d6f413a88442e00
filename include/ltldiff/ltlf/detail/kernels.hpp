// ltldiff/ltlf/detail/kernels.hpp — the bit-parallel and batched evaluation loops.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <span>
#include <vector>

#include "ltldiff/ltlf/detail/bits.hpp"
#include "ltldiff/ltlf/program.hpp"
#include "ltldiff/ltlf/trace.hpp"

namespace ltldiff::ltlf::detail {

// Operators that act step by step, the same in both layouts (a word is 64 steps of one trace,
// or one step of 64 traces). Returns false for the others.
inline bool apply_pointwise(op k, word* out, const word* a, const word* b, std::size_t n) noexcept {
  switch (k) {
    case op::true_:
      std::fill_n(out, n, ~word{0});
      return true;
    case op::false_:
      std::fill_n(out, n, word{0});
      return true;
    case op::not_:
      for (std::size_t j = 0; j < n; ++j) out[j] = ~a[j];
      return true;
    case op::and_:
      for (std::size_t j = 0; j < n; ++j) out[j] = a[j] & b[j];
      return true;
    case op::or_:
      for (std::size_t j = 0; j < n; ++j) out[j] = a[j] | b[j];
      return true;
    case op::implies:
      for (std::size_t j = 0; j < n; ++j) out[j] = ~a[j] | b[j];
      return true;
    case op::equiv:
      for (std::size_t j = 0; j < n; ++j) out[j] = ~(a[j] ^ b[j]);
      return true;
    case op::atom:
    case op::next:
    case op::weak_next:
    case op::eventually:
    case op::always:
    case op::until:
    case op::release:
    case op::weak_until:
      return false;
  }
  return false;
}

// Value of U, F, W, G, R "one step past the end" in the form the carry chain computes:
// a U b, F a and ¬(a R b) = ¬a U ¬b are false there, a W b and G a are true.
[[nodiscard]] constexpr bool end_value(op k) noexcept {
  switch (k) {
    case op::weak_until:
    case op::always:
      return true;
    case op::until:
    case op::eventually:
    case op::release:
      return false;
    // Not carry chains: the value is unused.
    case op::true_:
    case op::false_:
    case op::atom:
    case op::not_:
    case op::next:
    case op::weak_next:
    case op::and_:
    case op::or_:
    case op::implies:
    case op::equiv:
      return false;
  }
  return false;
}

// The backward recursion v(t) = y(t) | (x(t) & v(t+1)) over a block of words, as binary
// addition: with x ⊇ y, the carry into bit k+1 of x + y + carry_in is exactly v at bit k
// (generate = y, propagate = x & ~y). Words run from later steps (higher index) to earlier.
// In the trace's final word (`has_last`, index n - 1) the inputs are cut to `last_mask` and
// `inject` adds a generate bit at step T for operators whose end value is true.
template <class XY>
inline word carry_chain(word* out, std::size_t n, word carry, XY xy, bool complement, bool has_last,
                        word last_mask, word inject) noexcept {
  for (std::size_t j = n; j-- > 0;) {
    word x, y;
    xy(j, x, y);
    if (has_last && j == n - 1) {
      x = (x & last_mask) | inject;
      y = (y & last_mask) | inject;
    }
    const word s = x + y;
    const word s2 = s + carry;
    const word carry_out = static_cast<word>(s < x) | static_cast<word>(s2 < s);
    const word v = ((s2 ^ x ^ y) >> 1) | (carry_out << 63);
    out[j] = complement ? ~v : v;
    carry = carry_out;
  }
  return carry;
}

// Evaluates `code` over one trace, 64 steps per word, in blocks of `block` words from the end
// of the trace backwards. Each instruction keeps only one block of words plus its first word
// of the later block (`next`, for X) and its carry (for U, R, W, F, G), so memory is
// O(|code| · block) whatever the trace length. Writes the root's words to `all_steps` if given.
// Returns the verdict at step 0.
inline bool run_bitparallel(std::span<const instruction> code, std::span<const std::size_t> columns,
                            const trace& tr, std::vector<word>& scratch, std::vector<word>& next,
                            std::vector<word>& carry, std::vector<word>* all_steps) {
  const std::size_t T = tr.length(), W = word_count(T), m = code.size();
  const std::size_t block = std::min<std::size_t>(64, W);  // words per instruction and block
  scratch.resize(m * block);
  next.assign(m, 0);
  carry.resize(m);
  for (std::size_t i = 0; i < m; ++i) carry[i] = end_value(code[i].kind);
  if (all_steps) all_steps->resize(W);
  const word last_mask = last_word_mask(T);
  const word last_step = step_bit(T - 1);
  const word end_inject = (T % word_bits) ? step_bit(T) : 0;  // step T inside the last word
  for (std::size_t w0 = (W - 1) / block * block;; w0 -= block) {
    const std::size_t n = std::min(block, W - w0);
    const bool has_last = w0 + n == W;
    for (std::size_t i = 0; i < m; ++i) {
      const instruction ins = code[i];
      word* out = scratch.data() + i * block;
      const word* a = scratch.data() + ins.a * block;
      const word* b = scratch.data() + ins.b * block;
      const word inject = end_value(ins.kind) ? end_inject : 0;
      if (!apply_pointwise(ins.kind, out, a, b, n)) switch (ins.kind) {
          case op::atom:
            std::memcpy(out, tr.row(columns[ins.a]).data() + w0, n * sizeof(word));
            break;
          case op::next:
          case op::weak_next:
            // X: step t reads step t+1, one bit lower or the top bit of the next word.
            for (std::size_t j = 0; j + 1 < n; ++j) out[j] = (a[j] << 1) | (a[j + 1] >> 63);
            out[n - 1] = (a[n - 1] << 1) | (next[ins.a] >> 63);
            if (ins.kind == op::weak_next && has_last) out[n - 1] |= last_step;
            break;
          case op::until:  // U and W differ only in their end value
          case op::weak_until:
            carry[i] = carry_chain(
                out, n, carry[i],
                [&](std::size_t j, word& x, word& y) { x = a[j] | b[j], y = b[j]; }, false,
                has_last, last_mask, inject);
            break;
          case op::eventually:
            carry[i] = carry_chain(
                out, n, carry[i], [&](std::size_t j, word& x, word& y) { x = ~word{0}, y = a[j]; },
                false, has_last, last_mask, inject);
            break;
          case op::always:
            carry[i] = carry_chain(
                out, n, carry[i], [&](std::size_t j, word& x, word& y) { x = a[j], y = 0; }, false,
                has_last, last_mask, inject);
            break;
          case op::release:  // a R b = ¬(¬a U ¬b)
            carry[i] = carry_chain(
                out, n, carry[i],
                [&](std::size_t j, word& x, word& y) { x = ~(a[j] & b[j]), y = ~b[j]; }, true,
                has_last, last_mask, inject);
            break;
          case op::true_:
          case op::false_:
          case op::not_:
          case op::and_:
          case op::or_:
          case op::implies:
          case op::equiv:
            break;  // pointwise: done by apply_pointwise
        }
      if (has_last) out[n - 1] &= last_mask;  // keep padding zero
    }
    for (std::size_t i = 0; i < m; ++i) next[i] = scratch[i * block];
    if (all_steps)
      std::memcpy(all_steps->data() + w0, scratch.data() + (m - 1) * block, n * sizeof(word));
    if (w0 == 0) break;
  }
  return (scratch[(m - 1) * block] >> 63) != 0;
}

// Evaluates `code` over every group of 64 lanes of a batch: one word is one step of 64 traces,
// so each operator is one word operation per step for 64 traces. Lanes shorter than their
// group's longest trace are "dead" past their end: there a temporal node holds its end value
// and X reads false (WX true), exactly as if the trace stopped. Returns one verdict per lane.
inline std::vector<bool> run_batch(std::span<const instruction> code,
                                   std::span<const std::size_t> columns, const trace_batch& batch,
                                   std::vector<word>& scratch, std::vector<word>& next,
                                   std::vector<word>& carry) {
  const std::size_t m = code.size();
  const std::size_t block =  // steps per instruction and block
      std::min<std::size_t>(256, batch.group_count() ? batch.group_length(0) : 1);
  std::vector<bool> verdict(batch.size());
  scratch.resize(m * block);
  next.resize(m);
  carry.resize(m);
  std::vector<word> alive(block + 1);
  std::vector<std::size_t> len;  // lengths of the group's slots, longest first
  for (std::size_t g = 0; g < batch.group_count(); ++g) {
    const std::size_t L = batch.group_length(g);
    const std::size_t first = g * trace_batch::lanes_per_group;
    const std::size_t lanes = std::min(trace_batch::lanes_per_group, batch.size() - first);
    len.clear();
    for (std::size_t s = 0; s < lanes; ++s)
      len.push_back(batch.length(batch.lane_of_slot(first + s)));
    for (std::size_t i = 0; i < m; ++i) {
      next[i] = 0;
      carry[i] = (end_value(code[i].kind) || code[i].kind == op::release) ? ~word{0} : 0;
    }
    for (std::size_t t0 = (L - 1) / block * block;; t0 -= block) {
      const std::size_t n = std::min(block, L - t0);
      // alive[j]: lanes whose trace is longer than step t0 + j.
      std::size_t count = lanes;
      while (count > 0 && len[count - 1] <= t0) --count;
      for (std::size_t j = 0; j <= n; ++j) {
        while (count > 0 && len[count - 1] <= t0 + j) --count;
        alive[j] = count == 64 ? ~word{0} : (word{1} << count) - 1;
      }
      for (std::size_t i = 0; i < m; ++i) {
        const instruction ins = code[i];
        word* out = scratch.data() + i * block;
        const word* a = scratch.data() + ins.a * block;
        const word* b = scratch.data() + ins.b * block;
        word c = carry[i];
        if (!apply_pointwise(ins.kind, out, a, b, n)) switch (ins.kind) {
            case op::atom:
              std::memcpy(out, batch.step_words(g, columns[ins.a]).data() + t0, n * sizeof(word));
              break;
            case op::next:
              for (std::size_t j = 0; j < n; ++j)
                out[j] = (j + 1 < n ? a[j + 1] : next[ins.a]) & alive[j + 1];
              break;
            case op::weak_next:
              for (std::size_t j = 0; j < n; ++j)
                out[j] = (j + 1 < n ? a[j + 1] : next[ins.a]) | ~alive[j + 1];
              break;
            case op::until:
              for (std::size_t j = n; j-- > 0;) out[j] = c = (alive[j] & (b[j] | (a[j] & c)));
              break;
            case op::eventually:
              for (std::size_t j = n; j-- > 0;) out[j] = c = (alive[j] & (a[j] | c));
              break;
            case op::weak_until:
              for (std::size_t j = n; j-- > 0;)
                out[j] = c = (alive[j] & (b[j] | (a[j] & c))) | ~alive[j];
              break;
            case op::always:
              for (std::size_t j = n; j-- > 0;) out[j] = c = (alive[j] & a[j] & c) | ~alive[j];
              break;
            case op::release:
              for (std::size_t j = n; j-- > 0;)
                out[j] = c = (alive[j] & b[j] & (a[j] | c)) | ~alive[j];
              break;
            case op::true_:
            case op::false_:
            case op::not_:
            case op::and_:
            case op::or_:
            case op::implies:
            case op::equiv:
              break;  // pointwise: done by apply_pointwise
          }
        carry[i] = c;
      }
      for (std::size_t i = 0; i < m; ++i) next[i] = scratch[i * block];
      if (t0 == 0) break;
    }
    const word root = scratch[(m - 1) * block];
    for (std::size_t s = 0; s < lanes; ++s)
      verdict[batch.lane_of_slot(first + s)] = (root >> s) & 1u;
  }
  return verdict;
}

}  // namespace ltldiff::ltlf::detail

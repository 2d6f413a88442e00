// ltldiff/ltlf/detail/hash_table.hpp — an open-addressing map from 64-bit keys to 32-bit values:
// the unique tables and operation memos of the decision diagrams, where std::unordered_map's
// node per entry costs an allocation and a cache miss on every lookup.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace ltldiff::ltlf::detail {

// Linear probing over a power-of-two table kept at most half full. Keys are any 64-bit value
// but all ones (the empty slot).
class u64_map {
 public:
  static constexpr std::uint64_t empty_key = ~std::uint64_t{0};

  u64_map() { slots_.assign(16, slot{empty_key, 0}); }

  // The value stored for key, or nullptr.
  [[nodiscard]] const std::uint32_t* find(std::uint64_t key) const noexcept {
    for (std::size_t i = mix(key) & mask();; i = (i + 1) & mask()) {
      const slot& s = slots_[i];
      if (s.key == key) return &s.value;
      if (s.key == empty_key) return nullptr;
    }
  }

  // Stores (key, value) unless key is present; returns the value now stored and whether it is
  // the new one.
  std::pair<std::uint32_t, bool> insert(std::uint64_t key, std::uint32_t value) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    for (std::size_t i = mix(key) & mask();; i = (i + 1) & mask()) {
      slot& s = slots_[i];
      if (s.key == key) return {s.value, false};
      if (s.key == empty_key) {
        s = slot{key, value};
        ++size_;
        return {value, true};
      }
    }
  }

  // Room for n entries without growing.
  void reserve(std::size_t n) {
    std::size_t want = slots_.size();
    while (want < 2 * n) want *= 2;
    if (want > slots_.size()) rehash(want);
  }

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  void clear() {
    slots_.assign(16, slot{empty_key, 0});
    size_ = 0;
  }

 private:
  struct slot {
    std::uint64_t key;
    std::uint32_t value;
  };

  [[nodiscard]] std::size_t mask() const noexcept { return slots_.size() - 1; }
  // A 64-bit finaliser (MurmurHash3's fmix64): packed keys differ in a few low bits only.
  [[nodiscard]] static std::size_t mix(std::uint64_t k) noexcept {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    k *= 0xc4ceb9fe1a85ec53ull;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }

  void grow() { rehash(slots_.size() * 2); }
  void rehash(std::size_t capacity) {
    std::vector<slot> old(capacity, slot{empty_key, 0});
    old.swap(slots_);
    for (const slot& s : old) {
      if (s.key == empty_key) continue;
      std::size_t i = mix(s.key) & mask();
      while (slots_[i].key != empty_key) i = (i + 1) & mask();
      slots_[i] = s;
    }
  }

  std::vector<slot> slots_;
  std::size_t size_ = 0;
};

}  // namespace ltldiff::ltlf::detail

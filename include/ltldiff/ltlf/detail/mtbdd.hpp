// ltldiff/ltlf/detail/mtbdd.hpp — multi-terminal decision diagrams over the alphabet's
// variables, with state numbers at the leaves: the transition function of one DFA state, shared
// between states (as MONA stores its automata).
#pragma once

#include <cstdint>
#include <vector>

#include "ltldiff/ltlf/detail/hash_table.hpp"

namespace ltldiff::ltlf::detail {

// Ids below 2^27 are inner nodes; an id with bit 27 set is the leaf holding the value in its low
// 27 bits, so leaves need no storage. Variables are tested in increasing order. Canonical: equal
// functions are equal ids. One store per automaton, freed with it.
class mtbdd {
 public:
  using id = std::uint32_t;
  static constexpr id leaf_bit = id{1} << 27;
  static constexpr std::uint32_t max_value = leaf_bit - 1;
  static constexpr std::size_t max_nodes = leaf_bit;
  // Leaves sort after every variable.
  static constexpr std::uint32_t leaf_var = 64;

  [[nodiscard]] static constexpr bool is_leaf(id a) noexcept { return (a & leaf_bit) != 0; }
  [[nodiscard]] static constexpr id leaf(std::uint32_t value) noexcept { return leaf_bit | value; }
  [[nodiscard]] static constexpr std::uint32_t value(id a) noexcept { return a & max_value; }

  [[nodiscard]] std::uint32_t var(id a) const noexcept {
    return is_leaf(a) ? leaf_var : nodes_[a].var;
  }
  [[nodiscard]] id lo(id a) const noexcept { return nodes_[a].lo; }
  [[nodiscard]] id hi(id a) const noexcept { return nodes_[a].hi; }
  // The cofactors of a on variable v, which a tests first or not at all.
  [[nodiscard]] id lo(id a, std::uint32_t v) const noexcept { return var(a) == v ? lo(a) : a; }
  [[nodiscard]] id hi(id a, std::uint32_t v) const noexcept { return var(a) == v ? hi(a) : a; }

  // "if v then hi else lo"; v must come before every variable lo and hi test. The caller keeps
  // size() within max_nodes (its budget is far below).
  [[nodiscard]] id make(std::uint32_t v, id lo, id hi) {
    if (lo == hi) return lo;
    const std::uint64_t key = std::uint64_t{v} << 56 | std::uint64_t{lo} << 28 | hi;
    const auto [at, fresh] = unique_.insert(key, static_cast<id>(nodes_.size()));
    if (fresh) nodes_.push_back({v, lo, hi});
    return at;
  }

  // The leaf reached by a letter (bit v of `letter` is variable v).
  [[nodiscard]] std::uint32_t eval(id a, std::uint64_t letter) const noexcept {
    while (!is_leaf(a)) a = (letter >> nodes_[a].var) & 1u ? nodes_[a].hi : nodes_[a].lo;
    return value(a);
  }

  // Room for n inner nodes without growing.
  void reserve(std::size_t n) {
    nodes_.reserve(n);
    unique_.reserve(n);
  }

  // Inner nodes stored (leaves are not).
  [[nodiscard]] std::size_t size() const noexcept { return nodes_.size(); }

 private:
  struct node {
    std::uint32_t var;
    id lo, hi;
  };
  std::vector<node> nodes_;
  u64_map unique_;  // (var, lo, hi) → node
};

}  // namespace ltldiff::ltlf::detail

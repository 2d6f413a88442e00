// ltldiff/ltlf/detail/bdd.hpp — reduced ordered BDDs for the propositional guards of DFA edges.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/detail/hash_table.hpp"

namespace ltldiff::ltlf::detail {

// Node 0 is false, node 1 is true; variable v (< 64) is tested before v + 1. Canonical: equal
// functions are equal ids. At most 2^28 nodes, so that a node packs into one 64-bit table key.
class bdd_manager {
 public:
  using id = std::uint32_t;
  static constexpr id zero = 0, one = 1;
  static constexpr std::size_t max_nodes = std::size_t{1} << 28;

  bdd_manager() {
    nodes_.push_back({terminal, 0, 0});
    nodes_.push_back({terminal, 1, 1});
  }

  [[nodiscard]] id var(std::uint32_t v) { return make(v, zero, one); }
  [[nodiscard]] id nvar(std::uint32_t v) { return make(v, one, zero); }
  [[nodiscard]] id negate(id a) { return apply(op_xor, a, one); }
  [[nodiscard]] id conj(id a, id b) { return apply(op_and, a, b); }
  [[nodiscard]] id disj(id a, id b) { return apply(op_or, a, b); }
  // The function "if variable v then hi else lo"; v must come before every variable lo and hi
  // test (as when a diagram is rebuilt bottom-up).
  [[nodiscard]] id node(std::uint32_t v, id lo, id hi) { return make(v, lo, hi); }

  // The variable tested first by a non-constant a, and its two cofactors.
  [[nodiscard]] std::uint32_t top(id a) const noexcept { return nodes_[a].var; }
  [[nodiscard]] id low(id a) const noexcept { return nodes_[a].lo; }
  [[nodiscard]] id high(id a) const noexcept { return nodes_[a].hi; }

  // Value under an assignment (bit v of `letter` is variable v).
  [[nodiscard]] bool eval(id a, std::uint64_t letter) const noexcept {
    while (a > one) a = (letter >> nodes_[a].var) & 1u ? nodes_[a].hi : nodes_[a].lo;
    return a == one;
  }
  // One satisfying assignment, with as few variables true as this path allows (variables off
  // the path are 0); a must not be zero.
  [[nodiscard]] std::uint64_t any_sat(id a) const noexcept {
    std::uint64_t letter = 0;
    while (a > one) {
      if (nodes_[a].lo != zero)
        a = nodes_[a].lo;
      else
        letter |= std::uint64_t{1} << nodes_[a].var, a = nodes_[a].hi;
    }
    return letter;
  }
  // Disjunction of cubes, e.g. "a & !b | c", over the given variable names.
  [[nodiscard]] std::string to_string(id a, const std::vector<std::string>& names) const {
    if (a == zero) return "false";
    if (a == one) return "true";
    std::vector<std::string> cubes;
    std::string path;
    collect(a, names, path, cubes);
    std::string s;
    for (std::size_t i = 0; i < cubes.size(); ++i) s += (i ? " | " : "") + cubes[i];
    return s;
  }
  [[nodiscard]] std::size_t size() const noexcept { return nodes_.size(); }

 private:
  static constexpr std::uint32_t terminal = UINT32_MAX;
  enum op_code : std::uint32_t { op_and, op_or, op_xor };
  struct entry {
    std::uint32_t var;
    id lo, hi;
  };

  id make(std::uint32_t v, id lo, id hi) {
    if (lo == hi) return lo;
    const std::uint64_t key = std::uint64_t{v} << 56 | std::uint64_t{lo} << 28 | hi;
    if (const id* hit = unique_.find(key)) return *hit;
    if (nodes_.size() >= max_nodes)
      throw error::create("ltlf: the guard store is full (2^28 decision-diagram nodes)");
    unique_.insert(key, static_cast<id>(nodes_.size()));
    nodes_.push_back({v, lo, hi});
    return static_cast<id>(nodes_.size() - 1);
  }

  id apply(op_code o, id a, id b) {
    if (o == op_and) {
      if (a == zero || b == zero) return zero;
      if (a == one) return b;
      if (b == one || a == b) return a;
    } else if (o == op_or) {
      if (a == one || b == one) return one;
      if (a == zero) return b;
      if (b == zero || a == b) return a;
    } else {
      if (a == zero) return b;
      if (b == zero) return a;
      if (a == b) return zero;
      if (a == one && b == one) return zero;
    }
    if (a > b && o != op_xor) std::swap(a, b);
    const std::uint64_t key = (std::uint64_t{o} << 62) ^ (std::uint64_t{a} << 31) ^ b;
    if (const id* hit = cache_.find(key)) return *hit;
    const std::uint32_t va = a > one ? nodes_[a].var : terminal;
    const std::uint32_t vb = b > one ? nodes_[b].var : terminal;
    const std::uint32_t v = va < vb ? va : vb;
    const id alo = va == v ? nodes_[a].lo : a, ahi = va == v ? nodes_[a].hi : a;
    const id blo = vb == v ? nodes_[b].lo : b, bhi = vb == v ? nodes_[b].hi : b;
    const id lo = apply(o, alo, blo);
    const id hi = apply(o, ahi, bhi);
    const id r = make(v, lo, hi);
    cache_.insert(key, r);
    return r;
  }

  void collect(id a, const std::vector<std::string>& names, std::string& path,
               std::vector<std::string>& cubes) const {
    if (a == zero) return;
    if (a == one) {
      cubes.push_back(path.empty() ? "true" : path);
      return;
    }
    const std::size_t keep = path.size();
    const std::string& n = names[nodes_[a].var];
    path += (keep ? " & !" : "!") + n;
    collect(nodes_[a].lo, names, path, cubes);
    path.resize(keep);
    path += (keep ? " & " : "") + n;
    collect(nodes_[a].hi, names, path, cubes);
    path.resize(keep);
  }

  std::vector<entry> nodes_;
  u64_map unique_;  // (var, lo, hi) → node
  u64_map cache_;   // (op, a, b) → result
};

}  // namespace ltldiff::ltlf::detail

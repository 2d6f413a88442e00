// ltldiff/ltlf/detail/bdd.hpp — reduced ordered BDDs for the propositional guards of DFA edges.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace ltldiff::ltlf::detail {

// Node 0 is false, node 1 is true; variable v is tested before v + 1. Canonical: equal
// functions are equal ids.
class bdd_manager {
 public:
  using id = std::uint32_t;
  static constexpr id zero = 0, one = 1;

  bdd_manager() {
    nodes_.push_back({terminal, 0, 0});
    nodes_.push_back({terminal, 1, 1});
  }

  [[nodiscard]] id var(std::uint32_t v) { return make(v, zero, one); }
  [[nodiscard]] id nvar(std::uint32_t v) { return make(v, one, zero); }
  [[nodiscard]] id negate(id a) { return apply(op_xor, a, one); }
  [[nodiscard]] id conj(id a, id b) { return apply(op_and, a, b); }
  [[nodiscard]] id disj(id a, id b) { return apply(op_or, a, b); }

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
  struct node {
    std::uint32_t var;
    id lo, hi;
    friend bool operator==(const node&, const node&) = default;
  };
  struct node_hash {
    std::size_t operator()(const node& n) const noexcept {
      std::uint64_t h = (std::uint64_t{n.lo} << 32 | n.hi) * 0x9E3779B97F4A7C15ull;
      return static_cast<std::size_t>(h ^ (h >> 31) ^
                                      (std::uint64_t{n.var} * 0xC2B2AE3D27D4EB4Full));
    }
  };

  id make(std::uint32_t v, id lo, id hi) {
    if (lo == hi) return lo;
    auto [it, fresh] = unique_.try_emplace(node{v, lo, hi}, static_cast<id>(nodes_.size()));
    if (fresh) nodes_.push_back({v, lo, hi});
    return it->second;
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
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    const std::uint32_t va = a > one ? nodes_[a].var : terminal;
    const std::uint32_t vb = b > one ? nodes_[b].var : terminal;
    const std::uint32_t v = va < vb ? va : vb;
    const id alo = va == v ? nodes_[a].lo : a, ahi = va == v ? nodes_[a].hi : a;
    const id blo = vb == v ? nodes_[b].lo : b, bhi = vb == v ? nodes_[b].hi : b;
    const id lo = apply(o, alo, blo);
    const id hi = apply(o, ahi, bhi);
    const id r = make(v, lo, hi);
    cache_.emplace(key, r);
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

  std::vector<node> nodes_;
  std::unordered_map<node, id, node_hash> unique_;
  std::unordered_map<std::uint64_t, id> cache_;  // (op, a, b) → result; ids < 2^31
};

}  // namespace ltldiff::ltlf::detail

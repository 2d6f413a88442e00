// ltldiff/ltlf/detail/dfa_transitions.hpp — the transitions of a dfa: the construction's shared
// decision diagrams, with each state's guarded edges written out on first use. A witness search
// reads the states it visits; only a summary or a product with every state pays for all edges,
// which for 2^n-state automata can be far more than the diagrams.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "ltldiff/ltlf/detail/bdd.hpp"
#include "ltldiff/ltlf/detail/mtbdd.hpp"
#include "ltldiff/ltlf/detail/symbolic_dfa.hpp"

namespace ltldiff::ltlf::detail {

// One edge of an explicit DFA: a guard (a BDD of the alphabet's store) and the state it leads to.
struct guarded_edge {
  std::uint32_t on;
  std::size_t target;
};

// Either explicit edges given whole (the reference construction), or diagrams over states
// numbered as the dfa numbers them, whose edges are written out per state when asked for.
class dfa_transitions {
 public:
  explicit dfa_transitions(std::vector<std::vector<guarded_edge>> edges)
      : edges_(std::move(edges)), ready_(edges_.size(), 1) {}
  explicit dfa_transitions(symbolic_dfa a)
      : symbolic_(true),
        diagrams_(std::move(a)),
        edges_(diagrams_.size()),
        ready_(diagrams_.size(), 0),
        span_of_(diagrams_.dd.size(), {unset, 0}) {}

  // The edges leaving s, one per successor, by target; guards built in `bdd` (the alphabet's).
  const std::vector<guarded_edge>& edges(std::size_t s, bdd_manager& bdd) {
    if (!ready_[s]) {
      const mtbdd::id d = diagrams_.delta[s];
      if (mtbdd::is_leaf(d)) {
        edges_[s] = {{bdd_manager::one, mtbdd::value(d)}};
      } else {
        const auto [at, len] = parts(d, bdd);
        edges_[s].reserve(len);
        for (std::uint32_t k = at; k < at + len; ++k)  // sorted by leaf: by target
          edges_[s].push_back({pool_[k].second, pool_[k].first});
      }
      ready_[s] = 1;
    }
    return edges_[s];
  }

  // The successor of s on a letter; `bdd` holds the explicit edges' guards.
  [[nodiscard]] std::size_t next(std::size_t s, std::uint64_t letter,
                                 const bdd_manager& bdd) const noexcept {
    if (symbolic_) return diagrams_.dd.eval(diagrams_.delta[s], letter);
    for (const guarded_edge& e : edges_[s])
      if (bdd.eval(e.on, letter)) return e.target;
    return s;  // unreachable: the guards partition the alphabet
  }

  // The number of edges (distinct successors, summed over the states), without building guards.
  [[nodiscard]] std::size_t edge_count() const {
    std::size_t n = 0;
    if (!symbolic_) {
      for (const auto& es : edges_) n += es.size();
      return n;
    }
    constexpr std::size_t none = SIZE_MAX;
    std::vector<std::size_t> leaf_seen(diagrams_.size(), none),
        node_seen(diagrams_.dd.size(), none);
    std::vector<mtbdd::id> stack;
    for (std::size_t s = 0; s < diagrams_.size(); ++s) {
      stack.assign(1, diagrams_.delta[s]);
      while (!stack.empty()) {
        const mtbdd::id x = stack.back();
        stack.pop_back();
        if (mtbdd::is_leaf(x)) {
          if (leaf_seen[mtbdd::value(x)] != s) leaf_seen[mtbdd::value(x)] = s, ++n;
        } else if (node_seen[x] != s) {
          node_seen[x] = s;
          stack.push_back(diagrams_.dd.lo(x));
          stack.push_back(diagrams_.dd.hi(x));
        }
      }
    }
    return n;
  }

 private:
  using part = std::pair<std::uint32_t, bdd_manager::id>;  // (leaf, guard), sorted by leaf
  static constexpr std::uint32_t unset = UINT32_MAX;

  // The guard leading to each leaf below inner node x, built bottom-up: at node x on variable
  // v, a leaf's guard is "v ? its guard at hi : its guard at lo". Memoised per node, so a node
  // shared by many states is converted once. Returns (offset, length) into pool_.
  std::pair<std::uint32_t, std::uint32_t> parts(mtbdd::id x, bdd_manager& bdd) {
    if (span_of_[x].first != unset) return span_of_[x];
    const mtbdd& dd = diagrams_.dd;
    const mtbdd::id lo_child = dd.lo(x), hi_child = dd.hi(x);
    if (!mtbdd::is_leaf(lo_child)) (void)parts(lo_child, bdd);
    if (!mtbdd::is_leaf(hi_child)) (void)parts(hi_child, bdd);
    // Both children are in the pool (or leaves) now; read them through fresh pointers.
    part lo_single, hi_single;
    const auto side = [&](mtbdd::id c, part& single) -> std::pair<const part*, std::size_t> {
      if (mtbdd::is_leaf(c)) {
        single = {mtbdd::value(c), bdd_manager::one};
        return {&single, 1};
      }
      return {pool_.data() + span_of_[c].first, span_of_[c].second};
    };
    const auto [lo, nlo] = side(lo_child, lo_single);
    const auto [hi, nhi] = side(hi_child, hi_single);
    const std::uint32_t v = dd.var(x);
    merged_.clear();
    std::size_t i = 0, j = 0;
    while (i < nlo || j < nhi) {
      if (j == nhi || (i < nlo && lo[i].first < hi[j].first)) {
        merged_.emplace_back(lo[i].first, bdd.node(v, lo[i].second, bdd_manager::zero)), ++i;
      } else if (i == nlo || hi[j].first < lo[i].first) {
        merged_.emplace_back(hi[j].first, bdd.node(v, bdd_manager::zero, hi[j].second)), ++j;
      } else {
        merged_.emplace_back(lo[i].first, bdd.node(v, lo[i].second, hi[j].second)), ++i, ++j;
      }
    }
    const auto at = static_cast<std::uint32_t>(pool_.size());
    pool_.insert(pool_.end(), merged_.begin(), merged_.end());
    return span_of_[x] = {at, static_cast<std::uint32_t>(merged_.size())};
  }

  bool symbolic_ = false;
  symbolic_dfa diagrams_;
  std::vector<std::vector<guarded_edge>> edges_;
  std::vector<char> ready_;
  std::vector<part> pool_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> span_of_;  // inner node → its parts
  std::vector<part> merged_;
};

}  // namespace ltldiff::ltlf::detail

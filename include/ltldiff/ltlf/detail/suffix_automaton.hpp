// ltldiff/ltlf/detail/suffix_automaton.hpp — the automaton of G φ or F φ from a minimal
// automaton of φ, by running a copy of it from every position: the construction for a G or F
// whose operand is a Boolean combination of temporal formulas, where progression's obligations
// (sets of DNF cubes) grow far beyond the automaton.
#pragma once

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ltldiff/ltlf/detail/budget.hpp"
#include "ltldiff/ltlf/detail/hash_table.hpp"
#include "ltldiff/ltlf/detail/mtbdd.hpp"
#include "ltldiff/ltlf/detail/symbolic_dfa.hpp"

namespace ltldiff::ltlf::detail {

// G φ holds on a trace when φ holds on every suffix, F φ when on some. After a prefix, the
// copies of a (φ's minimal automaton) started at each position are in a set of a's states; G φ
// accepts when all of them accept, F φ when one does. A state of the result is such a set, less
// a's sink that cannot change the verdict (the accepting sink for G, the rejecting one for F);
// a set holding the other sink is decided for good and is one sink state. State 0 is the
// initial state (no copy yet: the empty trace). Transitions: each member's diagram, and a new
// copy's, united leaf by leaf — in a store whose leaves are set numbers. Not minimal.
class suffix_builder {
 public:
  suffix_builder(const symbolic_dfa& a, bool always, const budget& limits)
      : a_(a), always_(always), limits_(limits) {
    for (std::uint32_t s = 0; s < a.size(); ++s) {
      if (a.delta[s] != mtbdd::leaf(s)) continue;
      if ((a.accepting[s] != 0) == always)
        neutral_ = s;
      else
        deciding_ = s;
    }
    if (deciding_ != none) {  // the decided set is set 0, {deciding sink}
      decided_ = 0;
      sets_.push_back({deciding_});
      index_.emplace(sets_.back(), 0);
      state_of_set_.push_back(none);
    }
  }

  [[nodiscard]] symbolic_dfa run() {
    out_.delta.push_back(0);  // the initial state, filled below
    out_.accepting.push_back(0);
    const mtbdd::id first = lift(a_.delta[0]);  // a new copy, and nothing before it
    out_.delta[0] = place(first);
    for (std::size_t i = 1; i < out_.size(); ++i) {
      const std::uint32_t set = set_of_state_[i];
      if (decided_ != none && set == decided_) {
        out_.delta[i] = mtbdd::leaf(static_cast<std::uint32_t>(i));
        continue;
      }
      mtbdd::id d = first;
      for (const std::uint32_t q : sets_[set]) d = unite(d, lift(a_.delta[q]));
      out_.delta[i] = place(d);
    }
    return std::move(out_);
  }

 private:
  static constexpr std::uint32_t none = UINT32_MAX;

  struct set_hash {
    std::size_t operator()(const std::vector<std::uint32_t>& xs) const noexcept {
      std::uint64_t h = 0x9E3779B97F4A7C15ull;
      for (const std::uint32_t x : xs) h = (h ^ x) * 0xff51afd7ed558ccdull;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };

  // The number of a sorted set of a's states, normalised: the neutral sink dropped, a set with
  // the deciding sink is the decided set.
  std::uint32_t intern(std::vector<std::uint32_t> xs) {
    if (deciding_ != none && std::binary_search(xs.begin(), xs.end(), deciding_)) return decided_;
    if (neutral_ != none) std::erase(xs, neutral_);
    const auto [it, fresh] = index_.try_emplace(xs, static_cast<std::uint32_t>(sets_.size()));
    if (fresh) {
      sets_.push_back(std::move(xs));
      state_of_set_.push_back(none);
    }
    return it->second;
  }

  // a's diagram with each leaf q replaced by the set {q}.
  mtbdd::id lift(mtbdd::id x) {
    if (mtbdd::is_leaf(x)) return mtbdd::leaf(intern({mtbdd::value(x)}));
    if (const std::uint32_t* hit = lift_memo_.find(x)) return *hit;
    const mtbdd::id lo = lift(a_.dd.lo(x)), hi = lift(a_.dd.hi(x));
    const mtbdd::id r = sets_dd_.make(a_.dd.var(x), lo, hi);
    lift_memo_.insert(x, r);
    return r;
  }

  // The union of two set-valued diagrams, letter by letter.
  mtbdd::id unite(mtbdd::id x, mtbdd::id y) {
    if (x == y) return x;
    if (x > y) std::swap(x, y);
    if (decided_ != none && (x == mtbdd::leaf(decided_) || y == mtbdd::leaf(decided_)))
      return mtbdd::leaf(decided_);
    const std::uint64_t key = std::uint64_t{x} << 28 | y;
    if (const std::uint32_t* hit = unite_memo_.find(key)) return *hit;
    mtbdd::id r;
    if (mtbdd::is_leaf(x) && mtbdd::is_leaf(y)) {
      const auto& sx = sets_[mtbdd::value(x)];
      const auto& sy = sets_[mtbdd::value(y)];
      std::vector<std::uint32_t> u;
      std::set_union(sx.begin(), sx.end(), sy.begin(), sy.end(), std::back_inserter(u));
      r = mtbdd::leaf(intern(std::move(u)));
    } else {
      const std::uint32_t v = std::min(sets_dd_.var(x), sets_dd_.var(y));
      const mtbdd::id lo = unite(sets_dd_.lo(x, v), sets_dd_.lo(y, v));
      const mtbdd::id hi = unite(sets_dd_.hi(x, v), sets_dd_.hi(y, v));
      r = sets_dd_.make(v, lo, hi);
      limits_.nodes(sets_dd_.size(), "decision-diagram nodes in an automaton of G or F");
    }
    unite_memo_.insert(key, r);
    return r;
  }

  // The result state of a set, added when new.
  std::uint32_t state_of(std::uint32_t set) {
    if (state_of_set_[set] == none) {
      state_of_set_[set] = static_cast<std::uint32_t>(out_.size());
      set_of_state_.resize(out_.size() + 1, none);
      set_of_state_[out_.size()] = set;
      out_.delta.push_back(0);
      out_.accepting.push_back(accepts(set));
      limits_.states(out_.size(), "an automaton of G or F over its operand's");
    }
    return state_of_set_[set];
  }
  [[nodiscard]] bool accepts(std::uint32_t set) const {
    if (decided_ != none && set == decided_) return !always_;
    const auto& xs = sets_[set];
    const auto acc = [&](std::uint32_t q) { return a_.accepting[q] != 0; };
    return always_ ? std::all_of(xs.begin(), xs.end(), acc)
                   : std::any_of(xs.begin(), xs.end(), acc);
  }

  // A set-valued diagram moved into the result, leaves replaced by states.
  mtbdd::id place(mtbdd::id x) {
    if (mtbdd::is_leaf(x)) return mtbdd::leaf(state_of(mtbdd::value(x)));
    if (const std::uint32_t* hit = place_memo_.find(x)) return *hit;
    const mtbdd::id lo = place(sets_dd_.lo(x)), hi = place(sets_dd_.hi(x));
    const mtbdd::id r = out_.dd.make(sets_dd_.var(x), lo, hi);
    limits_.nodes(out_.dd.size(), "decision-diagram nodes in an automaton of G or F");
    place_memo_.insert(x, r);
    return r;
  }

  const symbolic_dfa& a_;
  bool always_;
  const budget& limits_;
  std::uint32_t neutral_ = none, deciding_ = none, decided_ = none;
  std::vector<std::vector<std::uint32_t>> sets_;
  std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, set_hash> index_;
  std::vector<std::uint32_t> state_of_set_;
  std::vector<std::uint32_t> set_of_state_{none};  // state 0 is no set
  mtbdd sets_dd_;                                  // leaves are set numbers
  symbolic_dfa out_;
  u64_map lift_memo_, unite_memo_, place_memo_;
};

[[nodiscard]] inline symbolic_dfa suffix_automaton(const symbolic_dfa& a, bool always,
                                                   const budget& limits) {
  return suffix_builder(a, always, limits).run();
}

}  // namespace ltldiff::ltlf::detail

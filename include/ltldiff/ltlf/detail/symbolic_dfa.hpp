// ltldiff/ltlf/detail/symbolic_dfa.hpp — DFAs whose transitions are shared multi-terminal
// decision diagrams, and what the construction does with them: product, minimise by signature
// refinement, number the states canonically. No step enumerates letters or guard minterms, so
// the alphabet's size costs only diagram nodes.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "ltldiff/ltlf/detail/budget.hpp"
#include "ltldiff/ltlf/detail/hash_table.hpp"
#include "ltldiff/ltlf/detail/mtbdd.hpp"

namespace ltldiff::ltlf::detail {

// State 0 is initial; delta[s] maps each letter to the successor of s (leaves are states).
struct symbolic_dfa {
  mtbdd dd;
  std::vector<mtbdd::id> delta;
  std::vector<char> accepting;
  [[nodiscard]] std::size_t size() const noexcept { return delta.size(); }
};

// A state number fits a leaf.
inline constexpr std::uint32_t max_symbolic_states = mtbdd::max_value;

// Does the minimal automaton accept nothing / every non-empty trace? (Minimal: one rejecting
// state, or an initial state whose every letter leads to an accepting sink.)
[[nodiscard]] inline bool accepts_nothing(const symbolic_dfa& a) noexcept {
  return a.size() == 1 && !a.accepting[0];
}
[[nodiscard]] inline bool accepts_everything(const symbolic_dfa& a) noexcept {
  return a.size() == 2 && a.delta[0] == mtbdd::leaf(1) && a.delta[1] == mtbdd::leaf(1) &&
         a.accepting[1];
}

// The reachable part of the product of a and b, accepting where both (`conjunction`) or
// either accepts. Pairs with a's or b's rejecting sink (for &) or accepting sink (for |) are one
// sink state: their future is decided.
class product_builder {
 public:
  product_builder(const symbolic_dfa& a, const symbolic_dfa& b, bool conjunction,
                  const budget& limits)
      : a_(a),
        b_(b),
        conjunction_(conjunction),
        limits_(limits),
        sink_a_(deciding_sink(a)),
        sink_b_(deciding_sink(b)) {
    // Products of constrained automata are mostly about as large as the larger operand.
    const std::size_t guess = std::max(a.dd.size(), b.dd.size());
    out_.dd.reserve(guess);
    memo_.reserve(guess);
    index_.reserve(std::max(a.size(), b.size()));
  }

  [[nodiscard]] symbolic_dfa run() {
    (void)state_of(0, 0);
    for (std::size_t i = 0; i < pairs_.size(); ++i) {
      const auto [sa, sb] = pairs_[i];
      if (i == sink_) {
        out_.delta.push_back(mtbdd::leaf(static_cast<std::uint32_t>(i)));
        out_.accepting.push_back(!conjunction_);
        continue;
      }
      out_.delta.push_back(apply(a_.delta[sa], b_.delta[sb]));
      out_.accepting.push_back(conjunction_ ? a_.accepting[sa] && b_.accepting[sb]
                                            : a_.accepting[sa] || b_.accepting[sb]);
    }
    return std::move(out_);
  }

 private:
  static constexpr std::uint32_t none = UINT32_MAX;

  [[nodiscard]] std::uint32_t deciding_sink(const symbolic_dfa& x) const noexcept {
    for (std::uint32_t s = 0; s < x.size(); ++s)
      if (x.delta[s] == mtbdd::leaf(s) && (x.accepting[s] != 0) != conjunction_) return s;
    return none;
  }

  std::uint32_t state_of(std::uint32_t sa, std::uint32_t sb) {
    if (sa == sink_a_ || sb == sink_b_) {
      if (sink_ == none) sink_ = add(sa, sb);
      return sink_;
    }
    const auto [at, fresh] =
        index_.insert(std::uint64_t{sa} << 32 | sb, static_cast<std::uint32_t>(pairs_.size()));
    if (fresh) (void)add(sa, sb);
    return at;
  }
  std::uint32_t add(std::uint32_t sa, std::uint32_t sb) {
    pairs_.emplace_back(sa, sb);
    limits_.states(pairs_.size(),
                   conjunction_ ? "a product of conjuncts" : "a product of disjuncts");
    if (pairs_.size() > max_symbolic_states)
      throw error::create("ltlf: a DFA product has more states than leaves can number (2^27)");
    return static_cast<std::uint32_t>(pairs_.size() - 1);
  }

  mtbdd::id apply(mtbdd::id x, mtbdd::id y) {
    const bool lx = mtbdd::is_leaf(x), ly = mtbdd::is_leaf(y);
    if (lx && mtbdd::value(x) == sink_a_) return mtbdd::leaf(state_of(sink_a_, 0));
    if (ly && mtbdd::value(y) == sink_b_) return mtbdd::leaf(state_of(0, sink_b_));
    if (lx && ly) return mtbdd::leaf(state_of(mtbdd::value(x), mtbdd::value(y)));
    const std::uint64_t key = std::uint64_t{x} << 28 | y;
    if (const std::uint32_t* hit = memo_.find(key)) return *hit;
    const std::uint32_t v = std::min(a_.dd.var(x), b_.dd.var(y));
    const mtbdd::id lo = apply(a_.dd.lo(x, v), b_.dd.lo(y, v));
    const mtbdd::id hi = apply(a_.dd.hi(x, v), b_.dd.hi(y, v));
    const mtbdd::id r = out_.dd.make(v, lo, hi);
    limits_.nodes(out_.dd.size(), conjunction_
                                      ? "decision-diagram nodes in a product of conjuncts"
                                      : "decision-diagram nodes in a product of disjuncts");
    memo_.insert(key, r);
    return r;
  }

  const symbolic_dfa& a_;
  const symbolic_dfa& b_;
  bool conjunction_;
  const budget& limits_;
  std::uint32_t sink_a_, sink_b_, sink_ = none;
  symbolic_dfa out_;
  u64_map index_;  // (state of a, state of b) → state of the product
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;
  u64_map memo_;  // (node of a, node of b) → node of the product
};

[[nodiscard]] inline symbolic_dfa product(const symbolic_dfa& a, const symbolic_dfa& b,
                                          bool conjunction, const budget& limits) {
  return product_builder(a, b, conjunction, limits).run();
}

// The minimal automaton of a (every state of a reachable). Moore's refinement on signatures: a
// state's signature is its block and its transition diagram with every leaf replaced by the
// leaf's block, built in a fresh store each round so that equal signatures are equal ids. The
// round that splits no block has built the quotient's transitions.
[[nodiscard]] inline symbolic_dfa minimise(const symbolic_dfa& a) {
  const std::size_t n = a.size();
  std::vector<std::uint32_t> block(n), next(n);
  std::uint32_t count = 0;
  {
    std::uint32_t number[2] = {UINT32_MAX, UINT32_MAX};
    for (std::size_t s = 0; s < n; ++s) {
      std::uint32_t& b = number[a.accepting[s] ? 1 : 0];
      if (b == UINT32_MAX) b = count++;
      block[s] = b;
    }
  }
  constexpr mtbdd::id unset = UINT32_MAX;
  std::vector<mtbdd::id> memo;
  std::vector<mtbdd::id> image(n);
  for (;;) {
    mtbdd round;
    round.reserve(a.dd.size());  // an image has at most the nodes of a
    memo.assign(a.dd.size(), unset);
    const auto remap = [&](const auto& self, mtbdd::id x) -> mtbdd::id {
      if (mtbdd::is_leaf(x)) return mtbdd::leaf(block[mtbdd::value(x)]);
      mtbdd::id& m = memo[x];
      if (m != unset) return m;
      const mtbdd::id lo = self(self, a.dd.lo(x)), hi = self(self, a.dd.hi(x));
      return memo[x] = round.make(a.dd.var(x), lo, hi);
    };
    u64_map signatures;
    signatures.reserve(n);
    std::uint32_t fresh = 0;
    for (std::size_t s = 0; s < n; ++s) {
      image[s] = remap(remap, a.delta[s]);
      const auto [b, added] = signatures.insert(std::uint64_t{block[s]} << 32 | image[s], fresh);
      fresh += added;
      next[s] = b;
    }
    if (fresh == count) {
      symbolic_dfa q;
      q.delta.assign(count, 0);
      q.accepting.assign(count, 0);
      for (std::size_t s = 0; s < n; ++s) {
        q.delta[block[s]] = image[s];
        q.accepting[block[s]] = a.accepting[s];
      }
      q.dd = std::move(round);
      return q;
    }
    block.swap(next);
    count = fresh;
  }
}

// a with its states numbered breadth-first from the initial one, each state's successors in
// the order of their first letters — letters read as words over the variables, variable 0 first
// and false before true — so that the numbering depends on the language alone. A state's
// successors in that order are its leaves in the order a false-branch-first walk of its diagram
// first meets them (a node met before holds no leaf not already met). The diagrams are copied
// into a store of their own, leaves renumbered.
[[nodiscard]] inline symbolic_dfa renumbered(const symbolic_dfa& a) {
  const std::size_t n = a.size();
  std::vector<std::uint32_t> number(n, UINT32_MAX);
  std::vector<std::uint32_t> order{0};
  number[0] = 0;
  std::vector<std::size_t> seen(a.dd.size(), SIZE_MAX);
  std::vector<mtbdd::id> stack;
  for (std::size_t i = 0; i < order.size(); ++i) {
    stack.assign(1, a.delta[order[i]]);
    while (!stack.empty()) {
      const mtbdd::id x = stack.back();
      stack.pop_back();
      if (mtbdd::is_leaf(x)) {
        const std::uint32_t t = mtbdd::value(x);
        if (number[t] == UINT32_MAX)
          number[t] = static_cast<std::uint32_t>(order.size()), order.push_back(t);
      } else if (seen[x] != i) {
        seen[x] = i;
        stack.push_back(a.dd.hi(x));
        stack.push_back(a.dd.lo(x));
      }
    }
  }
  symbolic_dfa out;
  out.dd.reserve(a.dd.size());
  std::vector<mtbdd::id> memo(a.dd.size(), UINT32_MAX);
  const auto copy = [&](const auto& self, mtbdd::id x) -> mtbdd::id {
    if (mtbdd::is_leaf(x)) return mtbdd::leaf(number[mtbdd::value(x)]);
    if (memo[x] != UINT32_MAX) return memo[x];
    const mtbdd::id lo = self(self, a.dd.lo(x)), hi = self(self, a.dd.hi(x));
    return memo[x] = out.dd.make(a.dd.var(x), lo, hi);
  };
  for (const std::uint32_t s : order) {
    out.delta.push_back(copy(copy, a.delta[s]));
    out.accepting.push_back(a.accepting[s]);
  }
  return out;
}

}  // namespace ltldiff::ltlf::detail

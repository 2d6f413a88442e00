// ltldiff/ltlf/trace.hpp — finite traces: T ≥ 1 steps, each a set of true propositions.
#pragma once

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_set>
#include <utility>
#include <vector>

#include "ltldiff/detail/join_names.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/detail/bits.hpp"

namespace ltldiff::ltlf {

namespace detail {

// The error for a formula atom that the data it meets (a trace, a task) does not provide.
[[nodiscard]] inline proposition_error missing_proposition(const std::string& name,
                                                           std::span<const std::string> props,
                                                           std::string_view whose = "the trace's") {
  std::string m = "formula proposition '" + name + "' is not among ";
  m.append(whose).append(" propositions ").append(ltldiff::detail::join_names(props));
  return proposition_error::create(m, name);
}

inline void check_propositions(std::span<const std::string> names) {
  std::unordered_set<std::string_view> seen;
  for (const std::string& n : names) {
    if (n.empty()) throw error::create("trace: empty proposition name");
    if (!seen.insert(n).second) throw error::create("trace: duplicate proposition '" + n + "'");
  }
}
}  // namespace detail

// Invariant: length() ≥ 1; proposition names are distinct and non-empty; one row of
// word_count(length) words per proposition in the layout of detail/bits.hpp.
class trace {
 public:
  // All propositions false at every step. Throws ltldiff::error for length 0 (an empty trace
  // has no LTLf verdict) or for empty or duplicate proposition names.
  trace(std::vector<std::string> propositions, std::size_t length)
      : propositions_(std::move(propositions)), length_(length) {
    if (length_ == 0)
      throw error::create("trace: an empty trace has no verdict (need at least 1 step)");
    detail::check_propositions(propositions_);
    words_.assign(propositions_.size() * detail::word_count(length_), 0);
  }

  [[nodiscard]] std::size_t length() const noexcept { return length_; }
  [[nodiscard]] const std::vector<std::string>& propositions() const noexcept {
    return propositions_;
  }
  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const noexcept {
    auto it = std::find(propositions_.begin(), propositions_.end(), name);
    if (it == propositions_.end()) return std::nullopt;
    return static_cast<std::size_t>(it - propositions_.begin());
  }

  // Preconditions: prop < propositions().size(), step < length().
  [[nodiscard]] bool get(std::size_t prop, std::size_t step) const noexcept {
    assert(prop < propositions_.size() && step < length_);
    return (row(prop)[step / detail::word_bits] & detail::step_bit(step)) != 0;
  }
  void set(std::size_t prop, std::size_t step, bool value = true) noexcept {
    assert(prop < propositions_.size() && step < length_);
    detail::word& w = words_[prop * detail::word_count(length_) + step / detail::word_bits];
    w = value ? (w | detail::step_bit(step)) : (w & ~detail::step_bit(step));
  }

  // The packed bits of one proposition, 64 steps a word (layout: detail/bits.hpp).
  [[nodiscard]] std::span<const std::uint64_t> row(std::size_t prop) const noexcept {
    const std::size_t n = detail::word_count(length_);
    return {words_.data() + prop * n, n};
  }

  friend bool operator==(const trace&, const trace&) = default;

 private:
  std::vector<std::string> propositions_;
  std::size_t length_;
  std::vector<detail::word> words_;
};

// Many traces over one proposition list, transposed for the batch evaluator: one word holds
// one step of one proposition for 64 traces ("lanes"). Traces may have different lengths;
// lanes are grouped by length internally so a group only runs as long as its longest trace.
class trace_batch {
 public:
  static constexpr std::size_t lanes_per_group = 64;

  // All propositions false. Every length must be ≥ 1.
  trace_batch(std::vector<std::string> propositions, std::vector<std::size_t> lengths)
      : propositions_(std::move(propositions)), lengths_(std::move(lengths)) {
    detail::check_propositions(propositions_);
    for (std::size_t i = 0; i < lengths_.size(); ++i)
      if (lengths_[i] == 0)
        throw error::create("trace batch: trace " + std::to_string(i) +
                            " is empty (an empty trace has no verdict)");
    // Longest first, so each group of 64 lanes holds traces of similar length.
    order_.resize(lengths_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
    std::stable_sort(order_.begin(), order_.end(),
                     [&](std::size_t a, std::size_t b) { return lengths_[a] > lengths_[b]; });
    slot_.resize(order_.size());
    for (std::size_t s = 0; s < order_.size(); ++s) slot_[order_[s]] = s;
    const std::size_t groups = (lengths_.size() + lanes_per_group - 1) / lanes_per_group;
    group_offset_.assign(groups + 1, 0);
    for (std::size_t g = 0; g < groups; ++g)
      group_offset_[g + 1] = group_offset_[g] + group_length(g) * propositions_.size();
    words_.assign(group_offset_.back(), 0);
  }

  // Copies traces that all share the first trace's proposition list (same names, same order).
  explicit trace_batch(std::span<const trace> traces)
      : trace_batch(traces.empty() ? std::vector<std::string>{} : traces[0].propositions(),
                    lengths_of(traces)) {
    for (std::size_t i = 0; i < traces.size(); ++i) {
      if (traces[i].propositions() != propositions_)
        throw error::create("trace batch: trace " + std::to_string(i) + " has propositions " +
                            ltldiff::detail::join_names(traces[i].propositions()) +
                            ", trace 0 has " + ltldiff::detail::join_names(propositions_));
      for (std::size_t p = 0; p < propositions_.size(); ++p)
        for (std::size_t t = 0; t < traces[i].length(); ++t)
          if (traces[i].get(p, t)) set(i, p, t);
    }
  }

  [[nodiscard]] std::size_t size() const noexcept { return lengths_.size(); }
  [[nodiscard]] std::size_t length(std::size_t lane) const noexcept { return lengths_[lane]; }
  [[nodiscard]] const std::vector<std::string>& propositions() const noexcept {
    return propositions_;
  }

  // Preconditions: lane < size(), prop < propositions().size(), step < length(lane).
  void set(std::size_t lane, std::size_t prop, std::size_t step, bool value = true) noexcept {
    assert(lane < size() && prop < propositions_.size() && step < lengths_[lane]);
    const std::size_t s = slot_[lane];
    detail::word& w = step_words(s / lanes_per_group, prop)[step];
    const detail::word bit = detail::word{1} << (s % lanes_per_group);
    w = value ? (w | bit) : (w & ~bit);
  }
  [[nodiscard]] bool get(std::size_t lane, std::size_t prop, std::size_t step) const noexcept {
    assert(lane < size() && prop < propositions_.size() && step < lengths_[lane]);
    const std::size_t s = slot_[lane];
    return (step_words(s / lanes_per_group, prop)[step] >> (s % lanes_per_group)) & 1u;
  }

  // Internal layout, used by the evaluator: groups of 64 slots (lanes sorted by length).
  [[nodiscard]] std::size_t group_count() const noexcept { return group_offset_.size() - 1; }
  [[nodiscard]] std::size_t group_length(std::size_t g) const noexcept {
    return lengths_.empty() ? 0 : lengths_[order_[g * lanes_per_group]];
  }
  [[nodiscard]] std::size_t lane_of_slot(std::size_t slot) const noexcept { return order_[slot]; }
  // Step t of proposition `prop` in group g: one word, bit s % 64 for slot s.
  [[nodiscard]] std::span<const std::uint64_t> step_words(std::size_t g,
                                                          std::size_t prop) const noexcept {
    const std::size_t n = group_length(g);
    return {words_.data() + group_offset_[g] + prop * n, n};
  }

 private:
  [[nodiscard]] std::span<detail::word> step_words(std::size_t g, std::size_t prop) noexcept {
    const std::size_t n = group_length(g);
    return {words_.data() + group_offset_[g] + prop * n, n};
  }
  [[nodiscard]] static std::vector<std::size_t> lengths_of(std::span<const trace> traces) {
    std::vector<std::size_t> l;
    for (const trace& t : traces) l.push_back(t.length());
    return l;
  }

  std::vector<std::string> propositions_;
  std::vector<std::size_t> lengths_;       // per lane, as given
  std::vector<std::size_t> order_;         // slot → lane, longest first
  std::vector<std::size_t> slot_;          // lane → slot
  std::vector<std::size_t> group_offset_;  // word offset of each group, plus the end
  std::vector<detail::word> words_;
};

}  // namespace ltldiff::ltlf

// ltldiff/ltlf/naive.hpp — the reference evaluator: one step at a time, written for clarity.
// Used as the oracle of the tests and the baseline of the benchmarks; use `evaluator` for work.
#pragma once

#include <cstddef>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/program.hpp"
#include "ltldiff/ltlf/trace.hpp"

namespace ltldiff::ltlf {

// Recursion depth the naive evaluator accepts; deeper formulas throw ltldiff::error rather
// than risk the stack. (The bit-parallel evaluator has no such limit.)
inline constexpr std::uint32_t naive_max_depth = 2000;

namespace detail {

class naive_evaluator {
 public:
  // `column`: the trace column of each atom (by store index) that f mentions.
  naive_evaluator(const trace& tr, std::unordered_map<std::uint32_t, std::size_t> column)
      : trace_(tr), column_(std::move(column)) {}

  // sat(f)[t] is true when the suffix of the trace from step t satisfies f.
  const std::vector<bool>& sat(formula f) {
    if (auto it = memo_.find(f.id()); it != memo_.end()) return it->second;
    const std::size_t T = trace_.length();
    std::vector<bool> v(T);
    const auto last = [T](std::size_t t) { return t + 1 == T; };
    switch (f.kind()) {
      case op::true_:
        v.assign(T, true);
        break;
      case op::false_:
        break;
      case op::atom: {
        const std::size_t column = column_.at(f.atom_index());
        for (std::size_t t = 0; t < T; ++t) v[t] = trace_.get(column, t);
        break;
      }
      case op::not_: {
        const auto& a = sat(f[0]);
        for (std::size_t t = 0; t < T; ++t) v[t] = !a[t];
        break;
      }
      case op::next: {  // strong: false at the last step
        const auto& a = sat(f[0]);
        for (std::size_t t = 0; t < T; ++t) v[t] = !last(t) && a[t + 1];
        break;
      }
      case op::weak_next: {  // weak: true at the last step
        const auto& a = sat(f[0]);
        for (std::size_t t = 0; t < T; ++t) v[t] = last(t) || a[t + 1];
        break;
      }
      case op::eventually: {
        const auto& a = sat(f[0]);
        for (std::size_t t = T; t-- > 0;) v[t] = a[t] || (!last(t) && v[t + 1]);
        break;
      }
      case op::always: {
        const auto& a = sat(f[0]);
        for (std::size_t t = T; t-- > 0;) v[t] = a[t] && (last(t) || v[t + 1]);
        break;
      }
      case op::until: {
        const auto &a = sat(f[0]), &b = sat(f[1]);
        for (std::size_t t = T; t-- > 0;) v[t] = b[t] || (a[t] && !last(t) && v[t + 1]);
        break;
      }
      case op::weak_until: {
        const auto &a = sat(f[0]), &b = sat(f[1]);
        for (std::size_t t = T; t-- > 0;) v[t] = b[t] || (a[t] && (last(t) || v[t + 1]));
        break;
      }
      case op::release: {
        const auto &a = sat(f[0]), &b = sat(f[1]);
        for (std::size_t t = T; t-- > 0;) v[t] = b[t] && (a[t] || last(t) || v[t + 1]);
        break;
      }
      case op::and_: {
        const auto &a = sat(f[0]), &b = sat(f[1]);
        for (std::size_t t = 0; t < T; ++t) v[t] = a[t] && b[t];
        break;
      }
      case op::or_: {
        const auto &a = sat(f[0]), &b = sat(f[1]);
        for (std::size_t t = 0; t < T; ++t) v[t] = a[t] || b[t];
        break;
      }
      case op::implies: {
        const auto &a = sat(f[0]), &b = sat(f[1]);
        for (std::size_t t = 0; t < T; ++t) v[t] = !a[t] || b[t];
        break;
      }
      case op::equiv: {
        const auto &a = sat(f[0]), &b = sat(f[1]);
        for (std::size_t t = 0; t < T; ++t) v[t] = a[t] == b[t];
        break;
      }
    }
    return memo_.emplace(f.id(), std::move(v)).first->second;
  }

 private:
  const trace& trace_;
  std::unordered_map<std::uint32_t, std::size_t> column_;
  std::unordered_map<std::uint32_t, std::vector<bool>> memo_;
};

}  // namespace detail

// Verdict at every step, by the textbook backward recursions over std::vector<bool>.
template <class Atom>
[[nodiscard]] std::vector<bool> naive_holds_at_each_step(const basic_formula_store<Atom>& store,
                                                         formula f, const trace& tr) {
  if (f.depth() > naive_max_depth)
    throw error::create("naive evaluator: formula depth " + std::to_string(f.depth()) +
                        " exceeds its limit of " + std::to_string(naive_max_depth));
  return detail::naive_evaluator(tr, detail::atom_columns(store, f, tr.propositions())).sat(f);
}

template <class Atom>
[[nodiscard]] bool naive_holds(const basic_formula_store<Atom>& store, formula f, const trace& tr) {
  return naive_holds_at_each_step(store, f, tr)[0];
}

}  // namespace ltldiff::ltlf

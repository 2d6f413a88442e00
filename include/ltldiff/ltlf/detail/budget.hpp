// ltldiff/ltlf/detail/budget.hpp — the resource limits of DFA construction (dfa_options) and the
// error for exceeding one (budget_error). Both are public, documented with to_dfa in dfa.hpp;
// they live here so that the construction in detail/ can check them.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <utility>

#include "ltldiff/error.hpp"

namespace ltldiff::ltlf {

// How much work to_dfa may do. A construction that would need more throws budget_error
// instead of exhausting memory; raise a limit to go further.
struct dfa_options {
  // States of any automaton built on the way: a conjunct's automaton before minimising, an
  // intermediate product, the result.
  std::size_t max_states = 1'000'000;
  // Decision-diagram nodes of the transitions of any automaton built on the way, and of the
  // progression steps: what memory grows with when guards are complex (about 100 bytes each
  // at worst, with their tables). The result's explicit edges are written out per state when
  // asked for (dfa::edges) and count against neither limit.
  std::size_t max_nodes = 16'000'000;
};

// A DFA construction that exceeded a dfa_options limit. what() names the limit, its value, the
// count reached, where, and the formula (abbreviated): "ltlf: DFA construction exceeded
// max_states = 1000 (1001 states in a product of conjuncts) for 'F p1 & G(p1 -> F p2) & ...'".
class budget_error : public error {
 public:
  [[nodiscard]] static budget_error create(std::string_view limit_name, std::size_t limit,
                                           std::size_t reached, std::string_view counted,
                                           std::string_view formula) {
    std::string m = "ltlf: DFA construction exceeded ";
    m.append(limit_name).append(" = ").append(std::to_string(limit)).append(" (");
    m.append(std::to_string(reached)).append(" ").append(counted).append(") for '");
    m.append(formula).append("'");
    return budget_error(m, std::string(limit_name), limit, reached);
  }
  // "max_states" or "max_nodes".
  [[nodiscard]] const std::string& limit_name() const noexcept { return limit_name_; }
  [[nodiscard]] std::size_t limit() const noexcept { return limit_; }
  [[nodiscard]] std::size_t reached() const noexcept { return reached_; }

 private:
  budget_error(const std::string& message, std::string limit_name, std::size_t limit,
               std::size_t reached)
      : error(message), limit_name_(std::move(limit_name)), limit_(limit), reached_(reached) {}
  std::string limit_name_;
  std::size_t limit_;
  std::size_t reached_;
};

namespace detail {

// The limits of one construction, and how to name its formula when one is exceeded (printed
// only then).
class budget {
 public:
  budget(dfa_options options, std::function<std::string()> formula_text)
      : options_(options), formula_text_(std::move(formula_text)) {}

  // n states in `where` ("a product of conjuncts").
  void states(std::size_t n, std::string_view where) const {
    if (n > options_.max_states)
      exceeded("max_states", options_.max_states, n, "states in " + std::string(where));
  }
  // n of `what` ("decision-diagram nodes in a product of conjuncts").
  void nodes(std::size_t n, std::string_view what) const {
    if (n > options_.max_nodes) exceeded("max_nodes", options_.max_nodes, n, std::string(what));
  }
  [[nodiscard]] const dfa_options& options() const noexcept { return options_; }
  // The same formula under other limits.
  [[nodiscard]] budget with(dfa_options options) const { return budget(options, formula_text_); }

 private:
  [[noreturn]] void exceeded(std::string_view name, std::size_t limit, std::size_t n,
                             const std::string& counted) const {
    std::string text = formula_text_ ? formula_text_() : std::string("?");
    // At most 60 bytes of the formula, not cutting a UTF-8 sequence.
    if (text.size() > 60) {
      std::size_t cut = 57;
      while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0u) == 0x80u) --cut;
      text.resize(cut);
      text += "...";
    }
    throw budget_error::create(name, limit, n, counted, text);
  }

  dfa_options options_;
  std::function<std::string()> formula_text_;
};

}  // namespace detail
}  // namespace ltldiff::ltlf

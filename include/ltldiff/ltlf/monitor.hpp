// ltldiff/ltlf/monitor.hpp — online monitoring with RV-LTL's four verdicts for LTLf prefixes:
// from the minimal DFA (exact, O(1) per step after construction), or by formula progression
// (no automaton).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "ltldiff/ltlf/detail/progression.hpp"
#include "ltldiff/ltlf/dfa.hpp"

namespace ltldiff::ltlf {

enum class verdict {
  satisfied,             // permanently: every continuation, and stopping now, satisfies
  violated,              // permanently: no continuation satisfies
  presumably_satisfied,  // the prefix as it stands satisfies; a continuation could change it
  presumably_violated,   // the prefix as it stands violates; a continuation could change it
};

[[nodiscard]] constexpr std::string_view to_string(verdict v) noexcept {
  switch (v) {
    case verdict::satisfied:
      return "satisfied";
    case verdict::violated:
      return "violated";
    case verdict::presumably_satisfied:
      return "presumably-satisfied";
    default:
      return "presumably-violated";
  }
}

// Reads one letter per step and reports the verdict of the prefix read so far.
class dfa_monitor {
 public:
  explicit dfa_monitor(dfa automaton) : dfa_(std::move(automaton)) {
    // live[s]: an accepting state is reachable (in ≥ 0 steps); safe[s]: only accepting states
    // are reachable. Fixed points over the edges.
    const std::size_t n = dfa_.size();
    live_.assign(n, false);
    safe_.assign(n, true);
    for (std::size_t s = 0; s < n; ++s) live_[s] = dfa_.accepting(s), safe_[s] = dfa_.accepting(s);
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t s = 0; s < n; ++s)
        for (const auto& e : dfa_.edges(s)) {
          if (live_[e.target] && !live_[s]) live_[s] = true, changed = true;
          if (!safe_[e.target] && safe_[s]) safe_[s] = false, changed = true;
        }
    }
  }

  verdict step(std::uint64_t letter) noexcept {
    state_ = dfa_.next(state_, letter);
    return current();
  }
  [[nodiscard]] verdict current() const noexcept { return at(state_); }
  // The verdict of any prefix that leads the automaton to state s (for look-ahead from a state
  // kept elsewhere, as the shielded rollout does).
  [[nodiscard]] verdict at(std::size_t s) const noexcept {
    if (safe_[s]) return verdict::satisfied;
    if (!live_[s]) return verdict::violated;
    return dfa_.accepting(s) ? verdict::presumably_satisfied : verdict::presumably_violated;
  }
  void reset() noexcept { state_ = 0; }
  [[nodiscard]] const dfa& automaton() const noexcept { return dfa_; }

  // The verdict after every step of a trace.
  [[nodiscard]] std::vector<verdict> run(const trace& tr) {
    reset();
    std::vector<verdict> out;
    for (std::uint64_t l : dfa_.letters(tr)) out.push_back(step(l));
    return out;
  }

 private:
  dfa dfa_;
  std::vector<bool> live_, safe_;
  std::size_t state_ = 0;
};

// Progression: keeps the obligation on the rest of the trace as a formula and rewrites it at
// every step. Permanence is reported when the obligation simplifies to true or false; an
// obligation that is unsatisfiable or valid without simplifying to a constant stays
// "presumably" (the DFA monitor decides those too).
template <class Atom>
class progression_monitor {
 public:
  progression_monitor(basic_formula_store<Atom>& store, formula f,
                      const std::vector<std::string>& atoms)
      : prog_(store, detail::alphabet_vars(store, atoms)),
        start_(prog_.canonical(prog_.nnf(f))),
        now_(start_) {}

  verdict step(std::uint64_t letter) {
    const bool ends_ok = prog_.last(now_, letter);
    now_ = prog_.canonical(prog_.prog(now_, letter));
    if (now_ == prog_.tt() && ends_ok) return verdict::satisfied;
    if (now_ == prog_.ff() && !ends_ok) return verdict::violated;
    return ends_ok ? verdict::presumably_satisfied : verdict::presumably_violated;
  }
  void reset() noexcept { now_ = start_; }
  [[nodiscard]] formula obligation() const noexcept { return now_; }

 private:
  detail::progression<Atom> prog_;
  formula start_, now_;
};

}  // namespace ltldiff::ltlf

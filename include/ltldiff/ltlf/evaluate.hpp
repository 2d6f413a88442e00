// ltldiff/ltlf/evaluate.hpp — LTLf verdicts on finite traces: bit-parallel (64 steps per word)
// and batched (64 traces per word). Semantics: De Giacomo & Vardi 2013, see docs/ltlf.md.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "ltldiff/ltlf/detail/bits.hpp"
#include "ltldiff/ltlf/detail/kernels.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/program.hpp"
#include "ltldiff/ltlf/trace.hpp"

namespace ltldiff::ltlf {

// Evaluates one formula on many traces. Keeps its scratch buffers between calls (no
// allocation once warm) and remembers the last proposition list it bound, so checking many
// traces over the same propositions costs no name lookups. Not thread-safe: use one per thread.
class evaluator {
 public:
  explicit evaluator(program p) : program_(std::move(p)) {}
  template <class Atom>
  evaluator(const basic_formula_store<Atom>& store, formula f) : evaluator(program(store, f)) {}

  // Verdict at step 0: does the trace satisfy the formula? Throws proposition_error if the
  // formula names a proposition the trace lacks.
  [[nodiscard]] bool holds(const trace& tr) {
    return detail::run_bitparallel(program_.code(), binding_.columns(program_, tr.propositions()),
                                   tr, scratch_, next_, carry_, nullptr);
  }

  // Verdict at every step t: does the suffix of the trace from t satisfy the formula?
  [[nodiscard]] std::vector<bool> holds_at_each_step(const trace& tr) {
    const auto& columns = binding_.columns(program_, tr.propositions());
    std::vector<detail::word> words;
    (void)detail::run_bitparallel(program_.code(), columns, tr, scratch_, next_, carry_, &words);
    std::vector<bool> out(tr.length());
    for (std::size_t t = 0; t < out.size(); ++t)
      out[t] = (words[t / detail::word_bits] & detail::step_bit(t)) != 0;
    return out;
  }

  // Verdict at step 0 of every trace of the batch, indexed like the batch's lanes.
  [[nodiscard]] std::vector<bool> holds(const trace_batch& batch) {
    return detail::run_batch(program_.code(), binding_.columns(program_, batch.propositions()),
                             batch, scratch_, next_, carry_);
  }

  [[nodiscard]] const program& code() const noexcept { return program_; }

 private:
  program program_;
  detail::binding_cache binding_;
  std::vector<detail::word> scratch_, next_, carry_;
};

// One-shot helpers.
template <class Atom>
[[nodiscard]] bool holds(const basic_formula_store<Atom>& store, formula f, const trace& tr) {
  return evaluator(store, f).holds(tr);
}
template <class Atom>
[[nodiscard]] std::vector<bool> holds_at_each_step(const basic_formula_store<Atom>& store,
                                                   formula f, const trace& tr) {
  return evaluator(store, f).holds_at_each_step(tr);
}

}  // namespace ltldiff::ltlf

// Fuzz the formula parser. Every accepted input must print and re-parse to the same formula
// (both printing modes), and the bit-parallel and naive evaluators must agree on it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "ltldiff/ltlf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace lf = ltldiff::ltlf;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lf::formula_store store;
  lf::formula f;
  try {
    f = lf::parse(store, text);
  } catch (const ltldiff::parse_error& e) {
    if (e.byte() > size) std::abort();
    return 0;
  }
  for (bool full : {false, true})
    if (lf::parse(store, lf::to_string(store, f, {.full_parens = full})) != f) std::abort();
  // Evaluate on a trace over the formula's atoms, derived from the input bytes.
  lf::evaluator ev(store, f);
  const auto& atoms = ev.code().atoms();
  const std::size_t T = 1 + size % 70;
  lf::trace tr(atoms, T);
  for (std::size_t p = 0; p < atoms.size(); ++p)
    for (std::size_t t = 0; t < T; ++t)
      if ((data[(p * 31 + t) % size] >> (t % 8)) & 1u) tr.set(p, t);
  if (f.depth() <= lf::naive_max_depth &&
      ev.holds_at_each_step(tr) != lf::naive_holds_at_each_step(store, f, tr))
    std::abort();
  return 0;
}

// Fuzz the CSV trace reader. Every accepted trace must survive the compact notation round trip.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "ltldiff/ltlf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace lf = ltldiff::ltlf;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const lf::trace tr = lf::parse_trace_csv(text, "fuzz.csv");
    if (tr.length() == 0) std::abort();
    if (lf::parse_trace_string(lf::to_string(tr), tr.propositions()) != tr) std::abort();
  } catch (const ltldiff::trace_error& e) {
    if (e.line() == 0 || e.column() == 0) std::abort();
  }
  return 0;
}

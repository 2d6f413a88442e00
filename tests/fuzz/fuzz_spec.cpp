// Fuzz the specification reader on model-like answers: extraction, then validation. Every
// accepted specification must survive to_json and parse back to the same resolved formula.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "ltldiff/spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sp = ltldiff::spec;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const sp::extracted_json ex = sp::extract_json_object(text);
  if (!ex.ok()) return 0;
  try {
    sp::task_spec s = sp::task_spec::parse(ex.json, "fuzz");
    const sp::task_spec t = sp::task_spec::parse(s.to_json(), "fuzz-again");
    if (t.formula_string() != s.formula_string() || t.propositions() != s.propositions())
      std::abort();
    try {
      (void)s.embedding();
    } catch (const ltldiff::dimension_error&) {
    }
  } catch (const ltldiff::spec_error& e) {
    if (e.line() == 0 || e.column() == 0) std::abort();
  }
  return 0;
}

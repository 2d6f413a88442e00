// Fuzz the safetensors reader. Every accepted file must survive to_bytes and parse back to the
// same tensors and metadata; every refused one must be a format_error naming the source and,
// when it has a byte, one inside the input.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ltldiff/nn/safetensors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace nn = ltldiff::nn;
  const std::span<const unsigned char> input(data, size);
  nn::safetensors st;
  try {
    st = nn::parse_safetensors(input, "fuzz.safetensors");
  } catch (const ltldiff::format_error& e) {
    if (e.source() != "fuzz.safetensors") __builtin_trap();
    if (e.byte() != ltldiff::format_error::npos && e.byte() > size) __builtin_trap();
    return 0;
  }
  try {
    const std::vector<unsigned char> bytes = nn::to_bytes(st);
    const nn::safetensors again = nn::parse_safetensors(bytes, "fuzz-again");
    if (again.tensors() != st.tensors() || again.metadata() != st.metadata()) __builtin_trap();
    // The writer's layout is canonical: writing what it wrote changes nothing.
    if (nn::to_bytes(again) != bytes) __builtin_trap();
  } catch (const ltldiff::error&) {
    __builtin_trap();  // an accepted file must always be writable and readable again
  }
  return 0;
}

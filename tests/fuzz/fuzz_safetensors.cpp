// Fuzz the safetensors reader. Every accepted file must survive to_bytes and parse back to the
// same tensors and metadata; every refused one must be a format_error naming the source and,
// when it has a byte, one inside the input. Accepted files then go through the model loaders,
// which must refuse anything inconsistent with an ltldiff::error (and never allocate a network
// the file does not hold: ASan's allocation limit would report it).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ltldiff/diffusion/io.hpp"
#include "ltldiff/nn/mlp_io.hpp"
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
  for (const char* prefix : {"", "pi."}) {
    try {
      ltldiff::nn::mlp_config c = nn::read_mlp_config(st, prefix);
      if (c.widths.size() >= 2) {
        nn::check_tensors<float>(st, c, prefix);
        nn::mlp<float> net(c);
        nn::get(st, net, prefix);
      }
    } catch (const ltldiff::error&) {
    }
    try {
      (void)ltldiff::diffusion::get_denoiser<float>(st, prefix);
    } catch (const ltldiff::error&) {
    }
    try {
      (void)ltldiff::diffusion::get_regressor<float>(st, prefix);
    } catch (const ltldiff::error&) {
    }
  }
  return 0;
}

// Fuzz the .npy reader. Every refused input must be a format_error naming the source; every
// accepted array must be written back by npy_bytes to bytes that parse to the same shape and
// values, and whose own writing is unchanged (the writer's layout is canonical).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "ltldiff/detail/npy.hpp"

namespace {

template <class T>
void check(std::string_view input) {
  namespace d = ltldiff::detail;
  d::npy_array<T> a;
  try {
    a = d::parse_npy<T>(input, "fuzz.npy");
  } catch (const ltldiff::format_error& e) {
    if (e.source() != "fuzz.npy") __builtin_trap();
    return;
  }
  const std::string bytes = d::npy_bytes<T>(a.values, a.shape);
  const d::npy_array<T> again = d::parse_npy<T>(bytes, "fuzz-again.npy");
  if (again.shape != a.shape || again.values.size() != a.values.size()) __builtin_trap();
  if (!a.values.empty() &&
      std::memcmp(again.values.data(), a.values.data(), a.values.size() * sizeof(T)) != 0)
    __builtin_trap();
  if (d::npy_bytes<T>(again.values, again.shape) != bytes) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  check<double>(input);
  check<float>(input);
  check<std::uint8_t>(input);
  return 0;
}

// tools/common/number.hpp — the one number reader of the command-line tool and the examples:
// a whole string as a number of type T within [min, max], and how to say what was expected.
#pragma once

#include <charconv>
#include <cmath>
#include <concepts>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace ltldiff::tools {

template <class T>
concept number = std::integral<T> || std::floating_point<T>;

// The whole of `text` as a T in [min, max] (NaN never), or nothing.
template <number T>
[[nodiscard]] std::optional<T> parse_number(std::string_view text,
                                            T min = std::numeric_limits<T>::lowest(),
                                            T max = std::numeric_limits<T>::max()) {
  T v{};
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || p != end || !(v >= min && v <= max)) return {};
  return v;
}

// The shortest text that reads back to the same value of its type.
template <number T>
[[nodiscard]] std::string format_number(T v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// "a whole number from 1 to 100", "a number ≥ 0", "a number": what parse_number(min, max) takes.
template <number T>
[[nodiscard]] std::string describe_number(T min = std::numeric_limits<T>::lowest(),
                                          T max = std::numeric_limits<T>::max()) {
  std::string m = std::floating_point<T> ? "a number" : "a whole number";
  const bool below = min != std::numeric_limits<T>::lowest();
  const bool above = max != std::numeric_limits<T>::max();
  if (below && above) m += " from " + format_number(min) + " to " + format_number(max);
  else if (below) m += " ≥ " + format_number(min);
  else if (above) m += " ≤ " + format_number(max);
  return m;
}

}  // namespace ltldiff::tools

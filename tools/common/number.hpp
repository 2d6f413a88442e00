// tools/common/number.hpp — the one number reader of the command-line tool and the examples:
// a whole string as a number of type T within [min, max], and how to say what was expected.
#pragma once

#include <charconv>
#include <concepts>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace ltldiff::tools {

template <class T>
concept number = (std::integral<T> && !std::same_as<T, bool>) || std::floating_point<T>;

// The widest bounds: every value of T, the infinities included.
template <number T>
inline constexpr T lowest_number = std::numeric_limits<T>::has_infinity
                                       ? -std::numeric_limits<T>::infinity()
                                       : std::numeric_limits<T>::lowest();
template <number T>
inline constexpr T highest_number = std::numeric_limits<T>::has_infinity
                                        ? std::numeric_limits<T>::infinity()
                                        : std::numeric_limits<T>::max();

// The whole of `text` as a T in [min, max] (NaN never; "inf" and "-inf" when the bounds allow
// them), or nothing.
template <number T>
[[nodiscard]] std::optional<T> parse_number(std::string_view text, T min = lowest_number<T>,
                                            T max = highest_number<T>) {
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
[[nodiscard]] std::string describe_number(T min = lowest_number<T>, T max = highest_number<T>) {
  std::string m = std::floating_point<T> ? "a number" : "a whole number";
  const bool below = min != lowest_number<T>;
  const bool above = max != highest_number<T>;
  if (below && above)
    m += " from " + format_number(min) + " to " + format_number(max);
  else if (below)
    m += " ≥ " + format_number(min);
  else if (above)
    m += " ≤ " + format_number(max);
  return m;
}

}  // namespace ltldiff::tools

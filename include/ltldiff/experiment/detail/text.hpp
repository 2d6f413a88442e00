// ltldiff/experiment/detail/text.hpp — the numbers of the result tables and charts as text:
// fixed decimals whatever the locale, and percentages rounded half up.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

namespace ltldiff::experiment::detail {

// x with `decimals` (0 to 6) decimals: "12.3". std::to_chars ignores the locale; a value that
// rounds to zero from below is written "0.0", not "-0.0". Non-finite values are written "–".
[[nodiscard]] inline std::string fixed(double x, int decimals) {
  if (!std::isfinite(x)) return "–";
  char buffer[330];  // 309 integer digits, sign, point, decimals
  const auto r =
      std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::fixed, decimals);
  std::string text(buffer, r.ptr);
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

// 100 · s / n rounded half up, in integers so that 1 / 8 gives 13 (12.5 as a double product
// may land on either side). n > 0.
[[nodiscard]] constexpr std::size_t percent(std::size_t s, std::size_t n) noexcept {
  return (200 * s + n) / (2 * n);
}

// x ≥ 0 rounded half up. The tolerance takes a mean whose exact value is a tie (47.5 from
// 63 % and 32 %) to the tie's upper side even when the double sum landed just below it; means
// of rates with fewer than 10⁴ episodes are never that close to a tie otherwise.
[[nodiscard]] inline long round_half_up(double x) {
  return static_cast<long>(std::floor(x + 0.5 + 1e-9));
}

}  // namespace ltldiff::experiment::detail

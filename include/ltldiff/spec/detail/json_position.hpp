// ltldiff/spec/detail/json_position.hpp — where a field of a JSON object sits in its text,
// for error messages (nlohmann::json keeps no positions).
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace ltldiff::spec::detail {

struct text_position {
  std::size_t line = 1;
  std::size_t column = 1;
};

[[nodiscard]] inline text_position position_of(std::string_view text, std::size_t offset) noexcept {
  text_position p;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n')
      ++p.line, p.column = 1;
    else if ((static_cast<unsigned char>(text[i]) & 0xC0u) != 0x80u)
      ++p.column;
  }
  return p;
}

[[nodiscard]] inline std::size_t skip_space(std::string_view t, std::size_t i) noexcept {
  while (i < t.size() && (t[i] == ' ' || t[i] == '\t' || t[i] == '\n' || t[i] == '\r')) ++i;
  return i;
}

// End of the JSON value starting at i (strings, arrays, objects, literals); tolerant of
// malformed input (stops at the end of the text).
[[nodiscard]] inline std::size_t skip_value(std::string_view t, std::size_t i) noexcept {
  i = skip_space(t, i);
  if (i >= t.size()) return i;
  if (t[i] == '"') {
    for (++i; i < t.size() && t[i] != '"'; ++i)
      if (t[i] == '\\') ++i;
    return i + 1;
  }
  if (t[i] == '{' || t[i] == '[') {
    int depth = 0;
    for (; i < t.size(); ++i) {
      if (t[i] == '"') {
        i = skip_value(t, i) - 1;
      } else if (t[i] == '{' || t[i] == '[') {
        ++depth;
      } else if (t[i] == '}' || t[i] == ']') {
        if (--depth == 0) return i + 1;
      }
    }
    return i;
  }
  while (i < t.size() && t[i] != ',' && t[i] != '}' && t[i] != ']') ++i;
  return i;
}

inline constexpr std::size_t whole_value = static_cast<std::size_t>(-1);

// Offset of the value of top-level `key` in the object that starts at `object` (or of its
// element-th element if that value is an array and `element` is not whole_value).
[[nodiscard]] inline std::optional<std::size_t> field_offset(std::string_view t, std::size_t object,
                                                             std::string_view key,
                                                             std::size_t element = whole_value) {
  std::size_t i = skip_space(t, object);
  if (i >= t.size() || t[i] != '{') return std::nullopt;
  for (++i;;) {
    i = skip_space(t, i);
    if (i >= t.size() || t[i] != '"') return std::nullopt;
    const std::size_t key_end = skip_value(t, i);
    const bool match = t.substr(i + 1, key_end - i - 2) == key;
    i = skip_space(t, key_end);
    if (i >= t.size() || t[i] != ':') return std::nullopt;
    i = skip_space(t, i + 1);
    if (match) {
      if (element == whole_value) return i;
      if (t[i] != '[') return i;
      std::size_t j = i + 1;
      for (std::size_t n = 0;; ++n) {
        j = skip_space(t, j);
        if (n == element) return j;
        j = skip_space(t, skip_value(t, j));
        if (j >= t.size() || t[j] != ',') return i;
        ++j;
      }
    }
    i = skip_space(t, skip_value(t, i));
    if (i >= t.size() || t[i] != ',') return std::nullopt;
    ++i;
  }
}

}  // namespace ltldiff::spec::detail

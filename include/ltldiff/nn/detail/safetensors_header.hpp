// ltldiff/nn/detail/safetensors_header.hpp — the safetensors header: a strict JSON reader with
// file offsets in its errors, the JSON string writer, UTF-8 checks, byte order, size arithmetic.
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ltldiff/error.hpp"

namespace ltldiff::nn::detail {

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big,
              "safetensors I/O supports little- and big-endian hosts only");

[[noreturn]] inline void fail_at(std::string_view source, std::size_t byte, std::string_view tensor,
                                 std::string_view reason) {
  throw format_error::create(source, byte, tensor, reason);
}

// The reference implementation's limit; a longer header is refused before it is read.
inline constexpr std::uint64_t max_header_size = 100'000'000;

[[nodiscard]] inline std::uint64_t load_u64_le(const unsigned char* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

inline void store_u64_le(std::uint64_t v, unsigned char* p) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}

// Reverses every `element_size`-byte group in place.
inline void swap_bytes(std::span<unsigned char> bytes, std::size_t element_size) noexcept {
  if (element_size < 2) return;
  for (std::size_t i = 0; i + element_size <= bytes.size(); i += element_size)
    std::reverse(bytes.begin() + static_cast<std::ptrdiff_t>(i),
                 bytes.begin() + static_cast<std::ptrdiff_t>(i + element_size));
}

// Little-endian file order <-> native order: a swap on big-endian hosts (its own inverse).
inline void flip_if_big_endian([[maybe_unused]] std::span<unsigned char> bytes,
                               [[maybe_unused]] std::size_t element_size) noexcept {
  if constexpr (std::endian::native == std::endian::big) swap_bytes(bytes, element_size);
}

// The largest byte count we accept: it fits std::int64_t (so Eigen::Index, std::streamsize and
// any product of the dimensions cannot overflow) and std::size_t (so it can be allocated).
inline constexpr std::uint64_t max_byte_count =
    std::min<std::uint64_t>(static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()),
                            std::numeric_limits<std::size_t>::max());

// numel × element_size for non-negative dimensions, or nullopt when the product of the non-zero
// dimensions and the element size exceeds max_byte_count. Ignoring zeros makes the check
// independent of their place: [0, 2^62, 2^62] is as absurd as [2^62, 2^62, 0].
[[nodiscard]] inline std::optional<std::uint64_t> byte_count(std::span<const std::int64_t> shape,
                                                             std::uint64_t element_size) noexcept {
  std::uint64_t n = element_size;
  bool zero = false;
  for (const std::int64_t d : shape) {
    if (d == 0) {
      zero = true;
      continue;
    }
    const auto u = static_cast<std::uint64_t>(d);
    if (n > max_byte_count / u) return std::nullopt;
    n *= u;
  }
  return zero ? 0 : n;
}

// "[256, 128]".
[[nodiscard]] inline std::string format_shape(std::span<const std::int64_t> shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(shape[i]);
  }
  return s + ']';
}

// Length of the well-formed UTF-8 sequence starting at s[i], 0 if there is none: RFC 3629's
// table, so overlong forms, surrogates and code points above U+10FFFF are refused.
[[nodiscard]] inline std::size_t utf8_sequence_length(std::string_view s, std::size_t i) noexcept {
  const auto at = [&](std::size_t k) -> unsigned {
    return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : 0x100u;  // fails every range
  };
  const auto in = [](unsigned x, unsigned lo, unsigned hi) { return x >= lo && x <= hi; };
  const unsigned c = at(0);
  if (c < 0x80) return 1;
  if (in(c, 0xC2, 0xDF)) return in(at(1), 0x80, 0xBF) ? 2 : 0;
  if (in(c, 0xE0, 0xEF)) {
    const unsigned lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    return in(at(1), lo, hi) && in(at(2), 0x80, 0xBF) ? 3 : 0;
  }
  if (in(c, 0xF0, 0xF4)) {
    const unsigned lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    return in(at(1), lo, hi) && in(at(2), 0x80, 0xBF) && in(at(3), 0x80, 0xBF) ? 4 : 0;
  }
  return 0;
}

[[nodiscard]] inline bool is_valid_utf8(std::string_view s) noexcept {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_sequence_length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

// `s` as a JSON string, escaped as serde_json (the reference writer) does: '"', '\' and the
// control characters only, short forms where JSON has them, \u00xx (lowercase) otherwise.
inline void append_json_string(std::string& out, std::string_view s) {
  constexpr char hex[] = "0123456789abcdef";
  out += '"';
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20)
          out += std::string("\\u00") + hex[c >> 4] + hex[c & 15];
        else
          out += ch;
    }
  }
  out += '"';
}

inline void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Strict JSON (RFC 8259) over the header text, limited to what safetensors uses: objects,
// arrays, strings and integers; fractions, exponents, true, false and null are refused. It
// never builds a tree: callers read the value they expect at each place, so nesting depth
// and memory stay bounded by the schema. Every error is a format_error at a file offset
// (`base` is where the header starts in the file).
class json_reader {
 public:
  json_reader(std::string_view text, std::size_t base, std::string_view source) noexcept
      : text_(text), base_(base), source_(source) {}

  // File offset of the next unread byte.
  [[nodiscard]] std::size_t offset() const noexcept { return base_ + i_; }
  [[nodiscard]] bool at_end() const noexcept { return i_ >= text_.size(); }
  // The next byte, or -1 at the end.
  [[nodiscard]] int peek() const noexcept {
    return at_end() ? -1 : static_cast<unsigned char>(text_[i_]);
  }
  [[nodiscard]] bool at_integer() const noexcept {
    const int c = peek();
    return c == '-' || (c >= '0' && c <= '9');
  }

  void skip_space() noexcept {
    while (i_ < text_.size() &&
           (text_[i_] == ' ' || text_[i_] == '\t' || text_[i_] == '\n' || text_[i_] == '\r'))
      ++i_;
  }

  [[noreturn]] void fail(std::size_t file_offset, std::string_view tensor,
                         std::string_view reason) const {
    fail_at(source_, file_offset, tensor, reason);
  }

  // What comes next, for "expected X, found Y" messages.
  [[nodiscard]] std::string describe_next() const {
    if (at_end()) return "the end of the header";
    const std::string_view rest = text_.substr(i_);
    const auto c = static_cast<unsigned char>(rest[0]);
    if (c == '"') return "a string";
    if (c == '{') return "an object";
    if (c == '[') return "an array";
    if (c == '-' || (c >= '0' && c <= '9')) return "a number";
    if (rest.starts_with("true") || rest.starts_with("false")) return "a boolean";
    if (rest.starts_with("null")) return "null";
    if (c >= 0x20 && c < 0x7F) return std::string("character '") + static_cast<char>(c) + "'";
    constexpr char hex[] = "0123456789ABCDEF";
    return std::string("byte 0x") + hex[c >> 4] + hex[c & 15];
  }

  // A string; the reader is at its opening quote. Escapes are decoded (surrogate pairs
  // joined, lone surrogates refused) and raw bytes must be well-formed UTF-8.
  [[nodiscard]] std::string read_string() {
    const std::size_t open = i_++;
    std::string out;
    for (;;) {
      if (at_end()) fail(base_ + open, "", "unterminated string");
      const auto c = static_cast<unsigned char>(text_[i_]);
      if (c == '"') {
        ++i_;
        return out;
      }
      if (c == '\\') {
        read_escape(out);
      } else if (c < 0x20) {
        constexpr char hex[] = "0123456789ABCDEF";
        fail(offset(), "",
             std::string("unescaped control character 0x") + hex[c >> 4] + hex[c & 15] +
                 " in a string");
      } else {
        const std::size_t n = utf8_sequence_length(text_, i_);
        if (n == 0) fail(offset(), "", "invalid UTF-8 in a string");
        out.append(text_.substr(i_, n));
        i_ += n;
      }
    }
  }

  // An integer in [-2^63 + 1, 2^63 - 1]; the reader is at its first character.
  [[nodiscard]] std::int64_t read_integer() {
    const std::size_t start = i_;
    const bool negative = text_[i_] == '-';
    if (negative) ++i_;
    if (!is_digit(peek())) fail(offset(), "", "expected a digit, found " + describe_next());
    if (text_[i_] == '0' && is_digit(i_ + 1 < text_.size() ? text_[i_ + 1] : -1))
      fail(base_ + start, "", "leading zeros are not allowed in JSON numbers");
    constexpr auto max = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
    std::uint64_t v = 0;
    for (; is_digit(peek()); ++i_) {
      const auto digit = static_cast<std::uint64_t>(text_[i_] - '0');
      if (v > (max - digit) / 10) fail(base_ + start, "", "integer out of range");
      v = v * 10 + digit;
    }
    if (peek() == '.' || peek() == 'e' || peek() == 'E')
      fail(base_ + start, "", "expected an integer, found a number with a fraction or exponent");
    return negative ? -static_cast<std::int64_t>(v) : static_cast<std::int64_t>(v);
  }

  // An object; the reader is at '{'. Calls on_member(key, key_offset) with the reader at the
  // member's value (spaces skipped), which on_member must read.
  template <class OnMember>
  void read_object(OnMember on_member) {
    ++i_;
    skip_space();
    if (peek() == '}') {
      ++i_;
      return;
    }
    for (bool first = true;; first = false) {
      skip_space();
      if (peek() != '"')
        fail(offset(), "",
             std::string(first ? "expected a string key or '}'" : "expected a string key") +
                 ", found " + describe_next());
      const std::size_t key_at = offset();
      std::string key = read_string();
      skip_space();
      if (peek() != ':') fail(offset(), "", "expected ':' after the key, found " + describe_next());
      ++i_;
      skip_space();
      on_member(std::move(key), key_at);
      skip_space();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      if (peek() == '}') {
        ++i_;
        return;
      }
      fail(offset(), "", "expected ',' or '}', found " + describe_next());
    }
  }

  // An array; the reader is at '['. Calls on_element() with the reader at each element.
  template <class OnElement>
  void read_array(OnElement on_element) {
    ++i_;
    skip_space();
    if (peek() == ']') {
      ++i_;
      return;
    }
    for (;;) {
      skip_space();
      on_element();
      skip_space();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      if (peek() == ']') {
        ++i_;
        return;
      }
      fail(offset(), "", "expected ',' or ']', found " + describe_next());
    }
  }

 private:
  [[nodiscard]] static bool is_digit(int c) noexcept { return c >= '0' && c <= '9'; }

  [[nodiscard]] std::uint32_t read_hex4(std::size_t escape_at) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k, ++i_) {
      const int c = peek();
      std::uint32_t d;
      if (c >= '0' && c <= '9')
        d = static_cast<std::uint32_t>(c - '0');
      else if (c >= 'a' && c <= 'f')
        d = static_cast<std::uint32_t>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        d = static_cast<std::uint32_t>(c - 'A' + 10);
      else
        fail(base_ + escape_at, "", "expected 4 hex digits after \\u");
      v = v * 16 + d;
    }
    return v;
  }

  // The reader is at a backslash inside a string.
  void read_escape(std::string& out) {
    const std::size_t at = i_++;
    const int c = peek();
    ++i_;
    switch (c) {
      case '"':
        out += '"';
        return;
      case '\\':
        out += '\\';
        return;
      case '/':
        out += '/';
        return;
      case 'b':
        out += '\b';
        return;
      case 'f':
        out += '\f';
        return;
      case 'n':
        out += '\n';
        return;
      case 'r':
        out += '\r';
        return;
      case 't':
        out += '\t';
        return;
      case 'u':
        break;
      case -1:
        fail(base_ + at, "", "unterminated string");
      default:
        --i_;
        fail(base_ + at, "", "invalid escape '\\' followed by " + describe_next());
    }
    std::uint32_t cp = read_hex4(at);
    if (cp >= 0xDC00 && cp <= 0xDFFF)
      fail(base_ + at, "", "unpaired low surrogate in a \\u escape");
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      if (!text_.substr(i_).starts_with("\\u"))
        fail(base_ + at, "", "unpaired high surrogate in a \\u escape");
      i_ += 2;
      const std::uint32_t low = read_hex4(at);
      if (low < 0xDC00 || low > 0xDFFF)
        fail(base_ + at, "", "unpaired high surrogate in a \\u escape");
      cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
    }
    append_utf8(out, cp);
  }

  std::string_view text_;
  std::size_t base_;
  std::string_view source_;
  std::size_t i_ = 0;
};

// One tensor entry as written, checked for JSON types, duplicate or unknown keys, negative
// numbers and end < begin; the dtype name is not resolved yet. Offsets are file offsets.
struct header_entry {
  std::string name;
  std::string dtype;
  std::vector<std::int64_t> shape;
  std::uint64_t begin = 0;
  std::uint64_t end = 0;
  std::size_t entry_at = 0;
  std::size_t dtype_at = 0;
  std::size_t shape_at = 0;
  std::size_t offsets_at = 0;
};

struct parsed_header {
  std::vector<header_entry> entries;  // in file order
  std::map<std::string, std::string, std::less<>> metadata;
};

inline void read_metadata(json_reader& r, std::map<std::string, std::string, std::less<>>& out) {
  if (r.peek() != '{')
    r.fail(r.offset(), "",
           "'__metadata__' must be an object of strings, found " + r.describe_next());
  r.read_object([&](std::string key, std::size_t key_at) {
    if (out.contains(key)) r.fail(key_at, "", "duplicate metadata key '" + key + "'");
    if (r.peek() != '"')
      r.fail(r.offset(), "",
             "metadata value for '" + key + "' must be a string, found " + r.describe_next());
    std::string value = r.read_string();
    out.emplace(std::move(key), std::move(value));
  });
}

[[nodiscard]] inline header_entry read_entry(json_reader& r, std::string name) {
  header_entry e;
  e.name = std::move(name);
  const std::string& n = e.name;
  if (r.peek() != '{')
    r.fail(r.offset(), n, "tensor entry must be an object, found " + r.describe_next());
  e.entry_at = r.offset();
  bool have_dtype = false, have_shape = false, have_offsets = false;
  const auto once = [&](bool& seen, const std::string& key, std::size_t key_at) {
    if (seen) r.fail(key_at, n, "duplicate key '" + key + "'");
    seen = true;
  };
  r.read_object([&](std::string key, std::size_t key_at) {
    if (key == "dtype") {
      once(have_dtype, key, key_at);
      if (r.peek() != '"')
        r.fail(r.offset(), n, "'dtype' must be a string, found " + r.describe_next());
      e.dtype_at = r.offset();
      e.dtype = r.read_string();
    } else if (key == "shape") {
      once(have_shape, key, key_at);
      const std::string expected = "'shape' must be an array of integers, found ";
      if (r.peek() != '[') r.fail(r.offset(), n, expected + r.describe_next());
      e.shape_at = r.offset();
      r.read_array([&] {
        if (!r.at_integer()) r.fail(r.offset(), n, expected + r.describe_next());
        const std::size_t at = r.offset();
        const std::int64_t d = r.read_integer();
        if (d < 0) r.fail(at, n, "negative dimension " + std::to_string(d) + " in 'shape'");
        e.shape.push_back(d);
      });
    } else if (key == "data_offsets") {
      once(have_offsets, key, key_at);
      const std::string expected = "'data_offsets' must be [begin, end], found ";
      if (r.peek() != '[') r.fail(r.offset(), n, expected + r.describe_next());
      e.offsets_at = r.offset();
      std::size_t count = 0;
      r.read_array([&] {
        if (!r.at_integer()) r.fail(r.offset(), n, expected + r.describe_next());
        const std::size_t at = r.offset();
        const std::int64_t v = r.read_integer();
        if (v < 0) r.fail(at, n, "negative offset " + std::to_string(v) + " in 'data_offsets'");
        if (count == 2) r.fail(at, n, expected + "more than 2 integers");
        (count++ == 0 ? e.begin : e.end) = static_cast<std::uint64_t>(v);
      });
      if (count != 2)
        r.fail(e.offsets_at, n,
               expected + std::to_string(count) + (count == 1 ? " integer" : " integers"));
    } else {
      r.fail(key_at, n,
             "unknown key '" + key + "' (a tensor entry has dtype, shape and data_offsets)");
    }
  });
  if (!have_dtype) r.fail(e.entry_at, n, "missing 'dtype'");
  if (!have_shape) r.fail(e.entry_at, n, "missing 'shape'");
  if (!have_offsets) r.fail(e.entry_at, n, "missing 'data_offsets'");
  if (e.end < e.begin)
    r.fail(e.offsets_at, n,
           "data_offsets [" + std::to_string(e.begin) + ", " + std::to_string(e.end) +
               "] end before they begin");
  return e;
}

// The whole header (`text`, starting at file offset `base`): one object whose members are the
// tensor entries and at most one "__metadata__", followed by nothing but JSON white space.
[[nodiscard]] inline parsed_header read_header(std::string_view text, std::size_t base,
                                               std::string_view source) {
  json_reader r(text, base, source);
  // The header must start with '{' itself, as newer reference readers demand
  // (InvalidHeaderStart); serde_json alone would allow leading white space.
  if (r.peek() != '{') r.fail(base, "", "header is not a JSON object");
  parsed_header out;
  std::set<std::string, std::less<>> names;
  bool have_metadata = false;
  r.read_object([&](std::string key, std::size_t key_at) {
    if (key == "__metadata__") {
      if (have_metadata) r.fail(key_at, "", "duplicate '__metadata__'");
      have_metadata = true;
      read_metadata(r, out.metadata);
      return;
    }
    if (!names.insert(key).second) r.fail(key_at, key, "duplicate tensor name");
    out.entries.push_back(read_entry(r, std::move(key)));
  });
  r.skip_space();
  if (!r.at_end())
    r.fail(r.offset(), "",
           "expected only spaces after the header object, found " + r.describe_next());
  return out;
}

}  // namespace ltldiff::nn::detail

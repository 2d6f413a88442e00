// ltldiff/detail/npy.hpp — NumPy's .npy files for the dtypes <f8, <f4, |u1 and <i8 (little-endian,
// C order): the bytes np.save writes, and a reader of format 1.0 and 2.0 headers that refuses
// anything else naming the file and what is wrong. Component-agnostic: flat buffers and shapes.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ltldiff/detail/read_file.hpp"
#include "ltldiff/detail/write_file.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::detail {

// The header's 'descr' of each element type the project stores.
template <class T>
struct npy_dtype;
template <>
struct npy_dtype<double> {
  static constexpr std::string_view descr = "<f8";
};
template <>
struct npy_dtype<float> {
  static constexpr std::string_view descr = "<f4";
};
template <>
struct npy_dtype<std::uint8_t> {
  static constexpr std::string_view descr = "|u1";
};
template <>
struct npy_dtype<std::int64_t> {
  static constexpr std::string_view descr = "<i8";
};

template <class T>
concept npy_element = requires {
  npy_dtype<T>::descr;
};

inline constexpr std::string_view npy_magic = "\x93NUMPY";

// A shape as Python prints a tuple, as the header holds it: "()", "(4,)", "(2, 3)".
[[nodiscard]] inline std::string npy_shape_text(std::span<const std::size_t> shape) {
  std::string s = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) {
    if (k) s += ", ";
    s += std::to_string(shape[k]);
  }
  return s + (shape.size() == 1 ? ",)" : ")");
}

// The number of elements of `shape`, or npos if it does not fit a size_t.
[[nodiscard]] inline std::size_t npy_count(std::span<const std::size_t> shape) noexcept {
  constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
  std::size_t n = 1;
  for (const std::size_t d : shape) {
    if (d != 0 && n > npos / d) return npos;
    n *= d;
  }
  return n;
}

// The header np.save writes (NumPy ≥ 1.23, byte for byte): magic, version 1.0 (2.0 only for a
// header past 65535 bytes), its length, the dict with the keys sorted, spare spaces for the first
// axis to grow to 21 digits, then spaces and '\n' up to a multiple of 64 bytes — a whole 64 more
// when it is aligned already, as NumPy pads.
[[nodiscard]] inline std::string npy_header(std::string_view descr,
                                            std::span<const std::size_t> shape) {
  std::string dict = "{'descr': '" + std::string(descr) +
                     "', 'fortran_order': False, 'shape': " + npy_shape_text(shape) + ", }";
  if (!shape.empty()) dict.append(21 - std::to_string(shape[0]).size(), ' ');
  const auto wrap = [&](int major, std::size_t length_bytes) {
    const std::size_t used = npy_magic.size() + 2 + length_bytes + dict.size() + 1;
    const std::size_t length = dict.size() + 1 + (64 - used % 64);
    std::string out(npy_magic);
    out += char(major);
    out += '\0';
    for (std::size_t b = 0; b < length_bytes; ++b) out += char((length >> (8 * b)) & 0xFF);
    out += dict;
    out.append(64 - used % 64, ' ');
    out += '\n';
    return out;
  };
  std::string v1 = wrap(1, 2);
  return v1.size() - 10 <= 0xFFFF ? v1 : wrap(2, 4);
}

namespace npy {

// Element bytes in little-endian order, whatever the host's.
template <class T>
void put_little(char* out, T value) {
  auto bytes = std::bit_cast<std::array<char, sizeof(T)>>(value);
  if constexpr (std::endian::native == std::endian::big)
    for (std::size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(bytes[k], bytes[sizeof(T) - 1 - k]);
  std::memcpy(out, bytes.data(), sizeof(T));
}
template <class T>
[[nodiscard]] T get_little(const char* in) {
  std::array<char, sizeof(T)> bytes;
  std::memcpy(bytes.data(), in, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (std::size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(bytes[k], bytes[sizeof(T) - 1 - k]);
  return std::bit_cast<T>(bytes);
}

// The header dict, read as the small part of Python literal syntax NumPy writes: string keys,
// a string, True/False, a tuple of whole numbers; spaces between tokens; a trailing comma.
class header_parser {
 public:
  header_parser(std::string_view text, std::size_t offset, std::string_view source)
      : text_(text), offset_(offset), source_(source) {}

  struct result {
    std::string descr;
    bool fortran_order = false;
    std::vector<std::size_t> shape;
  };

  [[nodiscard]] result parse() {
    result r;
    bool descr = false, fortran = false, shape = false;
    skip_spaces();
    expect('{');
    for (;;) {
      skip_spaces();
      if (peek() == '}') break;
      const std::size_t key_at = at_;
      const std::string key = string_literal();
      skip_spaces();
      expect(':');
      skip_spaces();
      const auto once = [&](bool& seen) {
        if (seen) fail(key_at, "header has the key '" + key + "' twice");
        seen = true;
      };
      if (key == "descr") {
        once(descr);
        r.descr = string_literal();
      } else if (key == "fortran_order") {
        once(fortran);
        r.fortran_order = boolean();
      } else if (key == "shape") {
        once(shape);
        r.shape = tuple();
      } else {
        fail(key_at, "unknown header key '" + key + "' (expected descr, fortran_order, shape)");
      }
      skip_spaces();
      if (peek() == ',') {
        ++at_;
        continue;
      }
      if (peek() != '}') fail(at_, "expected ',' or '}' in the header");
    }
    ++at_;
    for (; at_ < text_.size(); ++at_)
      if (text_[at_] != ' ' && text_[at_] != '\n' && text_[at_] != '\t' && text_[at_] != '\r')
        fail(at_, "unexpected text after the header's '}'");
    if (!descr || !fortran || !shape)
      fail(format_error::npos, std::string("header has no '") +
                                   (!descr     ? "descr"
                                    : !fortran ? "fortran_order"
                                               : "shape") +
                                   "'");
    return r;
  }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& why) const {
    throw format_error::create(source_, at == format_error::npos ? at : offset_ + at, "", why);
  }
  [[nodiscard]] char peek() const noexcept { return at_ < text_.size() ? text_[at_] : '\0'; }
  void skip_spaces() {
    while (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r') ++at_;
  }
  void expect(char c) {
    if (peek() != c) fail(at_, std::string("expected '") + c + "' in the header");
    ++at_;
  }
  std::string string_literal() {
    const char quote = peek();
    if (quote != '\'' && quote != '"') fail(at_, "expected a quoted string in the header");
    const std::size_t end = text_.find(quote, at_ + 1);
    if (end == std::string_view::npos) fail(at_, "unterminated string in the header");
    std::string s(text_.substr(at_ + 1, end - at_ - 1));
    at_ = end + 1;
    return s;
  }
  bool boolean() {
    for (const std::string_view word : {std::string_view("True"), std::string_view("False")})
      if (text_.substr(at_, word.size()) == word) {
        at_ += word.size();
        return word == "True";
      }
    fail(at_, "expected True or False for 'fortran_order'");
  }
  std::vector<std::size_t> tuple() {
    std::vector<std::size_t> shape;
    expect('(');
    for (;;) {
      skip_spaces();
      if (peek() == ')') break;
      if (peek() < '0' || peek() > '9') fail(at_, "expected a whole number ≥ 0 in 'shape'");
      std::size_t n = 0;
      const std::size_t start = at_;
      while (peek() >= '0' && peek() <= '9') {
        const auto digit = std::size_t(peek() - '0');
        if (n > (std::numeric_limits<std::size_t>::max() - digit) / 10)
          fail(start, "a dimension of 'shape' is too large");
        n = n * 10 + digit;
        ++at_;
      }
      shape.push_back(n);
      skip_spaces();
      if (peek() == ',') {
        ++at_;
        continue;
      }
      if (peek() != ')') fail(at_, "expected ',' or ')' in 'shape'");
    }
    ++at_;
    return shape;
  }

  std::string_view text_;
  std::size_t offset_;
  std::string_view source_;
  std::size_t at_ = 0;
};

}  // namespace npy

// What a header says, and where the data start.
struct npy_header_info {
  std::string descr;
  std::vector<std::size_t> shape;
  std::size_t data_offset = 0;
};

// The header of the .npy bytes `bytes`; `source` names them in errors (ltldiff::format_error:
// "run/qpos.npy: byte 6: format version 3.0 (this reader knows 1.0 and 2.0)"). Any dtype is
// returned; fortran_order True is refused.
[[nodiscard]] inline npy_header_info parse_npy_header(std::string_view bytes,
                                                      std::string_view source) {
  const auto fail = [&](std::size_t byte, const std::string& why) {
    return format_error::create(source, byte, "", why);
  };
  if (bytes.substr(0, npy_magic.size()) != npy_magic)
    throw fail(0, "not a NumPy file (it does not start with \\x93NUMPY)");
  if (bytes.size() < 10) throw fail(bytes.size(), "the header is cut short");
  const auto major = static_cast<unsigned char>(bytes[6]);
  const auto minor = static_cast<unsigned char>(bytes[7]);
  if ((major != 1 && major != 2) || minor != 0)
    throw fail(6, "format version " + std::to_string(major) + "." + std::to_string(minor) +
                      " (this reader knows 1.0 and 2.0)");
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  if (bytes.size() < 8 + length_bytes) throw fail(bytes.size(), "the header is cut short");
  std::size_t length = 0;
  for (std::size_t b = 0; b < length_bytes; ++b)
    length |= std::size_t(static_cast<unsigned char>(bytes[8 + b])) << (8 * b);
  const std::size_t begin = 8 + length_bytes;
  if (bytes.size() - begin < length)
    throw fail(bytes.size(),
               "the header is cut short (its length says " + std::to_string(length) + " bytes)");
  npy::header_parser parser(bytes.substr(begin, length), begin, source);
  npy::header_parser::result r = parser.parse();
  if (r.fortran_order) throw fail(format_error::npos, "fortran_order True (only C order is read)");
  return {std::move(r.descr), std::move(r.shape), begin + length};
}

template <npy_element T>
struct npy_array {
  std::vector<std::size_t> shape;
  std::vector<T> values;  // row-major
};

// The array in .npy bytes, which must hold T's dtype; errors name `source` and what is wrong
// ("qpos.npy: dtype '<f4', expected '<f8'", "qpos.npy: expected 176 bytes of data, found 96").
template <npy_element T>
[[nodiscard]] npy_array<T> parse_npy(std::string_view bytes, std::string_view source) {
  npy_header_info h = parse_npy_header(bytes, source);
  if (h.descr != npy_dtype<T>::descr)
    throw format_error::create(
        source, "", "dtype '" + h.descr + "', expected '" + std::string(npy_dtype<T>::descr) + "'");
  const std::size_t count = npy_count(h.shape);
  const std::size_t found = bytes.size() - h.data_offset;
  if (count > std::numeric_limits<std::size_t>::max() / sizeof(T) || count * sizeof(T) != found)
    throw format_error::create(source, "",
                               "expected " +
                                   (count > std::numeric_limits<std::size_t>::max() / sizeof(T)
                                        ? std::string("more")
                                        : std::to_string(count * sizeof(T))) +
                                   " bytes of data for shape " + npy_shape_text(h.shape) +
                                   ", found " + std::to_string(found));
  npy_array<T> a;
  a.shape = std::move(h.shape);
  a.values.resize(count);
  const char* data = bytes.data() + h.data_offset;
  for (std::size_t k = 0; k < count; ++k) a.values[k] = npy::get_little<T>(data + k * sizeof(T));
  return a;
}

// The whole .npy file for `values` in `shape` (row-major): what np.save writes for that array.
template <npy_element T>
[[nodiscard]] std::string npy_bytes(std::span<const T> values, std::span<const std::size_t> shape) {
  if (npy_count(shape) != values.size())
    throw error::create("ltldiff::detail::npy_bytes: shape " + npy_shape_text(shape) +
                        " does not hold " + std::to_string(values.size()) + " values");
  std::string out = npy_header(npy_dtype<T>::descr, shape);
  const std::size_t begin = out.size();
  out.resize(begin + values.size() * sizeof(T));
  for (std::size_t k = 0; k < values.size(); ++k)
    npy::put_little(out.data() + begin + k * sizeof(T), values[k]);
  return out;
}

// Writes the .npy file through write_file (a temporary beside it, then renamed).
template <npy_element T>
void write_npy(const std::filesystem::path& path, std::span<const T> values,
               std::span<const std::size_t> shape) {
  write_file(path, npy_bytes(values, shape), "NumPy file");
}

// Reads a .npy file of T's dtype (errors name the file: "cannot open NumPy file 'x.npy': ...").
template <npy_element T>
[[nodiscard]] npy_array<T> read_npy(const std::filesystem::path& path) {
  return parse_npy<T>(read_file(path, "NumPy file"), path.string());
}

// The same, for an array whose shape the caller knows: another shape is a format_error naming
// the file, both shapes and `why` the caller expects it ("qpos.npy: shape (3, 1, 8), expected
// (4, 1, 8) (episodes[0].steps = 3)").
template <npy_element T>
[[nodiscard]] std::vector<T> read_npy(const std::filesystem::path& path,
                                      std::span<const std::size_t> expected,
                                      std::string_view why = {}) {
  npy_array<T> a = read_npy<T>(path);
  if (!std::equal(a.shape.begin(), a.shape.end(), expected.begin(), expected.end()))
    throw format_error::create(path.string(), "",
                               "shape " + npy_shape_text(a.shape) + ", expected " +
                                   npy_shape_text(expected) +
                                   (why.empty() ? "" : " (" + std::string(why) + ")"));
  return std::move(a.values);
}

}  // namespace ltldiff::detail

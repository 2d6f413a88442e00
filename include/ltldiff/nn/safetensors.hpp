// ltldiff/nn/safetensors.hpp — reading and writing tensors in Hugging Face's safetensors format.
//
// A file is an 8-byte little-endian header length N, N bytes of JSON mapping each tensor name
// to {"dtype", "shape", "data_offsets": [begin, end]} (plus an optional "__metadata__" object
// of strings), then the data buffer: row-major (C order), little-endian, offsets relative to
// its start. See docs/safetensors.md.
#pragma once

#include <algorithm>
#include <array>
#include <cerrno>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/detail/read_file.hpp"
#include "ltldiff/detail/write_file.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/nn/detail/safetensors_header.hpp"
#include "ltldiff/nn/fwd.hpp"

namespace ltldiff::nn {

// The element types we read and write. F32 and F64 convert to and from Eigen; F16 and BF16
// are carried as raw bytes through tensor and add(). Other safetensors dtypes (I64, BOOL, ...)
// are refused when reading.
enum class dtype : std::uint8_t { f16, bf16, f32, f64 };

[[nodiscard]] constexpr std::string_view to_string(dtype t) noexcept {
  switch (t) {
    case dtype::f16:
      return "F16";
    case dtype::bf16:
      return "BF16";
    case dtype::f32:
      return "F32";
    case dtype::f64:
      return "F64";
  }
  return "?";
}

// Bytes per element; 0 for a value outside the enumeration.
[[nodiscard]] constexpr std::size_t element_size(dtype t) noexcept {
  switch (t) {
    case dtype::f16:
    case dtype::bf16:
      return 2;
    case dtype::f32:
      return 4;
    case dtype::f64:
      return 8;
  }
  return 0;
}

// The dtype spelled as in a header ("F32"), or nullopt.
[[nodiscard]] constexpr std::optional<dtype> parse_dtype(std::string_view s) noexcept {
  for (const dtype t : {dtype::f16, dtype::bf16, dtype::f32, dtype::f64})
    if (to_string(t) == s) return t;
  return std::nullopt;
}

// One tensor: its dtype, its dimensions (outermost first) and its elements in row-major order
// as little-endian bytes, whatever the host's byte order.
struct tensor {
  dtype type = dtype::f32;
  std::vector<std::int64_t> shape;
  std::vector<unsigned char> bytes;

  friend bool operator==(const tensor&, const tensor&) = default;
};

namespace detail {

template <class Scalar>
concept stored_scalar = std::same_as<Scalar, float> || std::same_as<Scalar, double>;

template <stored_scalar Scalar>
inline constexpr dtype dtype_of = std::same_as<Scalar, float> ? dtype::f32 : dtype::f64;

}  // namespace detail

// A set of named tensors and string metadata, as one safetensors file holds them.
//
// Invariant: every tensor's name is well-formed UTF-8 and not "__metadata__"; its dtype is one
// of the four above; its dimensions are non-negative; and bytes.size() == numel × element
// size, a count that fits std::int64_t. add() checks all of it, so to_bytes() can always
// write what it holds. Metadata is free for the caller to edit; to_bytes() checks its UTF-8.
class safetensors {
 public:
  safetensors() = default;
  // `source` names the tensors' origin in error messages (a file name, or "<memory>").
  explicit safetensors(std::string source) : source_(std::move(source)) {}

  // Adds a tensor; a duplicate name, a reserved or non-UTF-8 name, a negative dimension or a
  // byte count other than numel × element size is a format_error.
  void add(std::string name, tensor t);

  // Adds `shape`'s worth of elements read from `row_major_data` (which may be null only when
  // the shape holds no element) as F32 (float) or F64 (double).
  template <detail::stored_scalar Scalar>
  void put(std::string name, std::vector<std::int64_t> shape, const Scalar* row_major_data) {
    const std::size_t n = checked_byte_count(name, detail::dtype_of<Scalar>, shape);
    std::vector<unsigned char> bytes(n);
    if (n != 0) {
      std::memcpy(bytes.data(), row_major_data, n);
      detail::flip_if_big_endian(bytes, sizeof(Scalar));
    }
    add(std::move(name), tensor{detail::dtype_of<Scalar>, std::move(shape), std::move(bytes)});
  }

  // A matrix as shape [rows, cols], stored row-major whatever Eigen's storage order; so is a
  // vector (a VectorXf of n is [n, 1]). Use put_vector for shape [n].
  template <class Derived>
  void put_matrix(std::string name, const Eigen::MatrixBase<Derived>& m) {
    using scalar = typename Derived::Scalar;
    const Eigen::Matrix<scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = m;
    put(std::move(name),
        {static_cast<std::int64_t>(row_major.rows()), static_cast<std::int64_t>(row_major.cols())},
        row_major.data());
  }

  // A row or column vector as shape [n].
  template <class Derived>
  void put_vector(std::string name, const Eigen::MatrixBase<Derived>& v) {
    if (v.rows() != 1 && v.cols() != 1)
      throw dimension_error::create("safetensors put_vector '" + name + "'",
                                    "a vector (one row or one column)", {v.size(), 1},
                                    {v.rows(), v.cols()});
    using scalar = typename Derived::Scalar;
    const Eigen::Matrix<scalar, Eigen::Dynamic, 1> column = v.reshaped();
    put(std::move(name), {static_cast<std::int64_t>(column.size())}, column.data());
  }

  // The tensor `name` as a rows × cols matrix. It must exist, have Scalar's dtype (no
  // conversion: F64 is not read as float) and shape [rows, cols].
  template <detail::stored_scalar Scalar>
  [[nodiscard]] Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> get_matrix(
      std::string_view name, Eigen::Index rows, Eigen::Index cols) const {
    const std::array<std::int64_t, 2> shape{static_cast<std::int64_t>(rows),
                                            static_cast<std::int64_t>(cols)};
    const tensor& t = checked(name, detail::dtype_of<Scalar>, shape);
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(rows, cols);
    copy_elements(t, m.data());
    return m;
  }

  // The tensor `name` as a vector of n; its shape must be [n].
  template <detail::stored_scalar Scalar>
  [[nodiscard]] Eigen::Matrix<Scalar, Eigen::Dynamic, 1> get_vector(std::string_view name,
                                                                    Eigen::Index n) const {
    const std::array<std::int64_t, 1> shape{static_cast<std::int64_t>(n)};
    const tensor& t = checked(name, detail::dtype_of<Scalar>, shape);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> v(n);
    copy_elements(t, v.data());
    return v;
  }

  // The tensor `name`, after checking it exists with this dtype and shape (a format_error
  // naming it otherwise).
  [[nodiscard]] const tensor& require(std::string_view name, dtype type,
                                      std::span<const std::int64_t> shape) const {
    return checked(name, type, shape);
  }
  [[nodiscard]] const tensor* find(std::string_view name) const noexcept {
    const auto it = tensors_.find(name);
    return it == tensors_.end() ? nullptr : &it->second;
  }
  [[nodiscard]] const std::map<std::string, tensor, std::less<>>& tensors() const noexcept {
    return tensors_;
  }
  [[nodiscard]] std::map<std::string, std::string, std::less<>>& metadata() noexcept {
    return metadata_;
  }
  [[nodiscard]] const std::map<std::string, std::string, std::less<>>& metadata() const noexcept {
    return metadata_;
  }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }

 private:
  // numel × element size for `shape`, or a format_error naming the tensor.
  [[nodiscard]] std::size_t checked_byte_count(std::string_view name, dtype type,
                                               std::span<const std::int64_t> shape) const;
  // The tensor `name`, checked for presence, dtype and shape.
  [[nodiscard]] const tensor& checked(std::string_view name, dtype type,
                                      std::span<const std::int64_t> shape) const;

  template <class Scalar>
  static void copy_elements(const tensor& t, Scalar* out) noexcept {
    if (t.bytes.empty()) return;
    std::memcpy(out, t.bytes.data(), t.bytes.size());
    detail::flip_if_big_endian({reinterpret_cast<unsigned char*>(out), t.bytes.size()},
                               sizeof(Scalar));
  }

  std::map<std::string, tensor, std::less<>> tensors_;
  std::map<std::string, std::string, std::less<>> metadata_;
  std::string source_ = "<memory>";
};

inline std::size_t safetensors::checked_byte_count(std::string_view name, dtype type,
                                                   std::span<const std::int64_t> shape) const {
  if (element_size(type) == 0)
    throw format_error::create(source_, name,
                               "invalid dtype value " + std::to_string(static_cast<int>(type)));
  for (const std::int64_t d : shape)
    if (d < 0)
      throw format_error::create(
          source_, name,
          "negative dimension " + std::to_string(d) + " in shape " + detail::format_shape(shape));
  const auto n = detail::byte_count(shape, element_size(type));
  if (!n)
    throw format_error::create(source_, name,
                               std::string(to_string(type)) + ' ' + detail::format_shape(shape) +
                                   " is too large: its byte count overflows 64-bit integers");
  return static_cast<std::size_t>(*n);
}

inline void safetensors::add(std::string name, tensor t) {
  if (name == "__metadata__")
    throw format_error::create(source_, name, "the name '__metadata__' is reserved for metadata");
  if (!detail::is_valid_utf8(name))
    throw format_error::create(source_, name, "tensor name is not valid UTF-8");
  const std::size_t n = checked_byte_count(name, t.type, t.shape);
  if (t.bytes.size() != n)
    throw format_error::create(source_, name,
                               "has " + std::to_string(t.bytes.size()) + " bytes, but " +
                                   std::string(to_string(t.type)) + ' ' +
                                   detail::format_shape(t.shape) + " needs " + std::to_string(n));
  const auto [it, inserted] = tensors_.try_emplace(std::move(name), std::move(t));
  // try_emplace leaves its arguments alone when the key exists, so `name` is intact here.
  if (!inserted) throw format_error::create(source_, name, "duplicate tensor name");
}

inline const tensor& safetensors::checked(std::string_view name, dtype type,
                                          std::span<const std::int64_t> shape) const {
  const tensor* t = find(name);
  if (!t) throw format_error::create(source_, name, "no such tensor");
  if (t->type != type)
    throw format_error::create(source_, name,
                               "has dtype " + std::string(to_string(t->type)) + ", expected " +
                                   std::string(to_string(type)));
  if (!std::ranges::equal(t->shape, shape))
    throw format_error::create(source_, name,
                               "has shape " + detail::format_shape(t->shape) + ", expected " +
                                   detail::format_shape(shape));
  return *t;
}

// Reads safetensors bytes. Everything is checked before any tensor is copied, and every
// failure is a format_error naming `source`, the file offset and, where there is one, the
// tensor: the 8-byte length and its 100 MB limit, the JSON, every entry's keys and types,
// the dtype, byte counts (no overflow; end - begin == numel × element size), and that the
// tensors tile the buffer exactly (no overlap, no hole, nothing after the last one).
[[nodiscard]] inline safetensors parse_safetensors(std::span<const unsigned char> bytes,
                                                   std::string_view source = "<memory>") {
  using detail::fail_at;
  if (bytes.size() < 8)
    fail_at(source, 0, "",
            "file has " + std::to_string(bytes.size()) +
                " bytes, too short for the 8-byte header length");
  const std::uint64_t n = detail::load_u64_le(bytes.data());
  if (n > detail::max_header_size)
    fail_at(source, 0, "",
            "header length " + std::to_string(n) + " exceeds the limit of " +
                std::to_string(detail::max_header_size) + " bytes");
  if (n > bytes.size() - 8)
    fail_at(source, 0, "",
            "truncated: header says " + std::to_string(n) + " bytes, file has " +
                std::to_string(bytes.size() - 8) + " after the 8-byte length");
  const std::size_t data_start = 8 + static_cast<std::size_t>(n);
  const std::uint64_t buffer_size = bytes.size() - data_start;
  detail::parsed_header h = detail::read_header(
      {reinterpret_cast<const char*>(bytes.data()) + 8, static_cast<std::size_t>(n)}, 8, source);

  const auto offsets = [](const detail::header_entry& e) {
    return "data_offsets [" + std::to_string(e.begin) + ", " + std::to_string(e.end) + "]";
  };
  std::vector<dtype> types;
  types.reserve(h.entries.size());
  for (const detail::header_entry& e : h.entries) {
    const std::optional<dtype> type = parse_dtype(e.dtype);
    if (!type)
      fail_at(source, e.dtype_at, e.name,
              "unsupported dtype '" + e.dtype + "' (supported: F16, BF16, F32, F64)");
    const auto what = [&] {
      return std::string(to_string(*type)) + ' ' + detail::format_shape(e.shape);
    };
    const std::optional<std::uint64_t> need = detail::byte_count(e.shape, element_size(*type));
    if (!need)
      fail_at(source, e.shape_at, e.name,
              what() + " is too large: its byte count overflows 64-bit integers");
    if (e.end - e.begin != *need)
      fail_at(source, e.offsets_at, e.name,
              offsets(e) + " hold " + std::to_string(e.end - e.begin) + " bytes, but " + what() +
                  " needs " + std::to_string(*need));
    if (e.end > buffer_size)
      fail_at(
          source, e.offsets_at, e.name,
          offsets(e) + " run past the end of the " + std::to_string(buffer_size) + "-byte buffer");
    types.push_back(*type);
  }

  // The spec: the tensors cover the buffer exactly, in some order. Ties (zero-size tensors)
  // are ordered by name so that the message does not depend on the header's order.
  std::vector<const detail::header_entry*> order;
  order.reserve(h.entries.size());
  for (const detail::header_entry& e : h.entries) order.push_back(&e);
  std::ranges::sort(order, [](const detail::header_entry* a, const detail::header_entry* b) {
    return std::tie(a->begin, a->end, a->name) < std::tie(b->begin, b->end, b->name);
  });
  std::uint64_t covered = 0;
  const detail::header_entry* owner = nullptr;  // the tensor that ends at `covered`
  for (const detail::header_entry* e : order) {
    if (e->begin < covered)  // so owner is set
      fail_at(source, e->offsets_at, e->name,
              offsets(*e) + " overlap tensor '" + owner->name + "' at [" +
                  std::to_string(owner->begin) + ", " + std::to_string(owner->end) + "]");
    if (e->begin > covered)
      fail_at(source, data_start + static_cast<std::size_t>(covered), "",
              "buffer bytes " + std::to_string(covered) + " to " + std::to_string(e->begin) +
                  " belong to no tensor");
    if (e->end > covered) covered = e->end, owner = e;
  }
  if (covered != buffer_size)
    fail_at(source, data_start + static_cast<std::size_t>(covered), "",
            std::to_string(buffer_size - covered) + " trailing bytes belong to no tensor");

  safetensors st{std::string(source)};
  st.metadata() = std::move(h.metadata);
  for (std::size_t i = 0; i < h.entries.size(); ++i) {
    detail::header_entry& e = h.entries[i];
    const auto* first = bytes.data() + data_start + e.begin;
    st.add(std::move(e.name), tensor{types[i], std::move(e.shape),
                                     std::vector<unsigned char>(first, first + (e.end - e.begin))});
  }
  return st;
}

// The file's bytes as the reference writer (safetensors.torch.save_file) lays them out:
// "__metadata__" first (keys sorted), then the tensors ordered by dtype, widest first (F64,
// F32, BF16, F16), then by name, with their data in the same order; the header is padded with
// spaces so that the data starts at a multiple of 8 and every tensor is aligned to its
// element size. Non-UTF-8 metadata is a format_error.
[[nodiscard]] inline std::vector<unsigned char> to_bytes(const safetensors& st) {
  std::string header = "{";
  if (!st.metadata().empty()) {
    header += "\"__metadata__\":{";
    bool first = true;
    for (const auto& [key, value] : st.metadata()) {
      if (!detail::is_valid_utf8(key))
        throw format_error::create(st.source(), "",
                                   "metadata key '" + key + "' is not valid UTF-8");
      if (!detail::is_valid_utf8(value))
        throw format_error::create(st.source(), "",
                                   "metadata value for '" + key + "' is not valid UTF-8");
      if (!first) header += ',';
      first = false;
      detail::append_json_string(header, key);
      header += ':';
      detail::append_json_string(header, value);
    }
    header += '}';
  }
  std::vector<const std::pair<const std::string, tensor>*> order;
  order.reserve(st.tensors().size());
  for (const dtype type : {dtype::f64, dtype::f32, dtype::bf16, dtype::f16})
    for (const auto& entry : st.tensors())
      if (entry.second.type == type) order.push_back(&entry);
  std::uint64_t offset = 0;
  for (const auto* entry : order) {
    const tensor& t = entry->second;
    if (header.size() > 1) header += ',';
    detail::append_json_string(header, entry->first);
    header += ":{\"dtype\":\"";
    header += to_string(t.type);
    header += "\",\"shape\":[";
    for (std::size_t i = 0; i < t.shape.size(); ++i) {
      if (i) header += ',';
      header += std::to_string(t.shape[i]);
    }
    header += "],\"data_offsets\":[" + std::to_string(offset) + ',' +
              std::to_string(offset + t.bytes.size()) + "]}";
    offset += t.bytes.size();
  }
  header += '}';
  header.append((8 - header.size() % 8) % 8, ' ');
  if (header.size() > detail::max_header_size)
    throw format_error::create(st.source(), "",
                               "header of " + std::to_string(header.size()) +
                                   " bytes exceeds the limit of " +
                                   std::to_string(detail::max_header_size) + " bytes");
  std::vector<unsigned char> out(8 + header.size() + static_cast<std::size_t>(offset));
  detail::store_u64_le(header.size(), out.data());
  auto at = std::copy(header.begin(), header.end(), out.begin() + 8);
  for (const auto* entry : order)
    at = std::copy(entry->second.bytes.begin(), entry->second.bytes.end(), at);
  return out;
}

// Reads and parses a whole file; errors name it. A file that cannot be opened or read is an
// ltldiff::error, a malformed one a format_error.
[[nodiscard]] inline safetensors read_safetensors(const std::filesystem::path& file) {
  const std::string bytes = ltldiff::detail::read_file(file, "safetensors file");
  return parse_safetensors(
      std::span(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()), file.string());
}

// Writes `st` to `file.tmp` beside it, then renames that over `file` (detail::write_file): a
// failed write leaves an existing `file` as it was. I/O failures are ltldiff::error; nothing is
// touched when to_bytes() fails.
inline void write_safetensors(const std::filesystem::path& file, const safetensors& st) {
  const std::vector<unsigned char> bytes = to_bytes(st);
  ltldiff::detail::write_file(
      file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
      "safetensors file");
}

}  // namespace ltldiff::nn

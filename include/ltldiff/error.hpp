// ltldiff/error.hpp — the exception hierarchy; every message names what went wrong and where.
//
// Which class covers which condition (each is built by its static create()):
//   error              the base; also a bad argument with no class of its own (an empty batch
//                      request, a null policy, a DDIM step count past the schedule), and I/O
//                      failures (cannot open, read, write or rename a file)
//   parse_error        LTLf formula text that does not parse (byte offset, caret line)
//   trace_error        malformed trace input, CSV or compact string (line, column)
//   proposition_error  a formula names a proposition the data does not provide
//   spec_error         an invalid task specification (JSON field, line, column)
//   dimension_error    sizes that do not fit: a matrix or vector of the wrong shape passed in,
//                      parts built for different sizes, an embedding longer than its dimension
//   format_error       the content of a model or tensor file: malformed safetensors, missing
//                      or bad metadata, a stored tensor or architecture that is not what the
//                      caller asked for
//   plan_error         (arm/script.hpp) a scripted move with no IK solution for a waypoint
//   step_limit         (arm/script.hpp) a scripted run that reached its step cap
#pragma once

#include <concepts>
#include <cstddef>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ltldiff {

// Base of every exception the library throws, so callers can catch one type as a wildcard.
// The message lives in a std::runtime_error member: copying an exception cannot throw.
class error : public std::exception {
 public:
  [[nodiscard]] static error create(const std::string& message) { return error(message); }
  [[nodiscard]] const char* what() const noexcept override { return message_.what(); }

 protected:
  explicit error(const std::string& message) : message_(message) {}

 private:
  std::runtime_error message_;
};

// A formula that does not parse. `byte()` is the 0-based offset of the offending place; what()
// holds "ltlf parse error at byte N: <reason>" followed by the input line and a caret under it.
class parse_error : public error {
 public:
  [[nodiscard]] static parse_error create(std::string_view input, std::size_t byte,
                                          std::string_view reason);
  [[nodiscard]] std::size_t byte() const noexcept { return byte_; }

 private:
  parse_error(const std::string& message, std::size_t byte) : error(message), byte_(byte) {}
  std::size_t byte_;
};

// Malformed trace input (CSV or compact string); line and column are 1-based.
class trace_error : public error {
 public:
  [[nodiscard]] static trace_error create(std::string_view source, std::size_t line,
                                          std::size_t column, std::string_view reason) {
    std::string m(source);
    m += ':' + std::to_string(line) + ':' + std::to_string(column) + ": " + std::string(reason);
    return trace_error(m, line, column);
  }
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  [[nodiscard]] std::size_t column() const noexcept { return column_; }

 private:
  trace_error(const std::string& message, std::size_t line, std::size_t column)
      : error(message), line_(line), column_(column) {}
  std::size_t line_;
  std::size_t column_;
};

// A formula names a proposition that the data it is evaluated on does not provide.
class proposition_error : public error {
 public:
  [[nodiscard]] static proposition_error create(const std::string& message,
                                                std::string proposition) {
    return proposition_error(message, std::move(proposition));
  }
  [[nodiscard]] const std::string& proposition() const noexcept { return proposition_; }

 private:
  proposition_error(const std::string& message, std::string proposition)
      : error(message), proposition_(std::move(proposition)) {}
  std::string proposition_;
};

// An invalid task specification. `field()` names the JSON field ("" for the document),
// line and column (1-based) its place in the text; what() reads
// "source:line:column: field 'ltl_formula': reason".
class spec_error : public error {
 public:
  [[nodiscard]] static spec_error create(const std::string& message, std::string field,
                                         std::size_t line, std::size_t column) {
    return spec_error(message, std::move(field), line, column);
  }
  [[nodiscard]] const std::string& field() const noexcept { return field_; }
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  [[nodiscard]] std::size_t column() const noexcept { return column_; }

 private:
  spec_error(const std::string& message, std::string field, std::size_t line, std::size_t column)
      : error(message), field_(std::move(field)), line_(line), column_(column) {}
  std::string field_;
  std::size_t line_;
  std::size_t column_;
};

// A size that does not fit: a matrix of the wrong shape, parts built for different sizes, an
// embedding longer than its dimension. what() reads "where: what: expected E, got A", with a
// shape written as a count ("5") or rows×cols ("3×4"); expected() and actual() are those
// shapes, needed() and available() their element counts.
class dimension_error : public error {
 public:
  // A count, or rows × cols; built from any integer type (Eigen::Index, std::size_t) so call
  // sites need no casts. Sizes are never negative.
  class shape {
   public:
    constexpr shape(std::integral auto count) noexcept  // implicit: a count reads as one
        : rows_(static_cast<std::size_t>(count)) {}
    constexpr shape(std::integral auto rows, std::integral auto cols) noexcept
        : rows_(static_cast<std::size_t>(rows)),
          cols_(static_cast<std::size_t>(cols)),
          matrix_(true) {}
    [[nodiscard]] constexpr bool is_matrix() const noexcept { return matrix_; }
    [[nodiscard]] constexpr std::size_t rows() const noexcept { return rows_; }
    [[nodiscard]] constexpr std::size_t cols() const noexcept { return matrix_ ? cols_ : 1; }
    [[nodiscard]] constexpr std::size_t count() const noexcept { return rows_ * cols(); }
    [[nodiscard]] std::string str() const {
      return matrix_ ? std::to_string(rows_) + "×" + std::to_string(cols_) : std::to_string(rows_);
    }

   private:
    std::size_t rows_ = 0, cols_ = 0;
    bool matrix_ = false;
  };

  // "where: what: expected E, got A". `what` names the thing measured and may carry a hint:
  // "observations (one column per agent)".
  [[nodiscard]] static dimension_error create(std::string_view where, std::string_view what,
                                              shape expected, shape actual) {
    std::string m(where);
    m.append(": ").append(what).append(": expected ").append(expected.str());
    m.append(", got ").append(actual.str());
    return dimension_error(m, expected, actual);
  }
  // A bound rather than a shape ("needs 129 dimensions, more than the 128 available"): the
  // message is the caller's, needed and available the counts it compares.
  [[nodiscard]] static dimension_error create(const std::string& message, std::size_t needed,
                                              std::size_t available) {
    return dimension_error(message, shape(needed), shape(available));
  }
  [[nodiscard]] const shape& expected() const noexcept { return expected_; }
  [[nodiscard]] const shape& actual() const noexcept { return actual_; }
  [[nodiscard]] std::size_t needed() const noexcept { return expected_.count(); }
  [[nodiscard]] std::size_t available() const noexcept { return actual_.count(); }

 private:
  dimension_error(const std::string& message, shape expected, shape actual)
      : error(message), expected_(expected), actual_(actual) {}
  shape expected_;
  shape actual_;
};

// A malformed tensor file (safetensors), or a stored tensor that is not what the caller asked
// for. `source()` names the file ("<memory>" for a buffer); `byte()` is the 0-based file offset
// of the offending place, or `format_error::npos` when the error has none (a shape check on a
// tensor already read, a duplicate add()); `tensor()` names the tensor, "" when the error
// concerns the file as a whole. what() reads "source: byte N: tensor 'name': reason", without
// "byte N: " when there is no byte and without "tensor 'name': " when there is no tensor;
// control bytes in it are shown as \xNN, so a name holding a NUL or a newline cannot cut or
// garble the message (source() and tensor() keep the exact text).
class format_error : public error {
 public:
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  [[nodiscard]] static format_error create(std::string_view source, std::size_t byte,
                                           std::string_view tensor, std::string_view reason);
  // The same, for an error tied to no byte of a file.
  [[nodiscard]] static format_error create(std::string_view source, std::string_view tensor,
                                           std::string_view reason) {
    return create(source, npos, tensor, reason);
  }
  [[nodiscard]] const std::string& source() const noexcept { return names_->source; }
  [[nodiscard]] std::size_t byte() const noexcept { return byte_; }
  [[nodiscard]] const std::string& tensor() const noexcept { return names_->tensor; }

 private:
  // Shared, so that copying the exception cannot throw.
  struct names {
    std::string source;
    std::string tensor;
  };
  format_error(const std::string& message, std::size_t byte, std::shared_ptr<const names> n)
      : error(message), byte_(byte), names_(std::move(n)) {}
  std::size_t byte_;
  std::shared_ptr<const names> names_;
};

inline format_error format_error::create(std::string_view source, std::size_t byte,
                                         std::string_view tensor, std::string_view reason) {
  std::string m;
  const auto append = [&m](std::string_view s) {
    constexpr char hex[] = "0123456789ABCDEF";
    for (const char ch : s) {
      const auto c = static_cast<unsigned char>(ch);
      if (c >= 0x20 && c != 0x7F)
        m += ch;
      else
        m += std::string("\\x") + hex[c >> 4] + hex[c & 15];
    }
  };
  append(source);
  m += ": ";
  if (byte != npos) m += "byte " + std::to_string(byte) + ": ";
  if (!tensor.empty()) {
    m += "tensor '";
    append(tensor);
    m += "': ";
  }
  append(reason);
  return format_error(
      m, byte, std::make_shared<const names>(names{std::string(source), std::string(tensor)}));
}

inline parse_error parse_error::create(std::string_view input, std::size_t byte,
                                       std::string_view reason) {
  if (byte > input.size()) byte = input.size();
  std::string m = "ltlf parse error at byte " + std::to_string(byte) + ": " + std::string(reason);
  // The line holding the offset, cut to a window so a 100 kB one-line formula stays readable.
  std::size_t begin = input.rfind('\n', byte == 0 ? 0 : byte - 1);
  begin = (begin == std::string_view::npos || input[begin] != '\n') ? 0 : begin + 1;
  if (byte < begin) begin = byte;
  std::size_t end = input.find('\n', byte);
  if (end == std::string_view::npos) end = input.size();
  constexpr std::size_t half_window = 60;
  std::string prefix, suffix;
  if (byte - begin > half_window) begin = byte - half_window, prefix = "...";
  if (end - byte > half_window) end = byte + half_window, suffix = "...";
  std::string_view line = input.substr(begin, end - begin);
  m += "\n  " + prefix + std::string(line) + suffix + "\n  " + std::string(prefix.size(), ' ');
  // Keep tabs so the caret lines up; count UTF-8 lead bytes only, one column per character.
  for (std::size_t i = begin; i < byte; ++i) {
    const auto c = static_cast<unsigned char>(input[i]);
    if ((c & 0xC0u) == 0x80u) continue;
    m += c == '\t' ? '\t' : ' ';
  }
  m += '^';
  return parse_error(m, byte);
}

}  // namespace ltldiff

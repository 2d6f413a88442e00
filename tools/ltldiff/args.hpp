// tools/ltldiff/args.hpp — what every ltldiff subcommand shares: the argument reader, the
// formula and data inputs (with the one-standard-input rule), numbers with ranges, CSV output
// and column padding.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/trace.hpp"
#include "number.hpp"

namespace ltldiff::cli {

// Thrown for a command line that does not fit the command: printed with the usage, exit 2.
class usage_error : public ltldiff::error {
 public:
  [[nodiscard]] static usage_error create(const std::string& message) {
    return usage_error(message);
  }

 private:
  using ltldiff::error::error;
};

// Flags and options are declared by the command before it reads positionals, so an unknown
// `--flag` is reported instead of being taken for a formula.
class args {
 public:
  args(std::string command, std::span<char*> argv);

  // True if `--name` was given (and consumes it).
  bool flag(std::string_view name);
  // The value of `name VALUE` (consumed), if given.
  std::optional<std::string> option(std::string_view name);
  // The remaining positionals; throws usage_error for leftover options or a wrong count.
  std::vector<std::string> positionals(std::size_t min, std::size_t max);

  [[nodiscard]] const std::string& command() const noexcept { return command_; }

 private:
  std::string command_;
  std::vector<std::string> items_;
};

// "a,b,c" → {"a", "b", "c"} (empty items kept, so errors can name them).
std::vector<std::string> split_list(const std::string& text);

// A whole file, or standard input for "-"; errors name the file and its kind `what`
// ("cannot open formula file 'x.ltl': No such file or directory").
std::string read_input(const std::string& path, std::string_view what);
// How messages name an input: "<stdin>" for "-".
std::string input_name(const std::string& path);

// A command's FORMULA (a positional, or `-f FILE`) followed by `data_count` (0 or 1) data
// positionals — a CSV file or '-' — where `compact_option` (e.g. "--trace"), when given on the
// command line, replaces the data positional. The positionals are counted and at most one
// input may be standard input before anything is read. Commands read their own flags first.
class formula_input {
 public:
  formula_input(args& a, std::size_t data_count = 0, std::string_view data_kind = "trace",
                std::optional<std::string_view> compact_option = std::nullopt);

  [[nodiscard]] const std::string& formula() const noexcept { return formula_; }
  [[nodiscard]] bool from_file() const noexcept { return from_file_; }
  // The data positional ("-" for standard input); only when there is one.
  [[nodiscard]] const std::string& data_path() const { return data_.value(); }
  [[nodiscard]] std::string data_text() const {
    return read_input(data_path(), data_kind_ + " file");
  }
  [[nodiscard]] const std::optional<std::string>& compact() const noexcept { return compact_; }

 private:
  std::string formula_;
  bool from_file_ = false;
  std::optional<std::string> data_;
  std::string data_kind_;
  std::optional<std::string> compact_;
};

// The trace of a check-like command: `--trace STEPS` over `atoms` (the formula's propositions,
// present even where no step names them; other names are accepted), or the CSV data input.
ltlf::trace read_trace(const formula_input& in, const std::vector<std::string>& atoms);

// `text` as a number of type T within [min, max]; otherwise usage_error naming `option`
// ("-k must be a whole number from 1 to 100, not 'ten'").
template <tools::number T>
T parse_number(std::string_view text, std::string_view option, T min = tools::lowest_number<T>,
               T max = tools::highest_number<T>) {
  if (const std::optional<T> v = tools::parse_number(text, min, max)) return *v;
  throw usage_error::create(std::string(option) + " must be " + tools::describe_number(min, max) +
                            ", not '" + std::string(text) + "'");
}
using tools::format_number;

// `name` as one CSV field (quoted when it holds a comma, a quote, a line break or edge spaces).
void append_csv_field(std::string& out, std::string_view name);

// `text` followed by spaces up to `width` columns, and at least one.
std::string padded(std::string_view text, std::size_t width);

}  // namespace ltldiff::cli

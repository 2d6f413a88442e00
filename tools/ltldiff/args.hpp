// tools/ltldiff/args.hpp — the small argument reader shared by the ltldiff subcommands.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ltldiff/error.hpp"

namespace ltldiff::cli {

// Thrown for a command line that does not fit the command: printed with the usage, exit 2.
class usage_error : public ltldiff::error {
 public:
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

// Reads a whole file, or standard input for "-"; errors name the file.
std::string read_file(const std::string& path);

// Where FORMULA comes from: `-f FILE` (read before the positionals are counted) or the first
// positional.
struct formula_input {
  explicit formula_input(args& a) : file(a.option("-f")) {}
  [[nodiscard]] std::size_t positionals_taken() const { return file ? 0 : 1; }
  [[nodiscard]] bool from_stdin() const { return file && *file == "-"; }
  // Reads the formula, consuming its positional if it is one.
  std::string take(std::vector<std::string>& positionals) const {
    if (file) return read_file(*file);
    std::string text = std::move(positionals.front());
    positionals.erase(positionals.begin());
    return text;
  }
  std::optional<std::string> file;
};

}  // namespace ltldiff::cli

#include "args.hpp"

#include <iostream>
#include <iterator>

#include "ltldiff/detail/read_file.hpp"
#include "ltldiff/ltlf/read_trace.hpp"

namespace ltldiff::cli {

args::args(std::string command, std::span<char*> argv) : command_(std::move(command)) {
  for (char* a : argv) items_.emplace_back(a);
}

bool args::flag(std::string_view name) {
  for (auto it = items_.begin(); it != items_.end(); ++it)
    if (*it == name) {
      items_.erase(it);
      return true;
    }
  return false;
}

std::optional<std::string> args::option(std::string_view name) {
  for (auto it = items_.begin(); it != items_.end(); ++it) {
    if (*it != name) continue;
    if (it + 1 == items_.end()) throw usage_error::create(std::string(name) + " needs a value");
    std::string value = *(it + 1);
    items_.erase(it, it + 2);
    return value;
  }
  return std::nullopt;
}

std::vector<std::string> args::positionals(std::size_t min, std::size_t max) {
  for (const std::string& a : items_)
    if (a.size() > 1 && a[0] == '-') throw usage_error::create("unknown option '" + a + "'");
  if (items_.size() < min) throw usage_error::create("missing argument");
  if (items_.size() > max) throw usage_error::create("unexpected argument '" + items_[max] + "'");
  return items_;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t begin = 0;;) {
    const std::size_t comma = text.find(',', begin);
    out.push_back(text.substr(begin, comma - begin));
    if (comma == std::string::npos) return out;
    begin = comma + 1;
  }
}

std::string read_input(const std::string& path, std::string_view what) {
  if (path != "-") return ltldiff::detail::read_file(path, what);
  std::string text{std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>()};
  if (std::cin.bad()) throw error::create("cannot read standard input");
  return text;
}

std::string input_name(const std::string& path) {
  return path == "-" ? "<stdin>" : path;
}

formula_input::formula_input(args& a, std::size_t data_count, std::string_view data_kind,
                             std::optional<std::string_view> compact_option)
    : data_kind_(data_kind) {
  const std::optional<std::string> file = a.option("-f");
  if (compact_option) compact_ = a.option(*compact_option);
  const std::size_t data_positionals = compact_ ? 0 : data_count;
  const std::size_t want = (file ? 0 : 1) + data_positionals;
  std::vector<std::string> pos = a.positionals(want, want);
  if (data_positionals) {
    data_ = pos.back();
    if (*data_ == "-" && file && *file == "-")
      throw usage_error::create("the formula and the " + std::string(data_kind) +
                                " cannot both come from standard input");
  }
  from_file_ = file.has_value();
  formula_ = file ? read_input(*file, "formula file") : pos.front();
}

ltlf::trace read_trace(const formula_input& in, const std::vector<std::string>& atoms) {
  if (in.compact()) return ltlf::parse_trace_string(*in.compact(), atoms, "--trace");
  return ltlf::parse_trace_csv(in.data_text(), input_name(in.data_path()));
}

void append_csv_field(std::string& out, std::string_view name) {
  // Quoted where the CSV reader would otherwise split, trim or skip it: a comma, a quote or a
  // line break inside, blanks at either end, or a leading '#' (a comment line).
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  const bool plain =
      name.find_first_of(",\"\r\n") == std::string_view::npos &&
      (name.empty() || (!blank(name.front()) && !blank(name.back()) && name.front() != '#'));
  if (plain) {
    out += name;
    return;
  }
  out += '"';
  for (char c : name) out += c == '"' ? std::string_view("\"\"") : std::string_view(&c, 1);
  out += '"';
}

std::string padded(std::string_view text, std::size_t width) {
  std::string out(text);
  out.append(text.size() < width ? width - text.size() : 1, ' ');
  return out;
}

}  // namespace ltldiff::cli

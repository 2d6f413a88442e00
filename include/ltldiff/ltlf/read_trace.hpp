// ltldiff/ltlf/read_trace.hpp — traces from CSV text and from the compact "a,b;;c" notation.
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ltldiff/detail/read_file.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/detail/lexer.hpp"
#include "ltldiff/ltlf/trace.hpp"

namespace ltldiff::ltlf {

namespace detail {

[[nodiscard]] inline bool is_blank(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\r';
}

// One CSV field: its text (quotes removed) and its 1-based column.
struct csv_field {
  std::string text;
  std::size_t column;
};

[[nodiscard]] inline std::vector<csv_field> split_csv_line(std::string_view source,
                                                           std::size_t line_no,
                                                           std::string_view line) {
  std::vector<csv_field> fields;
  std::size_t i = 0;
  const auto fail = [&](std::size_t at, std::string_view why) {
    throw trace_error::create(source, line_no, at + 1, why);
  };
  for (;;) {
    while (i < line.size() && is_blank(line[i])) ++i;
    csv_field f{{}, i + 1};
    if (i < line.size() && line[i] == '"') {
      const std::size_t open = i++;
      for (;; ++i) {
        if (i >= line.size()) fail(open, "unterminated quoted field");
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            f.text += '"';
            ++i;
            continue;
          }
          ++i;
          break;
        }
        f.text += line[i];
      }
      while (i < line.size() && is_blank(line[i])) ++i;
      if (i < line.size() && line[i] != ',') fail(i, "expected ',' after a quoted field");
    } else {
      const std::size_t begin = i;
      while (i < line.size() && line[i] != ',') ++i;
      std::size_t end = i;
      while (end > begin && is_blank(line[end - 1])) --end;
      f.text = std::string(line.substr(begin, end - begin));
    }
    fields.push_back(std::move(f));
    if (i >= line.size()) return fields;
    ++i;  // the ','
  }
}

[[nodiscard]] inline std::optional<bool> parse_bool_field(std::string_view s) noexcept {
  const auto ieq = [](std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if ((a[i] | 0x20) != b[i]) return false;
    return true;
  };
  if (s == "1" || ieq(s, "true")) return true;
  if (s == "0" || ieq(s, "false")) return false;
  return std::nullopt;
}

// Calls `record(line_no, line, fields)` for every CSV line that is not blank or a '#'
// comment (CRLF accepted); returns the number of the last such line (0 if none).
template <class Record>
std::size_t for_each_csv_record(std::string_view text, std::string_view source, Record record) {
  std::size_t line_no = 0, last_line = 0;
  for (std::size_t pos = 0; pos <= text.size();) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t first = 0;
    while (first < line.size() && is_blank(line[first])) ++first;
    if (first == line.size() || line[first] == '#') continue;
    last_line = line_no;
    record(line_no, line, split_csv_line(source, line_no, line));
  }
  return last_line;
}

// The header row: distinct, non-empty proposition names.
[[nodiscard]] inline std::vector<std::string> csv_header(std::string_view source,
                                                         std::size_t line_no,
                                                         const std::vector<csv_field>& fields) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const csv_field& f = fields[i];
    if (f.text.empty())
      throw trace_error::create(source, line_no, f.column, "empty proposition name in the header");
    for (std::size_t j = 0; j < names.size(); ++j)
      if (names[j] == f.text)
        throw trace_error::create(source, line_no, f.column,
                                  "duplicate proposition '" + f.text + "' (also column " +
                                      std::to_string(fields[j].column) + ")");
    names.push_back(f.text);
  }
  return names;
}

// A data row must have one field per header name.
inline void check_row_width(std::string_view source, std::size_t line_no, std::string_view line,
                            const std::vector<csv_field>& fields, std::size_t width) {
  if (fields.size() == width) return;
  const std::size_t col = fields.size() > width ? fields[width].column : line.size() + 1;
  throw trace_error::create(
      source, line_no, col,
      "expected " + std::to_string(width) + " values, found " + std::to_string(fields.size()));
}

}  // namespace detail

// CSV: a header row of proposition names, then one row per step of 0/1 or true/false
// (case-insensitive). Fields may be double-quoted ("" inside quotes is a quote); blank lines
// and lines starting with '#' are skipped; CRLF line ends are accepted. Errors name
// `source:line:column`.
[[nodiscard]] inline trace parse_trace_csv(std::string_view text,
                                           std::string_view source = "<csv>") {
  std::vector<std::string> names;
  std::vector<std::vector<bool>> rows;
  bool have_header = false;
  const std::size_t last_line = detail::for_each_csv_record(
      text, source, [&](std::size_t line_no, std::string_view line, const auto& fields) {
        if (!have_header) {
          names = detail::csv_header(source, line_no, fields);
          have_header = true;
          return;
        }
        detail::check_row_width(source, line_no, line, fields, names.size());
        std::vector<bool> row(names.size());
        for (std::size_t j = 0; j < fields.size(); ++j) {
          const auto v = detail::parse_bool_field(fields[j].text);
          if (!v)
            throw trace_error::create(source, line_no, fields[j].column,
                                      "expected 0, 1, true or false for '" + names[j] +
                                          "', found '" + fields[j].text + "'");
          row[j] = *v;
        }
        rows.push_back(std::move(row));
      });
  if (!have_header) throw trace_error::create(source, 1, 1, "missing header row");
  if (rows.empty())
    throw trace_error::create(source, last_line + 1, 1,
                              "no steps after the header (an empty trace has no verdict)");
  trace tr(std::move(names), rows.size());
  for (std::size_t t = 0; t < rows.size(); ++t)
    for (std::size_t p = 0; p < rows[t].size(); ++p)
      if (rows[t][p]) tr.set(p, t);
  return tr;
}

// Reads a whole file and parses it as CSV; errors name the file. (Standard input is the
// caller's to read: pass its text to parse_trace_csv.)
[[nodiscard]] inline trace read_trace_csv_file(const std::string& path) {
  return parse_trace_csv(ltldiff::detail::read_file(path, "trace file"), path);
}

namespace detail {

// The compact notation. The propositions are `names` (present even when never mentioned), then
// every other name in order of first mention.
[[nodiscard]] inline trace parse_compact(std::string_view text, std::string_view source,
                                         std::vector<std::string> names) {
  std::vector<std::vector<std::size_t>> steps(1);
  std::size_t i = 0;
  const auto fail = [&](std::size_t at, std::string_view why) {
    const std::size_t line_start = at == 0 ? 0 : text.rfind('\n', at - 1) + 1;  // npos + 1 == 0
    const auto line = static_cast<std::size_t>(std::count(text.begin(), text.begin() + at, '\n'));
    throw trace_error::create(source, line + 1, at - line_start + 1, why);
  };
  const auto skip_space = [&] {
    while (i < text.size() && (text[i] == '\n' || is_blank(text[i]))) ++i;
  };
  skip_space();
  if (i == text.size()) fail(i, "empty trace (an empty trace has no verdict)");
  // Grammar: step (';' step)*; step := ['{'] [name (',' name)*] ['}'].
  for (;;) {
    skip_space();
    const bool braced = i < text.size() && text[i] == '{';
    if (braced) ++i, skip_space();
    bool expect_name = false;
    for (;;) {
      skip_space();
      if (i >= text.size() || text[i] == ';' || text[i] == '}') {
        if (expect_name) fail(i, "expected a proposition after ','");
        break;
      }
      const std::size_t begin = i;
      std::string name;
      if (text[i] == '"') {
        quoted_name q = read_quoted_name(text, i);
        if (!q.error.empty()) fail(q.error_at, q.error);
        name = std::move(q.name);
        i = q.end;
      } else if (is_atom_start(text[i])) {
        i = bare_atom_end(text, i);
        name = std::string(text.substr(begin, i - begin));
        // As in formulas, a bare true or false is a constant, not a name.
        if (is_constant_word(name))
          fail(begin, "'" + name + "' is a constant; write \"" + name +
                          "\" for a proposition of that name");
      } else {
        fail(i, "expected a proposition name, found " +
                    describe_byte(static_cast<unsigned char>(text[i])));
      }
      const auto index =
          static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
      if (index == names.size()) names.push_back(std::move(name));
      steps.back().push_back(index);
      skip_space();
      expect_name = i < text.size() && text[i] == ',';
      if (expect_name)
        ++i;
      else if (i < text.size() && text[i] != ';' && text[i] != '}')
        fail(i, "expected ',' or ';', found " + describe_byte(static_cast<unsigned char>(text[i])));
    }
    if (braced) {
      if (i >= text.size() || text[i] != '}') fail(i, "expected '}'");
      ++i;
      skip_space();
    } else if (i < text.size() && text[i] == '}') {
      fail(i, "unmatched '}'");
    }
    if (i >= text.size()) break;
    if (text[i] != ';') fail(i, "expected ';' between steps");
    ++i;
    steps.emplace_back();
  }
  trace tr(std::move(names), steps.size());
  for (std::size_t t = 0; t < steps.size(); ++t)
    for (std::size_t p : steps[t]) tr.set(p, t);
  return tr;
}

}  // namespace detail

// Compact notation: steps separated by ';', the true propositions of a step separated by ','
// ("a,b;;c" is three steps: {a,b}, {}, {c}). A step may be wrapped in braces, so "{}" is a
// one-step trace where nothing holds. Names are written as in formulas: bare atoms or
// double-quoted strings. The propositions are the names mentioned, in order of first mention.
[[nodiscard]] inline trace parse_trace_string(std::string_view text) {
  return detail::parse_compact(text, "<trace>", {});
}

// The same, with `propositions` first: they are part of the trace even where no step names
// them (false throughout), so a formula over them can be evaluated on it. Other names are
// accepted too and follow in order of first mention — a recorded run carries more signals than
// one formula reads. `source` names the input in error messages.
[[nodiscard]] inline trace parse_trace_string(std::string_view text,
                                              const std::vector<std::string>& propositions,
                                              std::string_view source = "<trace>") {
  detail::check_propositions(propositions);
  return detail::parse_compact(text, source, propositions);
}

// The trace in compact notation (braced steps), the inverse of parse_trace_string.
[[nodiscard]] inline std::string to_string(const trace& tr) {
  std::string out;
  for (std::size_t t = 0; t < tr.length(); ++t) {
    out += t ? ";{" : "{";
    bool first = true;
    for (std::size_t p = 0; p < tr.propositions().size(); ++p) {
      if (!tr.get(p, t)) continue;
      if (!first) out += ',';
      first = false;
      detail::append_atom(out, tr.propositions()[p]);
    }
    out += '}';
  }
  return out;
}

}  // namespace ltldiff::ltlf

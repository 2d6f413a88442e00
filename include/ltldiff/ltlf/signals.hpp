// ltldiff/ltlf/signals.hpp — real-valued predicate signals: an owning T×P table and its CSV
// reader (header of proposition names, one row of numbers per step).
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/read_trace.hpp"
#include "ltldiff/ltlf/robustness.hpp"

namespace ltldiff::ltlf {

// Row-major: values[t * propositions.size() + p]. Invariant: at least one step; names
// distinct and non-empty.
template <class Scalar = double>
struct signal_table {
  std::vector<std::string> propositions;
  std::vector<Scalar> values;

  [[nodiscard]] std::size_t steps() const noexcept {
    return propositions.empty() ? 0 : values.size() / propositions.size();
  }
  [[nodiscard]] signal_view<Scalar> view() const noexcept {
    return signal_view<Scalar>::row_major(values.data(), steps(), propositions);
  }
};

// CSV as for traces (quoted fields, '#' comments, blank lines, CRLF), with real numbers:
// decimal or scientific, "inf", "-inf". Errors name source:line:column.
[[nodiscard]] inline signal_table<double> parse_signals_csv(std::string_view text,
                                                            std::string_view source = "<csv>") {
  signal_table<double> out;
  std::size_t line_no = 0, last_line = 0;
  bool have_header = false;
  for (std::size_t pos = 0; pos <= text.size();) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t first = 0;
    while (first < line.size() && detail::is_blank(line[first])) ++first;
    if (first == line.size() || line[first] == '#') continue;
    last_line = line_no;
    const auto fields = detail::split_csv_line(source, line_no, line);
    if (!have_header) {
      have_header = true;
      for (const auto& f : fields) {
        if (f.text.empty())
          throw trace_error::create(source, line_no, f.column, "empty proposition name in the header");
        for (const auto& n : out.propositions)
          if (n == f.text)
            throw trace_error::create(source, line_no, f.column, "duplicate proposition '" + f.text + "'");
        out.propositions.push_back(f.text);
      }
      continue;
    }
    if (fields.size() != out.propositions.size()) {
      const std::size_t col = fields.size() > out.propositions.size()
                                  ? fields[out.propositions.size()].column
                                  : line.size() + 1;
      throw trace_error::create(source, line_no, col,
                                "expected " + std::to_string(out.propositions.size()) +
                                    " values, found " + std::to_string(fields.size()));
    }
    for (std::size_t j = 0; j < fields.size(); ++j) {
      const std::string& s = fields[j].text;
      double v = 0;
      const char* b = s.data();
      const char* e = s.data() + s.size();
      if (!s.empty() && *b == '+') ++b;
      const auto [p, ec] = std::from_chars(b, e, v);
      if (s.empty() || ec != std::errc() || p != e || std::isnan(v))
        throw trace_error::create(source, line_no, fields[j].column,
                                  "expected a number for '" + out.propositions[j] + "', found '" + s + "'");
      out.values.push_back(v);
    }
  }
  if (!have_header) throw trace_error::create(source, 1, 1, "missing header row");
  if (out.values.empty())
    throw trace_error::create(source, last_line + 1, 1, "no steps after the header (an empty signal has no value)");
  return out;
}

}  // namespace ltldiff::ltlf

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
  bool have_header = false;
  const std::size_t last_line = detail::for_each_csv_record(
      text, source, [&](std::size_t line_no, std::string_view line, const auto& fields) {
        if (!have_header) {
          out.propositions = detail::csv_header(source, line_no, fields);
          have_header = true;
          return;
        }
        detail::check_row_width(source, line_no, line, fields, out.propositions.size());
        for (std::size_t j = 0; j < fields.size(); ++j) {
          const std::string& s = fields[j].text;
          double v = 0;
          const char* b = s.data();
          const char* e = s.data() + s.size();
          if (!s.empty() && *b == '+') ++b;
          const auto [p, ec] = std::from_chars(b, e, v);
          if (s.empty() || ec != std::errc() || p != e || std::isnan(v))
            throw trace_error::create(
                source, line_no, fields[j].column,
                "expected a number for '" + out.propositions[j] + "', found '" + s + "'");
          out.values.push_back(v);
        }
      });
  if (!have_header) throw trace_error::create(source, 1, 1, "missing header row");
  if (out.values.empty())
    throw trace_error::create(source, last_line + 1, 1,
                              "no steps after the header (an empty signal has no value)");
  return out;
}

}  // namespace ltldiff::ltlf

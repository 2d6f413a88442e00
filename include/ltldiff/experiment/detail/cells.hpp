// ltldiff/experiment/detail/cells.hpp — finding cells by (task, method, demos), the order the
// tables list them in, and a plain markdown table writer.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/experiment/cell_result.hpp"
#include "ltldiff/experiment/paper_results.hpp"

namespace ltldiff::experiment::detail {

// "task pick_meat, method base, 50 demos": how errors name a cell.
[[nodiscard]] inline std::string cell_name(const cell_result& c) {
  return "task " + c.task + ", method " + c.method + ", " + std::to_string(c.demos) + " demos";
}

[[nodiscard]] inline bool same_cell(const cell_result& a, const cell_result& b) noexcept {
  return a.task == b.task && a.method == b.method && a.demos == b.demos;
}

// ltldiff::error "<where>: two cells for task T, method M, N demos" if two cells share a key.
inline void check_unique(std::span<const cell_result> cells, std::string_view where) {
  for (std::size_t i = 0; i < cells.size(); ++i)
    for (std::size_t j = i + 1; j < cells.size(); ++j)
      if (same_cell(cells[i], cells[j]))
        throw error::create(std::string(where) + ": two cells for " + cell_name(cells[i]));
}

// The cell for (task, method, demos), or nullptr.
[[nodiscard]] inline const cell_result* find_cell(std::span<const cell_result> cells,
                                                  std::string_view task, std::string_view method,
                                                  std::size_t demos) noexcept {
  for (const cell_result& c : cells)
    if (c.task == task && c.method == method && c.demos == demos) return &c;
  return nullptr;
}

// The paper's row order, then other tasks by name; within a task the methods' order, then the
// demonstration count.
[[nodiscard]] inline std::vector<const cell_result*> table_order(
    std::span<const cell_result> cells) {
  const auto key = [](const cell_result* c) {
    std::size_t row = paper_tasks.size();
    for (std::size_t k = 0; k < paper_tasks.size(); ++k)
      if (paper_tasks[k].task == c->task) row = k;
    return std::make_tuple(row, std::string_view(c->task), method_index(c->method), c->demos);
  };
  std::vector<const cell_result*> order;
  for (const cell_result& c : cells) order.push_back(&c);
  std::stable_sort(order.begin(), order.end(),
                   [&](const cell_result* a, const cell_result* b) { return key(a) < key(b); });
  return order;
}

// Text safe in a markdown table cell: '|' would end the cell, a newline the row.
[[nodiscard]] inline std::string markdown_cell(std::string_view text) {
  std::string s;
  for (const char c : text) {
    if (c == '|')
      s += "\\|";
    else
      s += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return s;
}

// A GitHub markdown table: the header, an alignment row (`align[k]` is ":--", "--:" or ":-:"),
// the rows; every line ends in '\n'. Cells are written as given (markdown_cell them first).
[[nodiscard]] inline std::string markdown_table(const std::vector<std::string>& header,
                                                const std::vector<std::string>& align,
                                                const std::vector<std::vector<std::string>>& rows) {
  const auto line = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const std::string& c : cells) s += " " + c + " |";
    return s + "\n";
  };
  std::string out = line(header);
  out += "|";
  for (const std::string& a : align) out += a + "|";
  out += "\n";
  for (const std::vector<std::string>& r : rows) out += line(r);
  return out;
}

}  // namespace ltldiff::experiment::detail

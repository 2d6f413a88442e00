// ltldiff/experiment/tables.hpp — cell results into the paper's tables: collect() reads a
// folder of cell files; table1_markdown and table2_markdown lay them out as the paper's Tables 1
// and 2, ours beside the paper's; cells_markdown lists every figure of every cell.
#pragma once

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/experiment/cell_result.hpp"
#include "ltldiff/experiment/detail/cells.hpp"
#include "ltldiff/experiment/detail/text.hpp"
#include "ltldiff/experiment/paper_results.hpp"

namespace ltldiff::experiment {

// Every *.json file directly in `dir` (not in its subfolders), in the order of their names, read
// as a cell (read_cell: errors name the file and field). Two files holding the same (task,
// method, demos) are an ltldiff::error naming both; so is a `dir` that is not a folder.
[[nodiscard]] inline std::vector<cell_result> collect(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& why) {
    return error::create("cannot collect cells from '" + dir.string() + "': " + why);
  };
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw fail(fs::exists(dir, ec) ? "not a folder" : "no such folder");
  std::vector<fs::path> files;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".json" && it->is_regular_file(ec)) files.push_back(it->path());
  if (ec) throw fail(ec.message());
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return a.filename().string() < b.filename().string();
  });
  std::vector<cell_result> cells;
  std::map<std::tuple<std::string, std::string, std::size_t>, fs::path> seen;
  for (const fs::path& file : files) {
    cell_result c = read_cell(file);
    const auto [at, added] = seen.try_emplace({c.task, c.method, c.demos}, file);
    if (!added)
      throw error::create(file.string() + ": the same cell (" + detail::cell_name(c) + ") as " +
                          at->second.string());
    cells.push_back(std::move(c));
  }
  return cells;
}

namespace detail {

// The episode counts of `used` as the tables' notes say them: "100 episodes", "20 to 100
// episodes".
[[nodiscard]] inline std::string episodes_phrase(const std::vector<const cell_result*>& used) {
  std::set<std::size_t> counts;
  for (const cell_result* c : used) counts.insert(c->episodes);
  if (counts.empty()) return "episodes";
  if (counts.size() == 1) return std::to_string(*counts.begin()) + " episodes";
  return std::to_string(*counts.begin()) + " to " + std::to_string(*counts.rbegin()) + " episodes";
}

// "ours (paper)": ours as a rounded percentage or "–", `mark` after it, then the paper's in
// parentheses when it has one.
[[nodiscard]] inline std::string entry(std::optional<long> ours, std::string_view mark,
                                       std::optional<int> paper) {
  std::string s = ours ? std::to_string(*ours) : "–";
  s += mark;
  if (paper) s += " (" + std::to_string(*paper) + ")";
  return s;
}

// A table in the paper's layout for `methods` (keys): rows by agent-count group, each group
// closed by its Average row; columns paper_demos × methods. Cells of other tasks or demo counts
// are not shown (cells_markdown lists them).
[[nodiscard]] inline std::string paper_table(std::span<const cell_result> cells,
                                             const std::vector<std::string_view>& methods,
                                             std::string_view where) {
  check_unique(cells, where);
  std::vector<std::string> header{"Agents", "Task"}, align{":--", ":--"};
  for (const std::size_t d : paper_demos)
    for (const std::string_view m : methods) {
      header.push_back(std::to_string(d) + " · " + std::string(method_title(m)));
      align.push_back(":-:");
    }
  std::vector<std::vector<std::string>> rows;
  std::vector<const cell_result*> used;
  bool partial_average = false;
  const auto ours = [](const cell_result* c) -> std::optional<long> {
    if (!c || c->episodes == 0) return std::nullopt;
    return static_cast<long>(percent(c->successes, c->episodes));
  };
  for (std::size_t k = 0; k < paper_tasks.size();) {
    const std::size_t agents = paper_tasks[k].agents;
    std::size_t group_end = k;
    while (group_end < paper_tasks.size() && paper_tasks[group_end].agents == agents) ++group_end;
    for (std::size_t t = k; t < group_end; ++t) {
      const paper_task& p = paper_tasks[t];
      std::vector<std::string> row{t == k ? std::to_string(agents) + "-agent" : "",
                                   std::string(p.title)};
      for (const std::size_t d : paper_demos)
        for (const std::string_view m : methods) {
          const cell_result* c = find_cell(cells, p.task, m, d);
          if (c && c->episodes) used.push_back(c);
          row.push_back(entry(ours(c), "", paper_rate(p.task, m, d)));
        }
      rows.push_back(std::move(row));
    }
    std::vector<std::string> average{"", "Average"};
    for (const std::size_t d : paper_demos)
      for (const std::string_view m : methods) {
        double sum = 0;
        std::size_t present = 0;
        for (std::size_t t = k; t < group_end; ++t)
          if (const cell_result* c = find_cell(cells, paper_tasks[t].task, m, d);
              c && c->episodes) {
            sum += 100.0 * static_cast<double>(c->successes) / static_cast<double>(c->episodes);
            ++present;
          }
        const bool partial = present > 0 && present < group_end - k;
        partial_average = partial_average || partial;
        average.push_back(
            entry(present ? std::optional<long>(round_half_up(sum / static_cast<double>(present)))
                          : std::nullopt,
                  partial ? "†" : "", paper_average_rate(agents, m, d)));
      }
    rows.push_back(std::move(average));
    k = group_end;
  }
  std::string out = markdown_table(header, align, rows);
  out += "\nSuccess rate (%) over each cell's " + episodes_phrase(used) +
         ": ours (kinematic world, low-dimensional state), then the paper's in parentheses "
         "(SAPIEN, RGB observations); – where there is no cell. Ours is successes / episodes "
         "rounded half up; Average is the mean over the group's tasks present, rounded half up, "
         "beside the paper's printed average";
  if (partial_average) out += "; † marks an average over fewer tasks than the group has";
  if (std::find(methods.begin(), methods.end(), "shielded") != methods.end())
    out += "; Shielded, the shielded closed loop, is not one of the paper's methods";
  if (std::find(methods.begin(), methods.end(), "no_dfa_state") != methods.end())
    out +=
        "; No DFA state, LTLDiff with g_φ not told the DFA state after the history, is not "
        "one of the paper's ablations";
  out += ".\n";
  return out;
}

}  // namespace detail

// The paper's Table 1 with our numbers: Base, LTLDoG-R and LTLDiff for 50, 100 and 150
// demonstrations, each entry "ours (paper)" in percent ("63 (32)", "– (32)" without a cell),
// rows grouped by agent count with an Average row per group, and a line under the table saying
// what the numbers are. If any cell is of the shielded method, a Shielded column follows
// LTLDiff in each demonstration count (ours only). Two cells with the same (task, method,
// demos) are an ltldiff::error.
[[nodiscard]] inline std::string table1_markdown(std::span<const cell_result> cells) {
  std::vector<std::string_view> methods(table1_methods.begin(), table1_methods.end());
  if (std::any_of(cells.begin(), cells.end(),
                  [](const cell_result& c) { return c.method == "shielded"; }))
    methods.push_back("shielded");
  return detail::paper_table(cells, methods, "ltldiff::experiment::table1_markdown");
}

// The paper's Table 2 (the Gen and Train ablations) with our numbers, laid out as Table 1.
// If any cell is of the no_dfa_state ablation, its column follows Train (ours only).
[[nodiscard]] inline std::string table2_markdown(std::span<const cell_result> cells) {
  std::vector<std::string_view> methods(table2_methods.begin(), table2_methods.end());
  if (std::any_of(cells.begin(), cells.end(),
                  [](const cell_result& c) { return c.method == "no_dfa_state"; }))
    methods.push_back("no_dfa_state");
  return detail::paper_table(cells, methods, "ltldiff::experiment::table2_markdown");
}

// Every figure of every cell, in the tables' order (the paper's tasks first): one row per cell
// with its Wilson interval, satisfaction, collisions, steps, training and wall time; then, for
// the cells that have them, a row per formula variant, and a row per proposition with the
// episodes in which it never held. Each table is followed by a line saying what its columns are.
[[nodiscard]] inline std::string cells_markdown(std::span<const cell_result> cells) {
  using detail::fixed;
  using detail::markdown_cell;
  detail::check_unique(cells, "ltldiff::experiment::cells_markdown");
  const std::vector<const cell_result*> order = detail::table_order(cells);
  const auto rate = [](std::size_t count, std::size_t episodes) -> std::string {
    return episodes ? std::to_string(detail::percent(count, episodes)) : "–";
  };
  const auto lead = [&](const cell_result& c) {
    return std::vector<std::string>{markdown_cell(c.title), markdown_cell(method_title(c.method)),
                                    std::to_string(c.demos)};
  };
  std::vector<std::vector<std::string>> rows;
  for (const cell_result* c : order) {
    std::vector<std::string> row = lead(*c);
    row.push_back(std::to_string(c->episodes));
    row.push_back(rate(c->successes, c->episodes));
    row.push_back(fixed(100 * c->ci95[0], 1) + "–" + fixed(100 * c->ci95[1], 1));
    row.push_back(rate(c->satisfied, c->episodes));
    row.push_back(std::to_string(c->collision_episodes));
    row.push_back(fixed(c->mean_steps, 1));
    row.push_back(std::to_string(c->networks_trained));
    row.push_back(std::to_string(c->training_steps));
    row.push_back(fixed(c->wall_s, 1));
    rows.push_back(std::move(row));
  }
  std::string out = detail::markdown_table(
      {"Task", "Method", "Demos", "Episodes", "Success %", "95 % CI", "Satisfied %", "Collisions",
       "Mean steps", "Trained", "Steps/network", "Wall s"},
      {":--", ":--", "--:", "--:", "--:", ":-:", "--:", "--:", "--:", "--:", "--:", "--:"}, rows);
  out +=
      "\nSuccess: RoboFactory's check passed; 95 % CI: its Wilson interval (%); Satisfied: the "
      "executed proposition trace satisfies the task's formula; Collisions: episodes with a "
      "collision; Mean steps: world steps per episode; Trained: networks trained for the cell "
      "(the others came from the cache); Steps/network: training steps per network; Wall s: the "
      "cell's wall time, training included.\n";

  rows.clear();
  for (const cell_result* c : order)
    for (const variant_result& v : c->variants) {
      std::vector<std::string> row = lead(*c);
      row.push_back(markdown_cell(v.variant));
      row.push_back(std::to_string(v.episodes));
      row.push_back(rate(v.successes, v.episodes));
      row.push_back(rate(v.satisfied, v.episodes));
      rows.push_back(std::move(row));
    }
  if (!rows.empty()) {
    out += '\n';
    out += detail::markdown_table(
        {"Task", "Method", "Demos", "Variant", "Episodes", "Success %", "Satisfied %"},
        {":--", ":--", "--:", ":--", "--:", "--:", "--:"}, rows);
    out +=
        "\nPer formula variant: the policy told that variant's z_φ; Satisfied: the executed "
        "trace satisfies that variant's formula.\n";
  }

  rows.clear();
  for (const cell_result* c : order)
    for (const auto& [name, count] : c->proposition_failures) {
      std::vector<std::string> row = lead(*c);
      row.push_back(markdown_cell(name));
      row.push_back(std::to_string(count) + " / " + std::to_string(c->episodes));
      rows.push_back(std::move(row));
    }
  if (!rows.empty()) {
    out += '\n';
    out += detail::markdown_table({"Task", "Method", "Demos", "Proposition", "Never held"},
                                  {":--", ":--", "--:", ":--", "--:"}, rows);
    out += "\nNever held: the episodes in which the proposition was false at every step.\n";
  }
  return out;
}

}  // namespace ltldiff::experiment

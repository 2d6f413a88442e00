// ltldiff/experiment/paper_results.hpp — the paper's success rates as data: Table 1 (Base,
// LTLDoG-R, LTLDiff) and Table 2 (the Gen and Train ablations) for 50, 100 and 150
// demonstrations, per task in the paper's row order, with the group averages it prints.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "ltldiff/experiment/cell_result.hpp"

namespace ltldiff::experiment {

// The demonstration counts of the paper's columns.
inline constexpr std::array<std::size_t, 3> paper_demos{50, 100, 150};
// The methods of each table, in its column order within a demonstration count.
inline constexpr std::array<std::string_view, 3> table1_methods{"base", "ltldog_r", "ltldiff"};
inline constexpr std::array<std::string_view, 2> table2_methods{"gen", "train"};

// One row of the paper's tables. Rates are in percent, as printed; indices [d][m] are
// paper_demos[d] and table1_methods[m] (table2_methods[m]).
struct paper_task {
  std::string_view task;   // arm::task::name: "pick_meat"
  std::string_view title;  // the row's name: "Pick Meat"
  std::size_t agents = 1;
  std::array<std::array<int, 3>, 3> table1{};
  std::array<std::array<int, 2>, 3> table2{};
};

// The "Average" row of an agent-count group, as printed (the mean of the group's rows rounded
// half up, which the tests check).
struct paper_average {
  std::size_t agents = 1;
  std::array<std::array<int, 3>, 3> table1{};
  std::array<std::array<int, 2>, 3> table2{};
};

// The paper's rows in its order, grouped by agent count (arm::all_tasks() follows RoboFactory's
// order instead, with Lift Barrier before Pass Shoe). Source: the paper's Table 1
// (tab:success-rate) and Table 2 (tab:ablation).
inline constexpr std::array<paper_task, 11> paper_tasks{{
    {"pick_meat",
     "Pick Meat",
     1,
     {{{32, 65, 80}, {61, 82, 93}, {58, 76, 87}}},
     {{{45, 74}, {72, 86}, {68, 80}}}},
    {"stack_cube",
     "Stack Cube",
     1,
     {{{17, 13, 9}, {38, 27, 18}, {44, 32, 21}}},
     {{{6, 7}, {10, 15}, {12, 20}}}},
    {"strike_cube",
     "Strike Cube",
     1,
     {{{26, 66, 80}, {42, 55, 64}, {40, 62, 75}}},
     {{{55, 74}, {52, 59}, {60, 69}}}},
    {"pass_shoe",
     "Pass Shoe",
     2,
     {{{9, 5, 0}, {20, 12, 3}, {12, 9, 7}}},
     {{{1, 0}, {5, 3}, {10, 7}}}},
    {"place_food",
     "Place Food",
     2,
     {{{5, 18, 25}, {23, 23, 23}, {20, 23, 25}}},
     {{{15, 23}, {20, 22}, {23, 23}}}},
    {"lift_barrier",
     "Lift Barrier",
     2,
     {{{24, 67, 81}, {60, 82, 92}, {58, 84, 96}}},
     {{{60, 75}, {70, 85}, {75, 89}}}},
    {"two_robots_stack_cube",
     "Two Robots Stack Cube",
     2,
     {{{14, 22, 27}, {27, 32, 35}, {20, 48, 60}}},
     {{{18, 25}, {30, 33}, {45, 56}}}},
    {"camera_alignment",
     "Camera Alignment",
     3,
     {{{7, 45, 56}, {10, 60, 73}, {19, 55, 67}}},
     {{{10, 52}, {40, 67}, {55, 62}}}},
    {"three_robots_stack_cube",
     "Three Robots Stack Cube",
     3,
     {{{8, 9, 10}, {2, 3, 3}, {22, 14, 7}}},
     {{{8, 9}, {1, 3}, {2, 7}}}},
    {"take_photo",
     "Take Photo",
     4,
     {{{5, 9, 12}, {8, 10, 12}, {20, 16, 24}}},
     {{{6, 9}, {6, 11}, {7, 12}}}},
    {"long_pipeline_delivery",
     "Long Pipeline Delivery",
     4,
     {{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}},
     {{{0, 0}, {0, 0}, {0, 0}}}},
}};

inline constexpr std::array<paper_average, 4> paper_averages{{
    {1, {{{25, 48, 56}, {47, 55, 58}, {47, 57, 61}}}, {{{35, 52}, {45, 53}, {47, 56}}}},
    {2, {{{13, 28, 33}, {33, 37, 38}, {28, 41, 47}}}, {{{24, 31}, {31, 36}, {38, 44}}}},
    {3, {{{8, 27, 33}, {6, 32, 38}, {21, 35, 37}}}, {{{9, 31}, {21, 35}, {29, 35}}}},
    {4, {{{3, 5, 6}, {4, 5, 6}, {10, 8, 12}}}, {{{3, 5}, {3, 6}, {4, 6}}}},
}};

// The paper's row for `task`, or nullptr if the paper has none.
[[nodiscard]] constexpr const paper_task* find_paper_task(std::string_view task) noexcept {
  for (const paper_task& t : paper_tasks)
    if (t.task == task) return &t;
  return nullptr;
}

namespace detail {

[[nodiscard]] constexpr std::optional<std::size_t> paper_demo_index(std::size_t demos) noexcept {
  for (std::size_t d = 0; d < paper_demos.size(); ++d)
    if (paper_demos[d] == demos) return d;
  return std::nullopt;
}

// The entry of table1 / table2 (of a row or an average) for method and demos, if the paper
// has one.
template <class Row>
[[nodiscard]] constexpr std::optional<int> paper_entry(const Row& row, std::string_view method,
                                                       std::size_t demos) noexcept {
  const std::optional<std::size_t> d = paper_demo_index(demos);
  if (!d) return std::nullopt;
  for (std::size_t m = 0; m < table1_methods.size(); ++m)
    if (table1_methods[m] == method) return row.table1[*d][m];
  for (std::size_t m = 0; m < table2_methods.size(); ++m)
    if (table2_methods[m] == method) return row.table2[*d][m];
  return std::nullopt;
}

}  // namespace detail

// The paper's success rate (%) for a cell: nothing for a task, method (shielded) or demo count
// the paper does not report.
[[nodiscard]] constexpr std::optional<int> paper_rate(std::string_view task,
                                                      std::string_view method,
                                                      std::size_t demos) noexcept {
  // No pointer from find_paper_task: GCC's -fsanitize=null makes comparing it with nullptr
  // non-constant, and this is used in constant expressions.
  for (const paper_task& t : paper_tasks)
    if (t.task == task) return detail::paper_entry(t, method, demos);
  return std::nullopt;
}

// The paper's printed group average (%) for the tasks with `agents` agents.
[[nodiscard]] constexpr std::optional<int> paper_average_rate(std::size_t agents,
                                                              std::string_view method,
                                                              std::size_t demos) noexcept {
  for (const paper_average& a : paper_averages)
    if (a.agents == agents) return detail::paper_entry(a, method, demos);
  return std::nullopt;
}

}  // namespace ltldiff::experiment

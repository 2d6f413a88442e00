// ltldiff/arm/tasks.hpp — the paper's eleven RoboFactory tasks, by name.
#pragma once

#include <algorithm>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "ltldiff/arm/task.hpp"
#include "ltldiff/arm/tasks/pick_meat.hpp"
// group A: the cube tasks
// group B: barrier, shoes and food
// group C: the camera tasks
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

// Every task, in the order of RoboFactory's list (robofactory-tasks.md, summary table).
[[nodiscard]] inline const std::vector<task>& all_tasks() {
  static const std::vector<task> tasks = [] {
    std::vector<task> v{
        tasks::pick_meat(),
        // group A entries
        // group B entries
        // group C entries
    };
    constexpr std::string_view order[] = {"pick_meat",
                                          "stack_cube",
                                          "strike_cube",
                                          "lift_barrier",
                                          "pass_shoe",
                                          "place_food",
                                          "two_robots_stack_cube",
                                          "camera_alignment",
                                          "three_robots_stack_cube",
                                          "take_photo",
                                          "long_pipeline_delivery"};
    const auto rank = [&](const task& t) {
      return std::find(std::begin(order), std::end(order), t.name) - std::begin(order);
    };
    std::stable_sort(v.begin(), v.end(),
                     [&](const task& a, const task& b) { return rank(a) < rank(b); });
    return v;
  }();
  return tasks;
}

// The task called `name`; ltldiff::error listing the names if there is none.
[[nodiscard]] inline const task& find_task(std::string_view name) {
  for (const task& t : all_tasks())
    if (t.name == name) return t;
  std::string known;
  for (const task& t : all_tasks()) known += (known.empty() ? "" : ", ") + t.name;
  throw error::create("no task '" + std::string(name) + "' (tasks: " + known + ")");
}

}  // namespace ltldiff::arm

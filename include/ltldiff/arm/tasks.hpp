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
#include "ltldiff/arm/tasks/stack_cube.hpp"
#include "ltldiff/arm/tasks/strike_cube.hpp"
#include "ltldiff/arm/tasks/three_robots_stack_cube.hpp"
#include "ltldiff/arm/tasks/two_robots_stack_cube.hpp"
// group B: barrier, shoes and food
#include "ltldiff/arm/tasks/lift_barrier.hpp"
#include "ltldiff/arm/tasks/long_pipeline_delivery.hpp"
#include "ltldiff/arm/tasks/pass_shoe.hpp"
#include "ltldiff/arm/tasks/place_food.hpp"
// group C: the camera tasks
#include "ltldiff/arm/tasks/camera_alignment.hpp"
#include "ltldiff/arm/tasks/take_photo.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

// Every task, in the order of RoboFactory's list (robofactory-tasks.md, summary table).
[[nodiscard]] inline const std::vector<task>& all_tasks() {
  static const std::vector<task> tasks = [] {
    std::vector<task> v{
        tasks::pick_meat(),
        // group A entries
        tasks::stack_cube(),
        tasks::strike_cube(),
        tasks::two_robots_stack_cube(),
        tasks::three_robots_stack_cube(),
        // group B entries
        tasks::lift_barrier(),
        tasks::pass_shoe(),
        tasks::place_food(),
        tasks::long_pipeline_delivery(),
        // group C entries
        tasks::camera_alignment(),
        tasks::take_photo(),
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

// ltldiff/arm/tasks.hpp — the paper's eleven RoboFactory tasks, by name.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "ltldiff/arm/task.hpp"
#include "ltldiff/arm/tasks/camera_alignment.hpp"
#include "ltldiff/arm/tasks/lift_barrier.hpp"
#include "ltldiff/arm/tasks/long_pipeline_delivery.hpp"
#include "ltldiff/arm/tasks/pass_shoe.hpp"
#include "ltldiff/arm/tasks/pick_meat.hpp"
#include "ltldiff/arm/tasks/place_food.hpp"
#include "ltldiff/arm/tasks/stack_cube.hpp"
#include "ltldiff/arm/tasks/strike_cube.hpp"
#include "ltldiff/arm/tasks/take_photo.hpp"
#include "ltldiff/arm/tasks/three_robots_stack_cube.hpp"
#include "ltldiff/arm/tasks/two_robots_stack_cube.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

// Every task, in the order of RoboFactory's list (robofactory-tasks.md, summary table).
[[nodiscard]] inline const std::vector<task>& all_tasks() {
  static const std::vector<task> tasks{tasks::pick_meat(),
                                       tasks::stack_cube(),
                                       tasks::strike_cube(),
                                       tasks::lift_barrier(),
                                       tasks::pass_shoe(),
                                       tasks::place_food(),
                                       tasks::two_robots_stack_cube(),
                                       tasks::camera_alignment(),
                                       tasks::three_robots_stack_cube(),
                                       tasks::take_photo(),
                                       tasks::long_pipeline_delivery()};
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

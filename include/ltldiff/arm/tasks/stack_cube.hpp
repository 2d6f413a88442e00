// ltldiff/arm/tasks/stack_cube.hpp — Stack Cube (1 agent): pick up the blue cube A and set it
// down on the cube B (robofactory-tasks.md §3).
#pragma once

#include "ltldiff/arm/tasks/common.hpp"

namespace ltldiff::arm::tasks {

[[nodiscard]] inline task stack_cube() {
  task t;
  t.name = "stack_cube";
  t.title = "Stack Cube";
  t.agents = 1;
  t.max_steps = 200;
  t.formula = "G(!p2 -> (!p2 U p1)) & G(p1 -> X(F p2)) & G(p2 -> (p3 & p4))";
  t.success_text = "cubeA on cubeB: ‖xy(A − B)‖ ≤ 0.03328 and |z_A − z_B − 0.04| ≤ 0.005";
  constexpr std::size_t a = 0, b = 1;
  t.make_scene = [](std::mt19937_64& e) {
    scene s;
    s.arms = {base_at(-0.615, 0, 0)};
    const double ax = draw(e, -0.15, 0.1), ay = draw(e, -0.05, 0.1), ayaw = draw_yaw(e);
    const double bx = draw(e, 0, 0.1), by = draw(e, -0.05, 0.1), byaw = draw_yaw(e);
    s.objects = {cube("cubeA", ax, ay, ayaw), cube("cubeB", bx, by, byaw)};
    return s;
  };
  t.success = [](const world& w) { return on_top(w, a, b); };
  t.propositions = {
      {"p1", "blue cube grasped", "panda-0 holds cubeA (blue)",
       [](const margin_context& c) { return held(c, 0, a); }},
      {"p2", "blue cube placed on red cube",
       "cubeA on cubeB (the code's test: ‖xy(A − B)‖ ≤ 0.03328 and |z_A − z_B − 0.04| ≤ 0.005; "
       "cubeB is pink-magenta in the code)",
       [](const margin_context& c) { return on_top(c, a, b); }},
      {"p3", "blue and red cubes aligned", "‖xy(A − B)‖ ≤ 0.03328 (the xy part of p2)",
       [](const margin_context& c) { return on_top_xy_margin(c, a, b); }},
      {"p4", "blue cube above red cube", "z_A > z_B (margin z_A − z_B)",
       [](const margin_context& c) {
         return coordinate(c.object_point(a), 2) - coordinate(c.object_point(b), 2);
       }},
  };
  t.structure = [] {
    solution_structure s;
    s.segments = {
        {"panda-0 grasps cubeA",
         {0},
         {},
         {{"p1"}},
         {
             // RoboFactory's move(g − 0.02 z) would put the TCP at table height, the fingertips
             // 9 mm below it in the table; the script comes down from 5 cm above instead.
             {"move above cubeA",
              [](executor& x) {
                x.move({{0, raised(cube_grasp(x.state(), 0, a), x.clearance(0.05))}});
              }},
             {"descend to cubeA",
              [](executor& x) {
                x.move({{0, cube_grasp(x.state(), 0, a)}});
              }},
             {"close", [](executor& x) { x.close({0}); }},
         }},
        {"panda-0 stacks cubeA on cubeB",
         {0},
         {"p1"},
         {{"p4"}, {"p3"}, {"p2", "!p1"}},
         {
             // RoboFactory moves straight to the stack pose, which can drag A through B; lifting
             // first keeps it clear.
             {"lift +0.1",
              [](executor& x) {
                x.move({{0, raised(x.tcp(0), 0.1)}});
              }},
             // RoboFactory's stack(g, B) + 0.02 z: A's centre 0.02 above its stacked height.
             {"move cubeA above cubeB",
              [](executor& x) {
                const Eigen::Vector3d at =
                    x.state().object(b).pose.translation + Eigen::Vector3d(0, 0, 0.06);
                x.move({{0, placing(x.state(), 0, a, at)}});
              }},
             {"open", [](executor& x) { x.open({0}); }},
         }}};
    s.schedule = {{0}, {1}};
    return s;
  };
  t.variants = {
      {"stays_stacked", t.formula + " & G(p2 -> G p2)", "once stacked, cubeA stays on cubeB"},
  };
  t.notes =
      "Cubes: boxes 0.04 m on a side with the origin at the centre (exact). The script comes "
      "down to cubeA from 5 cm above (RoboFactory's move(g − 0.02 z) would put the fingertips "
      "into the table), and lifts cubeA by 0.1 m before moving it over cubeB (RoboFactory moves "
      "there directly, which can drag A through B). A is released with its centre 0.02 m "
      "above its stacked height, as RoboFactory's stack pose + 0.02 z, and settles onto B.";
  return t;
}

}  // namespace ltldiff::arm::tasks

// ltldiff/arm/tasks/two_robots_stack_cube.hpp — Two Robots Stack Cube (2 agents): panda-0 brings
// cubeA to the goal disc, panda-1 stacks cubeB on it (robofactory-tasks.md §8).
#pragma once

#include <memory>

#include "ltldiff/arm/tasks/common.hpp"

namespace ltldiff::arm::tasks {

[[nodiscard]] inline task two_robots_stack_cube() {
  task t;
  t.name = "two_robots_stack_cube";
  t.title = "Two Robots Stack Cube";
  t.agents = 2;
  t.max_steps = 500;
  t.formula =
      "G(!p3 -> (!p3 U p1)) & G(p1 -> X(F p2)) & G(p2 -> X(F(p3 & p4 & p5))) & "
      "G(p3 -> (p1 & p4 & p5))";
  t.success_text =
      "cubeB on cubeA, ‖xy(A − goal)‖ < 0.11, cubeA not held by panda-0, cubeB not held by "
      "panda-1";
  constexpr std::size_t a = 0, b = 1;
  constexpr double goal_radius = 0.11;
  t.make_scene = [](std::mt19937_64& e) {
    scene s;
    s.arms = {base_at(0, -0.75, pi / 2), base_at(0, 0.75, -pi / 2)};
    const double ax = draw(e, -0.05, 0.1), ay = draw(e, -0.1, -0.1), ayaw = draw_yaw(e);
    const double bx = draw(e, -0.05, 0.1), by = draw(e, 0.1, 0.1), byaw = draw_yaw(e);
    const double gx = draw(e, 0.05, 0.1);
    s.objects = {cube("cubeA", ax, ay, ayaw), cube("cubeB", bx, by, byaw)};
    s.goals = {{"goal", Eigen::Vector2d(gx, 0), goal_radius}};
    return s;
  };
  const auto at_goal = [](const margin_context& c) {
    const Eigen::Vector2d g = c.state().goal("goal").centre;
    return xy_within(c.object_point(a), c.fixed(Eigen::Vector3d(g.x(), g.y(), 0)), goal_radius);
  };
  t.success = [](const world& w) {
    return on_top(w, b, a) && xy_distance(w, a, w.goal("goal").centre) < goal_radius &&
           !w.holds(0, a) && !w.holds(1, b);
  };
  t.propositions = {
      {"p1", "blue cube reaches target position",
       "‖xy(cubeA − goal)‖ < 0.11 (the code's threshold) and no agent holds cubeA (blue)",
       [=](const margin_context& c) { return min(at_goal(c), held_by_none(c, a)); }},
      {"p2", "red cube grasped",
       "panda-1 has held cubeB (green in the code) at some step, or holds it now: a latch, since "
       "a state \"holds\" turns false when cubeB is released on cubeA, after which G(p1 → X F p2) "
       "could no longer be met",
       [](const margin_context& c) { return has_held(c, 1, b); }},
      {"p3", "red cube placed on blue cube",
       "cubeB on cubeA (the code's test: ‖xy(B − A)‖ ≤ 0.03328 and |z_B − z_A − 0.04| ≤ 0.005)",
       [](const margin_context& c) { return on_top(c, b, a); }},
      {"p4", "blue and red cubes aligned", "‖xy(B − A)‖ ≤ 0.03328 (the xy part of p3)",
       [](const margin_context& c) { return on_top_xy_margin(c, b, a); }},
      {"p5", "red cube above blue cube", "z_B > z_A (margin z_B − z_A)",
       [](const margin_context& c) {
         return coordinate(c.object_point(b), 2) - coordinate(c.object_point(a), 2);
       }},
  };
  t.structure = [] {
    const auto lifted = std::make_shared<pose_memory>();
    // RoboFactory's move(g − 0.02 z) would put the fingertips into the table; each arm comes
    // down from 5 cm above its cube instead. RoboFactory lifts +0.2; at that height the waiting
    // arm's hand is in reach of the other's wrist over the goal, and the line back from the goal
    // drags panda-0's open fingers through cubeA. +0.3 clears both.
    const auto pick = [](std::size_t agent, std::size_t cube) {
      const std::string who = world::agent_name(agent);
      const std::string name = cube == a ? "cubeA" : "cubeB";
      return std::vector<script_step>{
          {who + " move above " + name,
           [=](executor& x) {
             x.move({{agent, raised(cube_grasp(x.state(), agent, cube), x.clearance(0.05))}});
           }},
          {who + " descend to " + name,
           [=](executor& x) {
             x.move({{agent, cube_grasp(x.state(), agent, cube)}});
           }},
          {who + " close", [=](executor& x) { x.close({agent}); }},
          {who + " lift +0.3",
           [=](executor& x) {
             x.move({{agent, raised(x.tcp(agent), 0.3)}});
           }},
      };
    };
    std::vector<script_step> bring_a = pick(0, a);
    bring_a.back().run = [=](executor& x) {
      x.move({{0, raised(x.tcp(0), 0.3)}});
      lifted->remember(x, 0);
    };
    bring_a.insert(
        bring_a.end(),
        {
            // RoboFactory's stack(gA, goal) aims at goal.x + 0.05 at z 0.001 (the disc's local z
            // is world +x); the mirror puts cubeA at the goal's centre, released 5 mm above the
            // table (off it by the primitive's placement offset, within the goal's radius).
            {"panda-0 move cubeA to the goal",
             [](executor& x) {
               const Eigen::Vector2d centre = x.state().goal("goal").centre;
               const Eigen::Vector2d g =
                   centre + x.placement_offset(goal_radius, base_xy(x.state(), 0) - centre);
               x.move({{0, placing(x.state(), 0, a, Eigen::Vector3d(g.x(), g.y(), 0.02 + 0.005))}});
             }},
            {"panda-0 open", [](executor& x) { x.open({0}); }},
            {"panda-0 back to its lifted pose",
             [=](executor& x) {
               x.move({{0, lifted->recall(x, 0)}});
             }},
        });
    solution_structure s;
    s.segments = {
        {"panda-0 brings cubeA to the goal", {0}, {}, {{"p1"}}, bring_a},
        {"panda-1 picks up cubeB", {1}, {}, {{"p2"}}, pick(1, b)},
        {"panda-1 stacks cubeB on cubeA",
         {1},
         {"p1", "p2"},
         {{"p4", "p5"}, {"p3"}},
         {
             // RoboFactory's stack(gB, A): 0.05 above cubeA's centre, 0.01 above the stacked
             // height.
             {"panda-1 move cubeB onto cubeA",
              [](executor& x) {
                const Eigen::Vector3d at =
                    x.state().object(a).pose.translation + Eigen::Vector3d(0, 0, 0.05);
                x.move({{1, placing(x.state(), 1, b, at)}});
              }},
             {"panda-1 open", [](executor& x) { x.open({1}); }},
         }},
    };
    s.schedule = {{0, 1}, {2}};
    return s;
  };
  t.variants = {
      {"a_then_b", t.formula + " & (!p2 U (p1 & !p2))",
       "panda-1 takes cubeB only once cubeA lies at the goal, released"},
  };
  t.notes =
      "Cubes: boxes 0.04 m on a side with the origin at the centre (exact); cubeB is green in "
      "the code, \"red\" in the paper. Both arms come down to their cubes from 5 cm above "
      "(RoboFactory's move(g − 0.02 z) would put the fingertips into the table). panda-0 puts "
      "cubeA at the goal's centre, released 5 mm above the table (RoboFactory's stack pose on "
      "the goal disc aims at goal.x + 0.05 at table height, because the disc's local z is "
      "world +x). Both arms lift +0.3 m (RoboFactory +0.2), so that the waiting arm's hand stays "
      "clear of the other arm's wrist over the goal and panda-0's way back from the goal rises "
      "steeply enough for its open fingers to clear cubeA. p2 is a latch (\"has held\"), so that "
      "G(p1 → X F p2) survives cubeB's release.";
  return t;
}

}  // namespace ltldiff::arm::tasks

// ltldiff/arm/tasks/lift_barrier.hpp — Lift Barrier (2 agents): both arms grip the two ends of
// a long two-handed barrier and raise it above 0.15 m, keeping it level.
#pragma once

#include "ltldiff/arm/tasks/common.hpp"

namespace ltldiff::arm::tasks {

[[nodiscard]] inline task lift_barrier() {
  task t;
  t.name = "lift_barrier";
  t.title = "Lift Barrier";
  t.agents = 2;
  t.max_steps = 500;
  t.formula = "G((p1 & p2) -> p3) & G(!p4 -> (!p4 U p3)) & G(p3 -> X(F(p4 & p5))) & G(p4 -> p5)";
  t.success_text = "barrier.z > 0.15";
  constexpr std::size_t barrier = 0;
  constexpr double max_tilt = 10 * degree;
  t.make_scene = [](std::mt19937_64& e) {
    scene s;
    // robofactory-tasks.md §5: the arms face each other across the table.
    s.arms = {base_at(0, -0.75, pi / 2), base_at(0, 0.75, -pi / 2)};
    // A bar 0.50 (local x, its long axis) × 0.04 × 0.10 (height), origin 0.007 above its bottom
    // (RoboFactory spawns it at z = 0.007); yaw 85.85° from q = (0.732, 0.007, −0.009, 0.681),
    // which turns the long axis to about world y, toward both arms.
    const double x = draw(e, -0.15, 0.3), y = draw(e, -0.025, 0.05);
    object_spec bar =
        box_object("barrier", {0.50, 0.04, 0.10}, pose_at(x, y, 0.007, 85.85 * degree), 0.007);
    bar.holders_needed = 2;
    s.objects = {bar};
    return s;
  };
  t.success = [](const world& w) { return w.object(barrier).pose.translation.z() > 0.15; };
  t.propositions = {
      {"p1", "agent 1 grasps barrier", "panda-0 holds the barrier",
       [](const margin_context& c) { return held(c, 0, barrier); }},
      {"p2", "agent 2 grasps barrier", "panda-1 holds the barrier",
       [](const margin_context& c) { return held(c, 1, barrier); }},
      {"p3", "both agents grasp barrier",
       "panda-0 and panda-1 both hold the barrier (min of p1, p2)",
       [](const margin_context& c) { return min(held(c, 0, barrier), held(c, 1, barrier)); }},
      {"p4", "barrier reaches target height", "barrier.z > 0.15 (the success check)",
       [](const margin_context& c) { return height_above(c, barrier, 0.15); }},
      {"p5", "barrier remains stable",
       "the barrier's tilt (angle between its local z and world z) is below 10° (margin 10° − "
       "tilt, rad)",
       [](const margin_context& c) { return tilt_below(c, barrier, max_tilt); }},
  };
  t.structure = [] {
    // Grasp points on the bar's top, 0.20 from its centre along the long axis (panda-0 the end
    // toward −y, panda-1 the end toward +y), closing across the 0.04 width; the TCP 0.03 below
    // the top, so the hand (0.045 above the TCP) clears it.
    const auto grasp = [](const world& w, std::size_t agent) {
      const double end = agent == 0 ? -0.20 : 0.20;
      return grasp_from_above(w, agent, barrier, Eigen::Vector3d(end, 0, 0.063), true);
    };
    // RoboFactory moves straight to the grasps; the open fingers would sweep through the bar on
    // the way, so each arm comes down from 5 cm above.
    const auto grip = [=](std::size_t agent) {
      const std::string who = world::agent_name(agent);
      return std::vector<script_step>{
          {who + " move above its grasp (+0.05)",
           [=](executor& x) {
             x.move({{agent, raised(grasp(x.state(), agent), x.clearance(0.05))}});
           }},
          {who + " descend to its grasp",
           [=](executor& x) {
             x.move({{agent, grasp(x.state(), agent)}});
           }},
          {who + " close", [=](executor& x) { x.close({agent}); }},
      };
    };
    solution_structure s;
    s.segments = {
        {"panda-0 grips its end", {0}, {}, {{"p1"}}, grip(0)},
        {"panda-1 grips its end", {1}, {}, {{"p2"}}, grip(1)},
        {"both lift the barrier",
         {0, 1},
         {"p3"},
         {{"p4"}},
         {
             // One move for both: the two-handed barrier needs them in lock-step.
             {"both lift +0.2",
              [](executor& x) {
                x.move({{0, raised(x.tcp(0), 0.2)}, {1, raised(x.tcp(1), 0.2)}});
              }},
             {"both close again (idle, 20 steps)",
              [](executor& x) {
                x.close({0, 1});
              }},
         }},
    };
    s.schedule = {{0, 1}, {2}};
    s.derived = {{"p3", "p1 & p2"}};
    return s;
  };
  t.variants = {
      {"panda0_first", t.formula + " & (!p2 U (p1 & !p2))",
       "panda-0 grips the barrier strictly before panda-1 does"},
      {"panda1_first", t.formula + " & (!p1 U (p2 & !p1))",
       "panda-1 grips the barrier strictly before panda-0 does"},
  };
  t.notes =
      "Barrier proxy: a bar 0.50 × 0.04 × 0.10 m (long axis = local x, about world y at yaw "
      "85.85°) with its origin 0.007 above its bottom, two-handed (it moves only while both arms "
      "hold it); grasp points 0.20 from its centre along the long axis, top-down across the "
      "0.04 m width, the TCP 0.03 below the top. The script comes down to the grasps from 5 cm "
      "above (RoboFactory moves there directly). Stability (p5), not checked by RoboFactory, is "
      "a tilt below 10°.";
  return t;
}

}  // namespace ltldiff::arm::tasks

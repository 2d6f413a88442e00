// ltldiff/arm/tasks/pick_meat.hpp — Pick Meat (1 agent): grasp the meat and lift it above 0.15 m.
#pragma once

#include "ltldiff/arm/tasks/common.hpp"

namespace ltldiff::arm::tasks {

[[nodiscard]] inline task pick_meat() {
  task t;
  t.name = "pick_meat";
  t.title = "Pick Meat";
  t.agents = 1;
  t.max_steps = 500;
  t.formula = "G(!p3 -> (!p3 U p1)) & G(p1 -> X(F p2)) & G(p2 -> F p3)";
  t.success_text = "meat.z > 0.15";
  constexpr std::size_t meat = 0;
  t.make_scene = [](std::mt19937_64& e) {
    scene s;
    s.arms = {base_at(-0.615, 0, 0)};
    // Origin at the bottom (it spawns at z = 0); yaw 3.75° from q = (0.996, 0.055, −0.062,
    // 0.036), whose 10° tilt is dropped (objects rest level).
    const double x = draw(e, -0.05, 0.2), y = draw(e, -0.05, 0.2);
    s.objects = {meat_object(x, y, 3.75 * degree)};
    return s;
  };
  t.success = [](const world& w) { return w.object(meat).pose.translation.z() > 0.15; };
  t.propositions = {
      {"p1", "meat grasped", "panda-0 holds the meat",
       [](const margin_context& c) { return held(c, 0, meat); }},
      {"p2", "meat lifted", "panda-0 holds the meat and meat.z > 0.02 (2 cm above the table)",
       [](const margin_context& c) { return min(held(c, 0, meat), height_above(c, meat, 0.02)); }},
      {"p3", "meat reaches target height", "meat.z > 0.15 (the success check)",
       [](const margin_context& c) { return height_above(c, meat, 0.15); }},
  };
  t.structure = [] {
    const Eigen::Vector3d centre(0, 0, 0.015);
    solution_structure s;
    s.segments = {
        {"panda-0 grasps the meat",
         {0},
         {},
         {{"p1"}},
         {
             // RoboFactory moves straight to the grasp; from the rest pose that path sweeps the
             // open fingers through the meat's end, so it comes down from 5 cm above.
             {"move above the grasp",
              [=](executor& x) {
                x.move({{0, raised(grasp_from_above(x.state(), 0, meat, centre, true),
                                   x.clearance(0.05))}});
              }},
             {"descend to the grasp",
              [=](executor& x) {
                x.move({{0, grasp_from_above(x.state(), 0, meat, centre, true)}});
              }},
             {"close", [](executor& x) { x.close({0}); }},
         }},
        {"panda-0 lifts the meat",
         {0},
         {"p1"},
         {{"p2"}, {"p3"}},
         {
             {"lift +0.2",
              [](executor& x) {
                x.move({{0, raised(x.tcp(0), 0.2)}});
              }},
         }},
    };
    s.schedule = {{0}, {1}};
    return s;
  };
  t.variants = {
      {"keeps_hold", t.formula + " & G(p3 -> G p2)",
       "once at the target height, the meat stays held and lifted"},
  };
  t.notes =
      "Meat proxy: a box 0.10 × 0.05 × 0.03 m with its origin at the bottom, grasped top-down "
      "at its centre across the 0.05 m width; its 10° tilt is dropped. The script comes down "
      "to the grasp from 5 cm above (RoboFactory moves there directly).";
  return t;
}

}  // namespace ltldiff::arm::tasks

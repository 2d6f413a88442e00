// ltldiff/arm/tasks/camera_alignment.hpp — Camera Alignment (3 agents): panda-0 and panda-1 lift
// the camera off its pedestal by its two ends while panda-2 lifts the meat in front of its lens.
#pragma once

#include <string>
#include <vector>

#include "ltldiff/arm/tasks/camera.hpp"
#include "ltldiff/arm/tasks/common.hpp"

namespace ltldiff::arm::tasks {

[[nodiscard]] inline task camera_alignment() {
  using camera::aligned, camera::body, camera::grasp, camera::meat, camera::meat_grasp,
      camera::on_lens_axis;
  task t;
  t.name = "camera_alignment";
  t.title = "Camera Alignment";
  t.agents = 3;
  t.max_steps = 1500;
  t.formula =
      "G(!p4 -> (!p4 U (p1 & p2 & p3))) & G((p1 & p2 & p3) -> X(F p4)) & G(p4 -> (p1 & p2))";
  t.success_text = "camera.z > 0.20 and meat.z > 0.20";
  t.make_scene = [](std::mt19937_64& e) {
    scene s;
    s.arms = {base_at(0, -0.85, pi / 2), base_at(0, 0.85, -pi / 2), base_at(1, 0, pi)};
    // Drawn in this order: pedestal x, y; meat x, y.
    const double x = draw(e, -0.05, 0.1), y = draw(e, -0.1, 0.2);
    const double mx = draw(e, 0.3, 0.1), my = draw(e, -0.05, 0.1);
    s.objects = camera::objects(x, y, mx, my);
    return s;
  };
  t.success = [](const world& w) {
    return w.object(body).pose.translation.z() > 0.2 && w.object(meat).pose.translation.z() > 0.2;
  };
  t.propositions = {
      {"p1", "object reaches target position",
       "meat.z > 0.2 (the code's only target for the meat: its success term)",
       [](const margin_context& c) { return height_above(c, meat, 0.2); }},
      {"p2", "camera reaches target height", "camera.z > 0.2 (the success check's camera term)",
       [](const margin_context& c) { return height_above(c, body, 0.2); }},
      {"p3", "agents grasp camera sides", "panda-0 and panda-1 both hold the camera",
       [](const margin_context& c) { return min(held(c, 0, body), held(c, 1, body)); }},
      {"p4", "camera aligned with object",
       "the meat's centre lies in front of the lens (the centre of the camera's −y face, looking "
       "along its −y, ≈ world +x) and within 0.05 m of the lens axis: min(forward distance, "
       "0.05 − distance from the axis)",
       [](const margin_context& c) { return aligned(c); }},
  };
  t.structure = [] {
    // Every grasp from 0.1 m straight above it.
    const auto come_down = [](std::size_t agent, const std::string& what, auto grasp_of) {
      const std::string who = world::agent_name(agent);
      return std::vector<script_step>{
          {who + " above " + what,
           [=](executor& x) {
             x.move({{agent, raised(grasp_of(x.state(), agent), x.clearance(0.1))}});
           }},
          {who + " descends to " + what,
           [=](executor& x) {
             x.move({{agent, grasp_of(x.state(), agent)}});
           }},
      };
    };
    const auto camera_end = [](const world& w, std::size_t agent) {
      return grasp(w, agent, agent == 0 ? -1 : +1);
    };
    solution_structure s;
    s.segments = {
        {"panda-0 comes down to its camera grasp",
         {0},
         {},
         {},
         come_down(0, "its grasp", camera_end)},
        {"panda-1 comes down to its camera grasp",
         {1},
         {},
         {},
         come_down(1, "its grasp", camera_end)},
        {"panda-2 comes down to the meat", {2}, {}, {}, come_down(2, "the meat", meat_grasp)},
        // p3 is both grips at once, and the two-handed camera moves only with both: one close
        // and one lift for the pair.
        {"panda-0 and panda-1 grip and lift the camera",
         {0, 1},
         {},
         {{"p3"}, {"p2"}},
         {
             {"panda-0 and panda-1 close",
              [](executor& x) {
                x.close({0, 1});
              }},
             {"panda-0 and panda-1 lift +0.15",
              [](executor& x) {
                x.move({{0, raised(x.tcp(0), 0.15)}, {1, raised(x.tcp(1), 0.15)}});
              }},
         }},
        // Aimed at the lifted camera's lens axis (p2). Lifted earlier, the meat would pass in
        // front of the lower lens before meat.z > 0.2, aligned too soon. Rising from 0.11 below
        // the axis, the meat passes 0.2 (p1) before it comes within 0.05 of the axis (p4), or in
        // the same state when one step covers both.
        {"panda-2 grasps the meat and holds it in front of the lens",
         {2},
         {"p2"},
         {{"p1"}, {"p4"}},
         {
             {"panda-2 closes", [](executor& x) { x.close({2}); }},
             {"panda-2 lifts +0.15",
              [](executor& x) {
                x.move({{2, raised(x.tcp(2), 0.15)}});
              }},
             {"panda-2 brings the meat onto the lens axis",
              [](executor& x) {
                frame<> to = x.tcp(2);
                to.translation = on_lens_axis(x.state(), to.translation.x());
                x.move({{2, to}});
              }},
         }},
    };
    // RoboFactory's order: all three above their grasps, down to them, the three closes at
    // once, the three lifts at once, then the meat onto the lens axis.
    s.schedule = {{0, 1, 2}, {3, 4}};
    return s;
  };
  t.variants = {
      {"camera_held", t.formula + " & G(p3 -> G p3) & G(p2 -> G p2)",
       "once gripped by both arms and lifted, the camera is neither let go nor lowered"},
      {"stays_aligned", t.formula + " & G(p4 -> G p4)",
       "once aligned, the meat stays in front of the lens to the end"},
  };
  t.notes =
      "Pedestal: a fixed 0.12 m cube, top at z = 0.09. Camera proxy (the mesh is unavailable): a "
      "box 0.28 (local x, long axis) × 0.076 × 0.07 m, origin at its base, yaw 88.24°, resting "
      "on the pedestal at its xy; two-handed. Its lens (not in RoboFactory's code) is taken at the "
      "centre of its local −y face at mid-height, looking along local −y (about world +x, toward "
      "panda-2). Meat proxy: a box 0.10 × 0.05 × 0.03 m, origin at the bottom, grasped top-down "
      "at its centre across the 0.05 m width. RoboFactory carries the camera between two open "
      "hands pressing its sides; here panda-0 and panda-1 close on its ends (0.03 m in from each "
      "end, TCP 0.03 m below the top, across the 0.076 m width), each approach tilted 45° about "
      "the closing axis so the hand leans out past the end: straight top-down grasps are out of "
      "reach for about half of the pedestal range. Every grasp is approached from 0.1 m above. "
      "All three lift +0.15 together (RoboFactory lifts the meat +0.25, which brings it level "
      "with the lens while meat.z < 0.2: aligned before the target), then panda-2 moves the meat "
      "onto the lens axis at lens height (an addition: RoboFactory's success does not test "
      "alignment). p4's radius is 0.05 m: with the lens at 0.275 m it implies meat.z > 0.21, so "
      "alignment cannot come before p1.";
  return t;
}

}  // namespace ltldiff::arm::tasks

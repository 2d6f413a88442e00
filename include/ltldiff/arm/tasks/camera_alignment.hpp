// ltldiff/arm/tasks/camera_alignment.hpp — Camera Alignment (3 agents): panda-0 and panda-1 lift
// the camera off its pedestal by its two ends while panda-2 lifts the meat in front of its lens.
#pragma once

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
  t.solution = [] {
    // Every grasp from 0.1 m straight above it.
    const auto grasps = [](const world& w, double dz) {
      return std::vector<tcp_target>{{0, raised(grasp(w, 0, -1), dz)},
                                     {1, raised(grasp(w, 1, +1), dz)},
                                     {2, raised(meat_grasp(w, 2), dz)}};
    };
    return std::vector<script_step>{
        {"all three above their grasps", [=](executor& x) { x.move(grasps(x.state(), 0.1)); }},
        {"all three descend to their grasps", [=](executor& x) { x.move(grasps(x.state(), 0)); }},
        {"close panda-0, panda-1 and panda-2",
         [](executor& x) {
           x.close({0, 1, 2});
         }},
        {"all lift +0.15",
         [](executor& x) {
           x.move({{0, raised(x.tcp(0), 0.15)},
                   {1, raised(x.tcp(1), 0.15)},
                   {2, raised(x.tcp(2), 0.15)}});
         }},
        {"panda-2 brings the meat onto the lens axis",
         [](executor& x) {
           frame<> to = x.tcp(2);
           to.translation = on_lens_axis(x.state(), to.translation.x());
           x.move({{2, to}});
         }},
    };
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

// ltldiff/arm/tasks/take_photo.hpp — Take Photo (4 agents): panda-0 and panda-1 lift the camera
// by its ends, panda-2 holds the meat in front of its lens, and panda-3 presses the shutter.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/tasks/camera.hpp"
#include "ltldiff/arm/tasks/common.hpp"

namespace ltldiff::arm::tasks {

namespace take_photo_detail {

// RoboFactory's shutter: the camera's origin + (0.035, −0.09) in world xy, not turned with the
// camera; its z is not checked. The success box is ±0.035 about it.
inline const Eigen::Vector3d shutter_offset(0.035, -0.09, 0);
inline constexpr double shutter_box = 0.035;
// "Photo taken": the shutter arm's gripper closed below this opening and its TCP at most this
// high above the camera's top (RoboFactory presses 0.03 down onto the shutter contact).
inline constexpr double closed_opening = 0.01, pressed_height = 0.015;
// Where the scripted press stops: the fingertips, 9 mm below the TCP, stay 1 mm above the top.
inline constexpr double press_height = 0.01;

[[nodiscard]] inline margin near_shutter(const margin_context& c) {
  const tracked_point tcp = c.tcp(3), cam = c.object_point(camera::body);
  const margin dx = coordinate(tcp, 0) - coordinate(cam, 0) - shutter_offset.x();
  const margin dy = coordinate(tcp, 1) - coordinate(cam, 1) - shutter_offset.y();
  return min(shutter_box - abs(dx), shutter_box - abs(dy));
}

[[nodiscard]] inline margin photo_taken(const margin_context& c) {
  const margin closed = c.constant(closed_opening - 2 * c.state().arm(3).finger);
  const margin above =
      coordinate(c.tcp(3), 2) - coordinate(c.object_point(camera::body, {0, 0, camera::height}), 2);
  return min({near_shutter(c), closed, above, pressed_height - above});
}

}  // namespace take_photo_detail

[[nodiscard]] inline task take_photo() {
  using camera::aligned, camera::body, camera::grasp, camera::meat, camera::meat_grasp,
      camera::on_lens_axis;
  using take_photo_detail::near_shutter, take_photo_detail::photo_taken,
      take_photo_detail::press_height, take_photo_detail::shutter_box,
      take_photo_detail::shutter_offset;
  task t;
  t.name = "take_photo";
  t.title = "Take Photo";
  t.agents = 4;
  t.max_steps = 1500;
  t.formula =
      "G(!p5 -> (!p5 U (p1 & p2 & p3 & p4))) & G((p1 & p2 & p3 & p4) -> X(F p5)) & "
      "G(p5 -> (p1 & p2 & p3 & p4))";
  t.success_text =
      "|panda-3 TCP.x − (camera.x + 0.035)| < 0.035 and |TCP.y − (camera.y − 0.09)| < 0.035, "
      "camera.z > 0.2, meat.z > 0.2 and panda-2 TCP.y − meat.y < 0.08";
  t.make_scene = [](std::mt19937_64& e) {
    scene s;
    s.arms = {base_at(0, -0.85, pi / 2), base_at(0, 0.85, -pi / 2), base_at(1, 0, pi),
              base_at(-0.6, 0, 0, -3 * pi / 8)};
    // Drawn in this order: pedestal x, y; meat x, y.
    const double x = draw(e, -0.05, 0.1), y = draw(e, -0.1, 0.2);
    const double mx = draw(e, 0.45, 0.15), my = draw(e, -0.4, 0.2);
    s.objects = camera::objects(x, y, mx, my);
    return s;
  };
  t.success = [](const world& w) {
    const Eigen::Vector3d cam = w.object(body).pose.translation,
                          m = w.object(meat).pose.translation;
    const Eigen::Vector3d shutter = cam + shutter_offset, tcp = w.arm(3).tcp.translation;
    return std::abs(tcp.x() - shutter.x()) < shutter_box &&
           std::abs(tcp.y() - shutter.y()) < shutter_box && cam.z() > 0.2 && m.z() > 0.2 &&
           w.arm(2).tcp.translation.y() - m.y() < 0.08;
  };
  t.propositions = {
      {"p1", "object reaches target position",
       "meat.z > 0.2 and panda-2 TCP.y − meat.y < 0.08 (the success check's meat terms)",
       [](const margin_context& c) {
         const margin dy = coordinate(c.tcp(2), 1) - coordinate(c.object_point(meat), 1);
         return min(height_above(c, meat, 0.2), 0.08 - dy);
       }},
      {"p2", "camera reaches target height", "camera.z > 0.2 (the success check's camera term)",
       [](const margin_context& c) { return height_above(c, body, 0.2); }},
      {"p3", "camera aligned with object",
       "the meat's centre lies in front of the lens (the centre of the camera's −y face, looking "
       "along its −y, ≈ world +x) and within 0.05 m of the lens axis: min(forward distance, "
       "0.05 − distance from the axis)",
       [](const margin_context& c) { return aligned(c); }},
      {"p4", "shutter arm near shutter",
       "panda-3's TCP within ±0.035 in x and y of the shutter point, camera origin + (0.035, "
       "−0.09) in world xy (the success check's shutter box): the smaller of the two margins",
       [](const margin_context& c) { return near_shutter(c); }},
      {"p5", "photo taken",
       "p4, panda-3's gripper closed (opening < 0.01) and its TCP at most 0.015 above the "
       "camera's top (pressed, not below it): the smallest margin",
       [](const margin_context& c) { return photo_taken(c); }},
  };
  t.structure = [] {
    // panda-3's TCP over the shutter point, `dz` above the camera's top, closing along world x.
    const auto over_shutter = [](const world& w, double dz) {
      Eigen::Vector3d p = w.object(body).pose.translation + shutter_offset;
      p.z() = w.top(body) + dz;
      return top_down(p, nearest_closing_yaw(w, 3, 0, true));
    };
    // Every grasp of panda-0, panda-1 and panda-2 from 0.1 m straight above it.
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
        // The two-handed camera moves only with both grips: one close and one lift for the pair.
        {"panda-0 and panda-1 grip and lift the camera",
         {0, 1},
         {},
         {{"p2"}},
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
        // The meat goes to x = 0.3 on the lifted camera's lens axis (p2), at lens height
        // (0.275): on the straight line up from the table it passes 0.2 (p1) before it comes
        // within 0.05 of the axis (p3).
        {"panda-2 grasps the meat and holds it in front of the lens",
         {2},
         {"p2"},
         {{"p1"}, {"p3"}},
         {
             {"panda-2 closes", [](executor& x) { x.close({2}); }},
             {"panda-2 takes the meat to the lens axis at x = 0.3",
              [](executor& x) {
                frame<> to = x.tcp(2);
                to.translation = on_lens_axis(camera::planned_pose(x), 0.3);
                x.move({{2, to}});
              }},
         }},
        // Above the lifted camera's top (p2); its empty gripper closed into a finger.
        {"panda-3 comes over the shutter",
         {3},
         {"p2"},
         {{"p4"}},
         {
             {"panda-3 closes its empty gripper", [](executor& x) { x.close({3}); }},
             {"panda-3 moves 0.03 above the shutter",
              [=](executor& x) {
                x.move({{3, over_shutter(x.state(), 0.03)}});
              }},
         }},
        {"panda-3 presses the shutter",
         {3},
         {"p4"},
         {{"p5"}},
         {
             {"panda-3 presses (descends 0.02)",
              [=](executor& x) {
                x.move({{3, over_shutter(x.state(), press_height)}});
              }},
         }},
    };
    // RoboFactory's order: the three arms above their grasps and down to them, the three closes
    // at once, the camera's lift with the meat's move to the lens, then panda-3.
    s.schedule = {{0, 1, 2}, {3, 4}, {5}, {6}};
    return s;
  };
  t.variants = {
      {"meat_first", t.formula + " & (!p4 U p3)",
       "panda-3 comes over the shutter only once panda-2 holds the meat in front of the lens"},
      {"shutter_first", t.formula + " & (!p1 U p4)",
       "panda-2 raises the meat only once panda-3 is over the shutter"},
  };
  t.notes =
      "Pedestal, camera (two-handed box 0.28 × 0.076 × 0.07 m, origin at its base, yaw 88.24°), "
      "lens (centre of the camera's local −y face, looking along local −y, about world +x), "
      "meat (box 0.10 × 0.05 × 0.03 m, origin at the bottom) and the camera grasps as in Camera "
      "Alignment: panda-0 and panda-1 close on the camera's ends (RoboFactory presses open hands "
      "on its sides), approaches tilted 45° outward, which also keeps panda-0's hand and wrist "
      "clear of panda-3's finger at the shutter (with top-down grasps they collide). panda-0 and "
      "panda-1 come down to their grasps from 0.1 m above (RoboFactory moves straight there). "
      "panda-2 takes the meat to (0.3, the lens axis's y there, lens height), not to (0.3, 0, "
      "grasp z + 0.25), so that p3 (aligned, within 0.05 m of the lens axis) holds. panda-3, its "
      "empty gripper closed into a finger, comes to 0.03 m above the shutter point (the camera's "
      "origin + (0.035, −0.09) in world xy, on the top 0.3 mm inside its lens-side edge) and "
      "presses down 0.02 m only, to 0.01 m above the top, where its fingertips (9 mm below the "
      "TCP) stop 1 mm short of the proxy: RoboFactory's 0.03 m press would push them into it.";
  return t;
}

}  // namespace ltldiff::arm::tasks

// ltldiff/arm/tasks/strike_cube.hpp — Strike Cube (1 agent): grasp a hammer, bring its head
// over a cube and strike the cube's top (robofactory-tasks.md §4).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "ltldiff/arm/tasks/common.hpp"

namespace ltldiff::arm::tasks {

namespace strike_cube_detail {

// The hammer proxy, in its own frame: a handle 0.20 × 0.03 × 0.03 along local x centred at the
// origin and a head 0.03 × 0.10 × 0.03 across local y, centred at local x = 0.10 (it overlaps
// the handle's last 1.5 cm), both lying flat, so the origin rests 0.015 above the table.
inline constexpr double hammer_half_height = 0.015;
// The functional point: the centre of the head's lower face (the striking face, which faces
// down when the hammer is carried level).
inline const Eigen::Vector3d functional_point(0.10, 0, -hammer_half_height);
// The handle is grasped top-down across its 0.03 width (local y) at a point of its axis from
// local x = −0.08 to 0.06, where the 0.02-wide fingers stay clear of its end and of the head.
inline constexpr double grip_from = -0.08, grip_to = 0.06;
// The hammer lies with its head toward +y (yaw 90°), the yaw of 80°–130° at which the proxy
// overlaps the cube in the fewest scenes: 44 of 20 000 (seeds 0..19 999), none of seeds 0..99.
// At the mesh's yaw, 57.2°, the head covers the cube in 1362 of them.
inline constexpr double hammer_yaw = pi / 2;

// The grasp point: the end of that stretch farther from the cube, so the open fingers, which
// straddle the handle, come down clear of a cube lying beside it.
[[nodiscard]] inline Eigen::Vector3d grasp_point(const world& w, std::size_t hammer,
                                                 std::size_t cube) {
  const frame<>& h = w.object(hammer).pose;
  const Eigen::Vector3d a(grip_from, 0, 0), b(grip_to, 0, 0);
  const Eigen::Vector2d c = w.object(cube).pose.translation.head<2>();
  return (h.apply(a).head<2>() - c).norm() >= (h.apply(b).head<2>() - c).norm() ? a : b;
}

// The distance from a point to the graspable stretch of the handle's axis: to its nearest
// point, whose motion with the hammer the tracked point follows.
[[nodiscard]] inline margin distance_to_grip(const margin_context& c, const tracked_point& p,
                                             std::size_t hammer) {
  const Eigen::Vector3d local = c.state().object(hammer).pose.inverse().apply(p.value);
  const double s = std::clamp(local.x(), grip_from, grip_to);
  return distance(p, c.object_point(hammer, Eigen::Vector3d(s, 0, 0)));
}

[[nodiscard]] inline object_spec hammer(double x, double y) {
  return {"hammer",
          {shape::box(0.20, 0.03, 0.03), shape::box(0.03, 0.10, 0.03, frame<>::offset(0.10, 0, 0))},
          pose_at(x, y, hammer_half_height, hammer_yaw)};
}

}  // namespace strike_cube_detail

[[nodiscard]] inline task strike_cube() {
  namespace d = strike_cube_detail;
  task t;
  t.name = "strike_cube";
  t.title = "Strike Cube";
  t.agents = 1;
  t.max_steps = 350;
  t.formula = "G(!p4 -> (!p4 U p1)) & G(p1 -> X(F p2)) & G(p2 -> F(p3 & F p4)) & G(p4 -> p3)";
  t.success_text = "‖hammer functional point − (cube centre + (0, 0, 0.02))‖ < 0.025";
  constexpr std::size_t cube_index = 0, hammer = 1;
  t.make_scene = [](std::mt19937_64& e) {
    scene s;
    s.arms = {base_at(-0.615, 0, 0, -pi / 2)};
    const double cx = draw(e, 0.10, 0.05), cy = draw(e, -0.10, 0.2), cyaw = draw_yaw(e);
    const double hx = draw(e, 0, 0.06), hy = draw(e, 0, 0.15);
    s.objects = {cube("cube", cx, cy, cyaw), d::hammer(hx, hy)};
    return s;
  };
  // The cube's top-face centre, and the functional point, as tracked points.
  const auto cube_top = [](const margin_context& c) {
    return c.object_point(cube_index, Eigen::Vector3d(0, 0, 0.02));
  };
  const auto head = [](const margin_context& c) {
    return c.object_point(hammer, d::functional_point);
  };
  t.success = [](const world& w) {
    const Eigen::Vector3d top = w.object(cube_index).pose.apply(Eigen::Vector3d(0, 0, 0.02));
    return (w.object(hammer).pose.apply(d::functional_point) - top).norm() < 0.025;
  };
  t.propositions = {
      {"p1", "hammer identified",
       "panda-0's TCP within 0.08 m of the handle's graspable axis (local x from −0.08 to "
       "0.06): the hand has found the hammer — true from the pre-grasp on and while it holds it",
       [](const margin_context& c) { return 0.08 - d::distance_to_grip(c, c.tcp(0), hammer); }},
      {"p2", "hammer grasped", "panda-0 holds the hammer",
       [](const margin_context& c) { return held(c, 0, hammer); }},
      {"p3", "hammer above cube",
       "the functional point (the head's lower face centre) within 0.025 m of the cube's centre "
       "in xy and at most 0.025 m below the cube's top (so that p4 implies p3)",
       [=](const margin_context& c) {
         const tracked_point p = head(c), top = cube_top(c);
         return min(xy_within(p, top, 0.025), coordinate(p, 2) - coordinate(top, 2) + 0.025);
       }},
      {"p4", "cube struck",
       "‖functional point − cube's top-face centre‖ < 0.025 (the success check)",
       [=](const margin_context& c) { return 0.025 - distance(head(c), cube_top(c)); }},
  };
  t.structure = [] {
    const auto grasp = [](const world& w) {
      return grasp_from_above(w, 0, hammer, d::grasp_point(w, hammer, cube_index), true);
    };
    solution_structure s;
    s.segments = {
        // p1 turns true as the TCP reaches the pre-grasp (0.05 from the handle's axis), p2 at
        // the close.
        {"panda-0 grasps the hammer",
         {0},
         {},
         {{"p1"}, {"p2"}},
         {
             {"move to the pre-grasp",
              [=](executor& x) {
                x.move({{0, raised(grasp(x.state()), x.clearance(0.05))}});
              }},
             {"descend to the handle",
              [=](executor& x) {
                x.move({{0, grasp(x.state())}});
              }},
             {"close", [](executor& x) { x.close({0}); }},
         }},
        {"panda-0 brings the head over the cube",
         {0},
         {"p2"},
         {{"p3"}},
         {
             {"lift +0.2",
              [](executor& x) {
                x.move({{0, raised(x.tcp(0), 0.2)}});
              }},
             // RoboFactory solves for the pose that puts the functional point 0.05 above the
             // cube and tries 8 yaws about it; here the TCP stays top-down and turns by k · 45°
             // from its present heading, the first that plans in order of the turn's size.
             {"move the head above the cube",
              [](executor& x) {
                const world& w = x.state();
                const Eigen::Vector3d at =
                    w.object(cube_index).pose.apply(Eigen::Vector3d(0, 0, 0.02 + 0.05));
                const Eigen::Vector3d y = x.tcp(0).rotation.col(1);
                const double heading = std::atan2(y.y(), y.x());
                std::vector<std::vector<tcp_target>> candidates;
                for (int k : {0, 1, -1, 2, -2, 3, -3, 4}) {
                  const frame<> turn = top_down(Eigen::Vector3d::Zero(), heading + k * pi / 4);
                  candidates.push_back(
                      {{0, placing(w, 0, hammer, at, turn.rotation, d::functional_point)}});
                }
                move_first_plannable(x, candidates);
              }},
         }},
        // The head comes straight down, so p3 (xy over the cube, no lower bound on height above
        // it) holds throughout and p4 turns true near the end.
        {"panda-0 strikes the cube",
         {0},
         {"p3"},
         {{"p4"}},
         {
             // RoboFactory descends 0.05 and the physics stops the head on the cube; a kinematic
             // head would pass into it, so it stops 2 mm above the top.
             {"strike: descend onto the cube",
              [](executor& x) {
                const world& w = x.state();
                const Eigen::Vector3d at =
                    w.object(cube_index).pose.apply(Eigen::Vector3d(0, 0, 0.02 + 0.002));
                x.move({{0, placing(w, 0, hammer, at, d::functional_point)}});
              }},
             {"hold (RoboFactory's idle close)", [](executor& x) { x.hold({0}, 20); }},
         }},
    };
    s.schedule = {{0}, {1}, {2}};
    return s;
  };
  // One arm: no order between agents to vary; the variants add constraints on how it works.
  t.variants = {
      {"keeps_grasp", t.formula + " & G(p2 -> G p2)", "once grasped, the hammer is never let go"},
      {"strikes_from_above", t.formula + " & G(!p3 -> X !p4)",
       "the head is over the cube for at least one state before it strikes (no swipe in from "
       "the side)"},
  };
  t.notes =
      "Hammer proxy: a T of two boxes in one object — a handle 0.20 × 0.03 × 0.03 m along its "
      "local x with the origin at its centre (0.015 m above the table; RoboFactory's mesh "
      "origin is 0.042 m up), and a head 0.03 × 0.10 × 0.03 m across local y centred at local "
      "x = 0.10; the functional point is the centre of the head's lower face, local "
      "(0.10, 0, −0.015). It lies level with the head toward +y (yaw 90°, not the mesh's "
      "57.2°), where it overlaps the cube in 0.2% of scenes (none of seeds 0..99) against 7% "
      "at 57.2°. It is grasped top-down across the handle's 0.03 m width, from a pre-grasp 5 cm "
      "above, at the end of its graspable stretch (local x −0.08 or 0.06) farther from the "
      "cube, so that the open fingers come down clear of it. The strike pose keeps the TCP "
      "top-down and tries turns of k · 45° (RoboFactory tries 8 yaws about the functional "
      "axis); the descent stops with the head 2 mm above the cube's top (RoboFactory descends "
      "0.05 m and the physics stops the head on the cube), and the last close, which only "
      "idles, is a 20-step hold.";
  return t;
}

}  // namespace ltldiff::arm::tasks

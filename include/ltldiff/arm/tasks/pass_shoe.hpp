// ltldiff/arm/tasks/pass_shoe.hpp — Pass Shoe (2 agents): panda-0 picks up a shoe and sets it
// down at the hand-off point between the arms; panda-1 picks it up there and puts it in the goal.
#pragma once

#include "ltldiff/arm/tasks/common.hpp"

namespace ltldiff::arm::tasks {

[[nodiscard]] inline task pass_shoe() {
  task t;
  t.name = "pass_shoe";
  t.title = "Pass Shoe";
  t.agents = 2;
  t.max_steps = 500;
  t.formula = "G(!p4 -> (!p4 U p1)) & G(p1 -> X(F(p2 & p3))) & G((p2 & p3) -> F p4) & G(p4 -> p3)";
  t.success_text = "‖xy(shoe − goal)‖ < 0.1";
  constexpr std::size_t shoe = 0;
  // The midpoint of the two bases, where panda-0 sets the shoe down (robofactory-tasks.md §6).
  const Eigen::Vector2d hand_off(0, 0);
  t.make_scene = [](std::mt19937_64& e) {
    scene s;
    s.arms = {base_at(0, -0.75, pi / 2), base_at(0, 0.75, -pi / 2)};
    // A box 0.22 (local x) × 0.06 × 0.07 with its origin at the centre (RoboFactory's 0.042
    // spawn height is about half the shoe's); yaw 170.84° from q = (0.055, 0.058, 0.705,
    // 0.705), whose 90° roll only stands the y-up mesh upright.
    const double x = draw(e, -0.3, -0.2), y = draw(e, -0.3, -0.2);
    s.objects = {shoe_object(x, y, 170.84 * degree)};
    const double gx = draw(e, 0.3, 0.2), gy = draw(e, 0.3, 0.2);
    s.goals = {{"goal", {gx, gy}, 0.1}};
    return s;
  };
  t.success = [](const world& w) { return xy_distance(w, shoe, w.goal("goal").centre) < 0.1; };
  const auto goal_point = [](const margin_context& c) {
    const Eigen::Vector2d g = c.state().goal("goal").centre;
    return c.fixed(Eigen::Vector3d(g.x(), g.y(), 0));
  };
  const auto hand_off_point = [hand_off](const margin_context& c) {
    return c.fixed(Eigen::Vector3d(hand_off.x(), hand_off.y(), 0));
  };
  t.propositions = {
      // A latch: a state "holds" would fail G(!p4 -> (!p4 U p1)) from panda-0's release until
      // the shoe reaches the goal, since p1 never comes back.
      {"p1", "first arm grasps shoe", "panda-0 has held the shoe (latch)",
       [](const margin_context& c) { return has_held(c, 0, shoe); }},
      // The hand-off goes via the table. "Or panda-1 has held it" keeps the transfer true once
      // done: with p1 a latch, G(p1 -> X(F(p2 & p3))) needs p2 & p3 at the last state, when
      // the shoe lies in the goal, far from the hand-off point.
      {"p2", "shoe transferred to second arm",
       "panda-0 has held the shoe, does not hold it now, and the shoe lies within 0.1 (xy) of "
       "the hand-off point (0, 0) or panda-1 has held it",
       [=](const margin_context& c) {
         return min(
             {has_held(c, 0, shoe), -held(c, 0, shoe),
              max(xy_within(c.object_point(shoe), hand_off_point(c), 0.1), has_held(c, 1, shoe))});
       }},
      // A latch: a state "holds" would fail G(p4 -> p3) once panda-1 opens over the goal.
      {"p3", "second arm grasps shoe", "panda-1 has held the shoe (latch)",
       [](const margin_context& c) { return has_held(c, 1, shoe); }},
      {"p4", "shoe reaches target location", "‖xy(shoe − goal)‖ < 0.1 (the success check)",
       [=](const margin_context& c) {
         return xy_within(c.object_point(shoe), goal_point(c), 0.1);
       }},
  };
  t.structure = [hand_off] {
    // Top-down at the shoe's centre across its 0.06 width, the TCP 0.03 below its top (the
    // hand, 0.045 above the TCP, clears it).
    const auto grasp = [](const world& w, std::size_t agent) {
      return grasp_from_above(w, agent, shoe, Eigen::Vector3d(0, 0, 0.005), true);
    };
    solution_structure s;
    s.segments = {
        {"panda-0 takes the shoe to the hand-off point",
         {0},
         {},
         {{"p1"}, {"p2"}},
         {
             {"panda-0 move above the grasp (+0.12)",
              [=](executor& x) {
                x.move({{0, raised(grasp(x.state(), 0), x.clearance(0.12))}});
              }},
             {"panda-0 descend to the grasp",
              [=](executor& x) {
                x.move({{0, grasp(x.state(), 0)}});
              }},
             {"panda-0 close", [](executor& x) { x.close({0}); }},
             {"panda-0 lift +0.05",
              [](executor& x) {
                x.move({{0, raised(x.tcp(0), 0.05)}});
              }},
             {"panda-0 move to the hand-off point (0, 0)",
              [=](executor& x) {
                x.move({{0, carry_to(x.state(), 0, shoe, hand_off)}});
              }},
             {"panda-0 open", [](executor& x) { x.open({0}); }},
             // RoboFactory's pose1[:2] −= 0.15: away from (0, 0) on both axes, out of panda-1's
             // way (straight back toward the base, the hand meets panda-1's wrist).
             {"panda-0 retreat (xy −= 0.15, z = 0.30)",
              [](executor& x) {
                frame<> f = x.tcp(0);
                f.translation += Eigen::Vector3d(-0.15, -0.15, 0);
                f.translation.z() = 0.30;
                x.move({{0, f}});
              }},
         }},
        {"panda-1 takes the shoe to the goal",
         {1},
         {"p2"},
         {{"p3"}, {"p4"}},
         {
             {"panda-1 move above the grasp (+0.12)",
              [=](executor& x) {
                x.move({{1, raised(grasp(x.state(), 1), x.clearance(0.12))}});
              }},
             {"panda-1 descend to the grasp",
              [=](executor& x) {
                x.move({{1, grasp(x.state(), 1)}});
              }},
             {"panda-1 close", [](executor& x) { x.close({1}); }},
             {"panda-1 lift +0.05",
              [](executor& x) {
                x.move({{1, raised(x.tcp(1), 0.05)}});
              }},
             {"panda-1 move to the goal centre",
              [=](executor& x) {
                const Eigen::Vector2d g = x.state().goal("goal").centre;
                x.move({{1, carry_to(x.state(), 1, shoe,
                                     g + x.placement_offset(0.1, base_xy(x.state(), 1) - g))}});
              }},
             {"panda-1 open", [](executor& x) { x.open({1}); }},
         }}};
    s.schedule = {{0}, {1}};
    return s;
  };
  // The hand-off fixes the order of the two arms' parts; a variant adds a constraint instead.
  t.variants = {
      {"stays_at_goal", t.formula + " & G(p4 -> G p4)", "once at the goal, the shoe stays there"},
  };
  t.notes =
      "Shoe proxy: a box 0.22 × 0.06 × 0.07 m with its origin at the centre, grasped top-down "
      "at the centre across the 0.06 m width, the TCP 0.03 below the top. Each arm comes down "
      "to its grasp from 0.12 above, as RoboFactory does; the shoe's centre (where the TCP holds "
      "it) is carried to the hand-off point and to the goal centre. panda-0 retreats as "
      "RoboFactory's code does (x and y each −0.15, z = 0.30); a retreat straight toward its "
      "base leaves its hand in panda-1's way. p1 and p3 are latches (has held), and p2 stays "
      "true once panda-1 has taken the shoe, or the scripted run would falsify the formula "
      "after each release.";
  return t;
}

}  // namespace ltldiff::arm::tasks

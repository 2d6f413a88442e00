// ltldiff/arm/tasks/long_pipeline_delivery.hpp — Long Pipeline Delivery (4 agents): a shoe is
// passed along a row of four arms, each setting it down for the next, and the last arm puts it in
// the goal.
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "ltldiff/arm/tasks/common.hpp"

namespace ltldiff::arm::tasks {

[[nodiscard]] inline task long_pipeline_delivery() {
  task t;
  t.name = "long_pipeline_delivery";
  t.title = "Long Pipeline Delivery";
  t.agents = 4;
  t.max_steps = 1500;
  t.formula =
      "G(!p5 -> (!p5 U p1)) & G(p1 -> X(F p2)) & G(p2 -> X(F p3)) & G(p3 -> X(F(p4 & F p5))) & "
      "G(p5 -> p4)";
  t.success_text = "‖xy(shoe − goal)‖ < 0.1";
  constexpr std::size_t shoe = 0;
  t.make_scene = [](std::mt19937_64& e) {
    scene s;
    // robofactory-tasks.md §12: a row at x = −0.8 facing +x; the shoe starts by panda-3 and
    // the goal lies by panda-0.
    s.arms = {base_at(-0.8, -0.9, 0), base_at(-0.8, -0.3, 0), base_at(-0.8, 0.3, 0),
              base_at(-0.8, 0.9, 0)};
    // The shoe proxy of Pass Shoe (0.22 long along local x, 0.06 wide, 0.07 high, origin at
    // the centre); yaw 90.92° from q = (0.495, 0.498, 0.503, 0.505), so its long axis lies
    // along the row.
    const double x = draw(e, -0.17, 0.15), y = draw(e, 1.0, 0.2);
    s.objects = {shoe_object(x, y, 90.92 * degree)};
    const double gx = draw(e, -0.15, 0.1), gy = draw(e, -1.2, 0.1);
    s.goals = {{"goal", {gx, gy}, 0.1}};
    return s;
  };
  t.success = [](const world& w) { return xy_distance(w, shoe, w.goal("goal").centre) < 0.1; };
  // The latches keep each stage true once reached: with "holds now", every stage would end at
  // the next release, and G(!p5 -> (!p5 U p1)), G(p1 -> X(F p2)) and G(p2 -> X(F p3)) would fail
  // between that release and the end of the run.
  t.propositions = {
      {"p1", "first arm grasps shoe", "panda-3 (the first arm) has held the shoe (latch)",
       [](const margin_context& c) { return has_held(c, 3, shoe); }},
      {"p2", "shoe passed to next arm",
       "panda-2 has held the shoe and panda-3 has held it (latches)",
       [](const margin_context& c) { return min(has_held(c, 2, shoe), has_held(c, 3, shoe)); }},
      {"p3", "shoe passed through pipeline", "panda-0 (the last arm) has held the shoe (latch)",
       [](const margin_context& c) { return has_held(c, 0, shoe); }},
      {"p4", "final arm places shoe", "panda-0 has held the shoe and does not hold it now",
       [](const margin_context& c) { return min(has_held(c, 0, shoe), -held(c, 0, shoe)); }},
      // "And resting": G(p5 -> p4) would fail while panda-0 still carries the shoe over the goal.
      {"p5", "shoe reaches target location",
       "‖xy(shoe − goal)‖ < 0.1 (the success check) and no arm holds the shoe",
       [](const margin_context& c) {
         const Eigen::Vector2d g = c.state().goal("goal").centre;
         return min(xy_within(c.object_point(shoe), c.fixed(Eigen::Vector3d(g.x(), g.y(), 0)), 0.1),
                    held_by_none(c, shoe));
       }},
  };
  t.structure = [] {
    // Beyond this horizontal distance from the base (m), a top-down grasp 0.12 below its
    // approach, or a carry, is near the edge of the Panda's reach.
    constexpr double reach = 0.75;
    // Top-down across the shoe's 0.06 width, the TCP 0.03 below its top: at its centre, or,
    // when the centre lies beyond reach, at the point of its long axis nearest the base (at
    // most 0.08 from the centre, well inside its 0.11 half-length).
    const auto grasp = [=](const world& w, std::size_t agent) {
      const frame<>& pose = w.object(shoe).pose;
      const Eigen::Vector2d to_base = base_xy(w, agent) - pose.translation.head<2>();
      const double along =
          to_base.norm() > reach
              ? std::clamp(to_base.dot(pose.rotation.col(0).head<2>()), -0.08, 0.08)
              : 0.0;
      return grasp_from_above(w, agent, shoe, Eigen::Vector3d(along, 0, 0.005), true);
    };
    // Hand-off points: x = base x + 0.6, y = midway to the next arm's base.
    const std::array<Eigen::Vector2d, 4> hand_off{
        Eigen::Vector2d::Zero(), Eigen::Vector2d(-0.2, -0.6), Eigen::Vector2d(-0.2, 0.0),
        Eigen::Vector2d(-0.2, 0.6)};
    // One arm's seven primitives: grasp, lift, carry to its hand-off point (panda-0: the goal),
    // set the shoe down and retreat over its own side, out of the next arm's way.
    const auto stage = [=](std::size_t agent) {
      const std::string who = world::agent_name(agent);
      std::vector<script_step> steps;
      steps.push_back({who + " move above the grasp (+0.12)", [=](executor& x) {
                         x.move({{agent, raised(grasp(x.state(), agent), x.clearance(0.12))}});
                       }});
      steps.push_back({who + " descend to the grasp", [=](executor& x) {
                         x.move({{agent, grasp(x.state(), agent)}});
                       }});
      steps.push_back({who + " close", [=](executor& x) { x.close({agent}); }});
      steps.push_back({who + " lift +0.05", [=](executor& x) {
                         x.move({{agent, raised(x.tcp(agent), 0.05)}});
                       }});
      if (agent > 0) {
        steps.push_back({who + " move to the hand-off point", [=](executor& x) {
                           x.move({{agent, carry_to(x.state(), agent, shoe, hand_off[agent])}});
                         }});
      } else {
        // The goal centre, or the point 0.05 from it toward the base (still well inside the
        // 0.1 disc) when the centre lies beyond reach.
        steps.push_back({who + " move to the goal centre", [=](executor& x) {
                           const world& w = x.state();
                           const Eigen::Vector2d g = w.goal("goal").centre;
                           frame<> f = carry_to(w, 0, shoe, g);
                           if ((f.translation.head<2>() - base_xy(w, 0)).norm() > reach)
                             f = carry_to(w, 0, shoe, g + 0.05 * (base_xy(w, 0) - g).normalized());
                           x.move({{0, f}});
                         }});
      }
      steps.push_back({who + " open", [=](executor& x) { x.open({agent}); }});
      steps.push_back({who + " retreat (y += 0.3, z = 0.35)", [=](executor& x) {
                         frame<> f = x.tcp(agent);
                         f.translation.y() += 0.3;
                         f.translation.z() = 0.35;
                         x.move({{agent, f}});
                       }});
      return steps;
    };
    // The propositions see panda-3, panda-2 and panda-0 (latches), not panda-1: nothing tells
    // that panda-1 has set the shoe down for panda-0, so panda-1's stage and panda-0's form one
    // segment of both arms, played in turn.
    std::vector<script_step> last_two = stage(1);
    for (script_step& step : stage(0)) last_two.push_back(std::move(step));
    solution_structure s;
    s.segments = {
        {"panda-3 picks up the shoe and sets it down for panda-2", {3}, {}, {{"p1"}}, stage(3)},
        {"panda-2 passes the shoe on to panda-1", {2}, {"p1"}, {{"p2"}}, stage(2)},
        // panda-0's release makes p4 (it let go) and p5 (the shoe resting in the goal) true in
        // the same state.
        {"panda-1 passes the shoe to panda-0, which puts it in the goal",
         {1, 0},
         {"p2"},
         {{"p3"}, {"p4", "p5"}},
         std::move(last_two)},
    };
    // RoboFactory's order: one arm at a time, panda-3 to panda-0.
    s.schedule = {{0}, {1}, {2}};
    return s;
  };
  // The shoe passes through the arms in turn, so no formula over these propositions can
  // reorder them; the variant adds a constraint on the delivery.
  t.variants = {
      {"delivered_stays", t.formula + " & G(p5 -> G p5)",
       "once delivered, the shoe stays in the goal, resting, to the end"},
  };
  t.notes =
      "Shoe proxy as in Pass Shoe (0.22 × 0.06 × 0.07 m box, origin at the centre), grasped "
      "top-down across its width; where the shoe's centre lies more than 0.75 m from the "
      "arm's base (part of panda-3's range), the grasp moves along the long axis toward the "
      "base, by at most 0.08. Each arm carries the shoe's centre (not the TCP) to its hand-off "
      "point; panda-0 takes it to the goal centre, or 0.05 from it toward its base when the "
      "centre is beyond reach. p1, p2 and p3 are latches (has held), and p5 asks that the shoe "
      "rest (no arm holds it).";
  return t;
}

}  // namespace ltldiff::arm::tasks

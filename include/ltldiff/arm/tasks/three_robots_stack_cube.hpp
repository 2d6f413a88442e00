// ltldiff/arm/tasks/three_robots_stack_cube.hpp — Three Robots Stack Cube (3 agents): panda-0
// brings cubeA to the goal disc, panda-1 stacks cubeB on it and panda-2 cubeC on cubeB
// (robofactory-tasks.md §11).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ltldiff/arm/tasks/common.hpp"

namespace ltldiff::arm::tasks {

[[nodiscard]] inline task three_robots_stack_cube() {
  task t;
  t.name = "three_robots_stack_cube";
  t.title = "Three Robots Stack Cube";
  t.agents = 3;
  t.max_steps = 800;
  t.formula =
      "G(!p3 -> (!p3 U p1)) & G(p1 -> X(F p2)) & G(p2 -> X(F(p3 & p4))) & G(p3 -> (p2 & p4))";
  t.success_text =
      "cubeC on cubeB, cubeB on cubeA, ‖xy(B − goal)‖ < 0.12, ‖xy(C − goal)‖ < 0.12, cubeA not "
      "held by panda-0, cubeB not held by panda-1, cubeC not held by panda-0 (sic)";
  constexpr std::size_t a = 0, b = 1, c = 2;
  constexpr double goal_radius = 0.12;
  t.make_scene = [](std::mt19937_64& e) {
    scene s;
    s.arms = {base_at(0, -0.8, pi / 2), base_at(0, 0.8, -pi / 2), base_at(0.8, 0, pi)};
    const double ax = draw(e, -0.025, 0.05), ay = draw(e, -0.115, -0.05), ayaw = draw_yaw(e);
    const double bx = draw(e, -0.025, 0.05), by = draw(e, 0.115, 0.05), byaw = draw_yaw(e);
    const double cx = draw(e, 0.185, 0.05), cy = draw(e, -0.05, 0.05), cyaw = draw_yaw(e);
    s.objects = {cube("cubeA", ax, ay, ayaw), cube("cubeB", bx, by, byaw),
                 cube("cubeC", cx, cy, cyaw)};
    s.goals = {{"goal", Eigen::Vector2d(-0.05, 0), goal_radius}};
    return s;
  };
  t.success = [](const world& w) {
    const Eigen::Vector2d g = w.goal("goal").centre;
    // The code tests cubeC against panda-0, not panda-2 (robofactory-tasks.md §11); kept.
    return on_top(w, c, b) && on_top(w, b, a) && xy_distance(w, b, g) < goal_radius &&
           xy_distance(w, c, g) < goal_radius && !w.holds(0, a) && !w.holds(1, b) && !w.holds(0, c);
  };
  t.propositions = {
      {"p1", "blue cube reaches target position",
       "‖xy(cubeA − goal)‖ < 0.12 (the code's goal radius; the code tests B and C against it) "
       "and no agent holds cubeA (blue)",
       [](const margin_context& m) {
         const Eigen::Vector2d g = m.state().goal("goal").centre;
         return min(
             xy_within(m.object_point(a), m.fixed(Eigen::Vector3d(g.x(), g.y(), 0)), goal_radius),
             held_by_none(m, a));
       }},
      {"p2", "red cube placed on blue cube",
       "cubeB on cubeA (the code's test; cubeB is green in the code, the paper's \"red\")",
       [](const margin_context& m) { return on_top(m, b, a); }},
      {"p3", "green cube placed on red cube",
       "cubeC on cubeB (the code's test; cubeC is red in the code, the paper's \"green\")",
       [](const margin_context& m) { return on_top(m, c, b); }},
      {"p4", "stack remains stable", "no agent holds cubeA, cubeB or cubeC (all released)",
       [](const margin_context& m) {
         return min({held_by_none(m, a), held_by_none(m, b), held_by_none(m, c)});
       }},
  };
  t.structure = [] {
    const auto lifted = std::make_shared<pose_memory>();
    // The goal's centre lies 0.80 m from panda-0's and panda-1's bases and 0.85 m from
    // panda-2's, at or past the edge of a top-down TCP's reach (0.80 m at table height,
    // 0.81 m at its best height): the carrying arm leans its TCP out by the first of 0°, 10°,
    // 20°, 30° that plans.
    const auto place = [](executor& x, std::size_t agent, std::size_t cube,
                          const Eigen::Vector3d& at) {
      std::vector<std::vector<tcp_target>> candidates;
      for (double lean : {0.0, 10 * degree, 20 * degree, 30 * degree}) {
        const frame<> tcp = leaning_out(x.state(), agent, x.tcp(agent), lean);
        candidates.push_back({{agent, placing(x.state(), agent, cube, at, tcp.rotation)}});
      }
      move_first_plannable(x, candidates);
    };
    const auto onto = [=](std::size_t agent, std::size_t cube, std::size_t below) {
      // RoboFactory's stack(g, below): 0.05 above the lower cube's centre.
      return [=](executor& x) {
        place(x, agent, cube,
              x.state().object(below).pose.translation + Eigen::Vector3d(0, 0, 0.05));
      };
    };
    // RoboFactory moves straight to the grasps; a straight path from the rest pose can sweep
    // the open fingers through a cube's side, so each arm comes down from 5 cm above. It lifts
    // all three +0.5; panda-2 stops 0.1 lower: at equal heights its hand meets panda-0's, which
    // lies beside it, as panda-0 goes down to the goal and as panda-2 later comes down past
    // panda-0's lifted pose.
    const auto pick_up = [=](std::size_t agent, std::size_t cube, const std::string& name,
                             double lift, const std::string& lift_text) {
      const std::string who = world::agent_name(agent);
      return std::vector<script_step>{
          {who + " above " + name,
           [=](executor& x) {
             x.move({{agent, raised(cube_grasp(x.state(), agent, cube), x.clearance(0.05))}});
           }},
          {who + " descends to " + name,
           [=](executor& x) {
             x.move({{agent, cube_grasp(x.state(), agent, cube)}});
           }},
          {who + " closes", [=](executor& x) { x.close({agent}); }},
          {who + " lifts " + lift_text,
           [=](executor& x) {
             x.move({{agent, raised(x.tcp(agent), lift)}});
             lifted->remember(x, agent);
           }},
      };
    };
    solution_structure s;
    // p4 (no cube held) turns false at the first close. The pick-ups run before any cube is
    // placed, so the releases of cubeA and cubeB leave it false and the release of cubeC, the
    // last cube held, makes it true, in the state where cubeC settles on cubeB (p3).
    s.segments = {
        {"panda-0 picks up cubeA", {0}, {}, {{"!p4"}}, pick_up(0, a, "cubeA", 0.5, "+0.5")},
        {"panda-1 picks up cubeB", {1}, {}, {{"!p4"}}, pick_up(1, b, "cubeB", 0.5, "+0.5")},
        {"panda-2 picks up cubeC", {2}, {}, {{"!p4"}}, pick_up(2, c, "cubeC", 0.4, "+0.4")},
        // RoboFactory's stack(gA, goal) aims at goal.x + 0.05 at z 0.001 (the disc's local z is
        // world +x); the mirror puts cubeA at the goal's centre, released 5 mm above the table.
        {"panda-0 puts cubeA in the goal",
         {0},
         {},
         {{"p1"}},
         {
             {"panda-0 move cubeA to the goal",
              [=](executor& x) {
                const Eigen::Vector2d g = x.state().goal("goal").centre;
                place(x, 0, a, Eigen::Vector3d(g.x(), g.y(), 0.02 + 0.005));
              }},
             {"panda-0 open", [](executor& x) { x.open({0}); }},
             {"panda-0 back to its lifted pose",
              [=](executor& x) {
                x.move({{0, lifted->recall(x, 0)}});
              }},
         }},
        {"panda-1 stacks cubeB on cubeA",
         {1},
         {"p1"},
         {{"p2"}},
         {
             {"panda-1 move cubeB onto cubeA", onto(1, b, a)},
             {"panda-1 open", [](executor& x) { x.open({1}); }},
             {"panda-1 back to its lifted pose",
              [=](executor& x) {
                x.move({{1, lifted->recall(x, 1)}});
              }},
         }},
        {"panda-2 stacks cubeC on cubeB",
         {2},
         {"p2"},
         {{"p3", "p4"}},
         {
             {"panda-2 move cubeC onto cubeB", onto(2, c, b)},
             {"panda-2 open", [](executor& x) { x.open({2}); }},
             // RoboFactory's final "open all": every gripper is open already, so it only idles.
             {"panda-2 open again (idle, 20 steps)", [](executor& x) { x.open({2}); }},
         }},
    };
    s.schedule = {{0, 1, 2}, {3}, {4}, {5}};
    return s;
  };
  t.variants = {
      {"placed_stays", t.formula + " & G(p1 -> G p1) & G(p2 -> G p2) & G(p3 -> G p3)",
       "once placed, each cube stays placed: stacking the next one must not disturb it"},
  };
  t.notes =
      "Cubes: boxes 0.04 m on a side with the origin at the centre (exact); the code's cubeB is "
      "green and cubeC red, the paper's \"red\" and \"green\". The arms come down to their cubes "
      "from 5 cm above (RoboFactory moves straight to the grasps). panda-0 puts cubeA at the "
      "goal's centre, released 5 mm above the table (RoboFactory's stack pose on the goal disc "
      "aims at goal.x + 0.05 at table height, because the disc's local z is world +x). The "
      "stack lies 0.80–0.85 m from the bases, at the edge of a top-down TCP's reach, so each "
      "carrying arm leans its TCP out, away from its base, by the first of 0°, 10°, 20°, 30° "
      "that plans (panda-0 takes 10°, panda-1 0°, panda-2 20°). panda-2 lifts +0.4 m, not "
      "+0.5 m like the others, so that its hand, which lies beside panda-0's, is at another "
      "height whenever one of the two moves down past the other. The success check keeps the "
      "code's quirk of testing cubeC against panda-0.";
  return t;
}

}  // namespace ltldiff::arm::tasks

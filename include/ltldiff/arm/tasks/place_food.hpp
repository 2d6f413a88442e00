// ltldiff/arm/tasks/place_food.hpp — Place Food (2 agents): panda-1 lifts the pot's lid while
// panda-0 picks up the meat and drops it into the pot.
#pragma once

#include "ltldiff/arm/tasks/common.hpp"

namespace ltldiff::arm::tasks {

[[nodiscard]] inline task place_food() {
  task t;
  t.name = "place_food";
  t.title = "Place Food";
  t.agents = 2;
  t.max_steps = 500;
  t.formula =
      "G(!p3 -> (!p3 U (p1 | p2))) & G((p1 | p2) -> F(p1 & p2)) & G((p1 & p2) -> X(F(p3 & p4))) "
      "& G(p3 -> p4)";
  t.success_text = "meat.z < 0.1 and ‖xy(meat − pot root)‖ < 0.1";
  constexpr std::size_t pot = 0, lid = 1, meat = 2;
  // The pot: 0.20 × 0.20 outside, walls 0.015 thick and 0.12 high on the table, a 0.01 floor;
  // its root (RoboFactory's z = 0.08) sits 0.08 above the table, so the shapes reach 0.08 down.
  constexpr double root_height = 0.08, rim = 0.12, lid_lift = 0.05;
  t.make_scene = [](std::mt19937_64& e) {
    scene s;
    // robofactory-tasks.md §7: both arms start with j4 = −3π/4.
    s.arms = {base_at(0, -0.75, pi / 2, -3 * pi / 4), base_at(0, 0.75, -pi / 2, -3 * pi / 4)};
    const double x = draw(e, -0.15, 0.3), y = 0.05;
    // Yaw 85.85° from q = (0.732, 0.007, −0.009, 0.681).
    const double yaw = 85.85 * degree;
    const double wall = 0.015, side = 0.20, h = rim, below = -root_height;
    const double at = side / 2 - wall / 2, inner = side - 2 * wall;
    object_spec body{"pot",
                     {shape::box(side, side, 0.01, frame<>::offset(0, 0, below + 0.005)),
                      shape::box(side, wall, h, frame<>::offset(0, at, below + h / 2)),
                      shape::box(side, wall, h, frame<>::offset(0, -at, below + h / 2)),
                      shape::box(wall, inner, h, frame<>::offset(at, 0, below + h / 2)),
                      shape::box(wall, inner, h, frame<>::offset(-at, 0, below + h / 2))},
                     pose_at(x, y, root_height, yaw),
                     true};
    // The lid, a separate free object: a 0.015 plate resting on the rim with a 0.03 knob on top;
    // its origin at the plate's bottom centre (z = 0.12 when closed).
    object_spec cover{"lid",
                      {shape::box(side, side, 0.015, frame<>::offset(0, 0, 0.0075)),
                       shape::box(0.03, 0.03, 0.03, frame<>::offset(0, 0, 0.03))},
                      pose_at(x, y, rim, yaw)};
    // The meat (as in Pick Meat: origin at its bottom), its xy overwritten to (pot.x, pot.y −
    // 0.25); yaw 84.88° from q = (0.733, 0.082, −0.011, 0.675), whose tilt is dropped.
    object_spec food = meat_object(x, y - 0.25, 84.88 * degree);
    s.objects = {body, cover, food};
    return s;
  };
  t.success = [](const world& w) {
    const Eigen::Vector3d m = w.object(meat).pose.translation;
    return m.z() < 0.1 && xy_distance(w, meat, w.object(pot).pose.translation.head<2>()) < 0.1;
  };
  t.propositions = {
      {"p1", "pot lid opened", "lid.z > 0.12 + 0.05 (5 cm above its closed resting height)",
       [](const margin_context& c) { return height_above(c, lid, rim + lid_lift); }},
      // A latch: a state "holds" would make G((p1 | p2) -> F(p1 & p2)) fail after the release.
      {"p2", "food grasped", "panda-0 has held the meat (latch)",
       [](const margin_context& c) { return has_held(c, 0, meat); }},
      {"p3", "food placed inside pot",
       "meat.z < 0.1 and ‖xy(meat − pot root)‖ < 0.1 (the success check; the smaller margin)",
       [](const margin_context& c) {
         return min(0.1 - coordinate(c.object_point(meat), 2),
                    xy_within(c.object_point(meat), c.object_point(pot), 0.1));
       }},
      {"p4", "food near pot center", "‖xy(meat − pot root)‖ < 0.05",
       [](const margin_context& c) {
         return xy_within(c.object_point(meat), c.object_point(pot), 0.05);
       }},
  };
  t.structure = [] {
    // The meat top-down across its 0.05 width, 0.03 from its centre toward panda-0 along its
    // long axis: carried with its centre over the pot, the TCP then stays within reach.
    const auto meat_grasp = [](const world& w) {
      const frame<>& pose = w.object(meat).pose;
      const Eigen::Vector2d back = base_xy(w, 0) - pose.translation.head<2>();
      const double end = back.dot(pose.rotation.col(0).head<2>()) < 0 ? -0.03 : 0.03;
      return grasp_from_above(w, 0, meat, Eigen::Vector3d(end, 0, 0.015), true);
    };
    const auto knob_grasp = [](const world& w) {
      const frame<>& pose = w.object(lid).pose;
      return top_down(pose.apply(Eigen::Vector3d(0, 0, 0.03)),
                      nearest_closing_yaw(w, 1, yaw_of(pose.rotation)));
    };
    solution_structure s;
    s.segments = {
        {"panda-0 picks up the meat",
         {0},
         {},
         {{"p2"}},
         {
             {"panda-0 above the meat (+0.15)",
              [=](executor& x) {
                x.move({{0, raised(meat_grasp(x.state()), x.clearance(0.15))}});
              }},
             {"panda-0 descend to the meat",
              [=](executor& x) {
                x.move({{0, meat_grasp(x.state())}});
              }},
             {"panda-0 close", [](executor& x) { x.close({0}); }},
             {"panda-0 lift +0.15",
              [](executor& x) {
                x.move({{0, raised(x.tcp(0), 0.15)}});
              }},
         }},
        {"panda-1 lifts the lid",
         {1},
         {},
         {{"p1"}},
         {
             {"panda-1 above the lid knob (+0.20)",
              [=](executor& x) {
                x.move({{1, raised(knob_grasp(x.state()), x.clearance(0.20))}});
              }},
             {"panda-1 descend to the knob",
              [=](executor& x) {
                x.move({{1, knob_grasp(x.state())}});
              }},
             {"panda-1 close", [](executor& x) { x.close({1}); }},
             // The lid is also drawn 0.2 back toward panda-1, out of panda-0's way over the pot.
             {"panda-1 lifts the lid +0.30 and draws it back 0.2",
              [](executor& x) {
                x.move({{1, shifted(x.tcp(1), Eigen::Vector3d(0, 0.2, 0.3))}});
              }},
         }},
        {"panda-0 drops the meat into the pot",
         {0},
         {"p1", "p2"},
         {{"p4"}, {"p3"}},
         {
             // The meat's origin (its bottom) 3 cm above the rim, 0.02 from the pot's centre
             // toward panda-0 (the centre itself lies beyond its reach for part of the range).
             {"panda-0 moves the meat over the pot centre",
              [](executor& x) {
                const world& w = x.state();
                const Eigen::Vector2d c = w.object(pot).pose.translation.head<2>();
                const Eigen::Vector2d to_base = (base_xy(w, 0) - c).normalized();
                const Eigen::Vector2d p = c + 0.02 * to_base;
                x.move({{0, placing(w, 0, meat, Eigen::Vector3d(p.x(), p.y(), rim + 0.03))}});
              }},
             {"panda-0 open", [](executor& x) { x.open({0}); }},
         }},
    };
    s.schedule = {{0, 1}, {2}};
    return s;
  };
  t.variants = {
      {"lid_first", t.formula + " & (!p2 U (p1 & !p2))",
       "panda-1 lifts the lid off before panda-0 takes the meat"},
      {"food_first", t.formula + " & (!p1 U (p2 & !p1))",
       "panda-0 takes the meat before panda-1 lifts the lid off"},
  };
  t.notes =
      "Pot proxy: a fixed body of five boxes (0.01 floor, walls 0.015 thick and 0.12 high, "
      "0.20 × 0.20 outside) whose root sits 0.08 above the table (RoboFactory's root height); "
      "the lid, a separate free object (RoboFactory: an articulated link), is a 0.015 plate on "
      "the rim with a 0.03 knob, grasped top-down at the knob's centre. Meat proxy as in Pick "
      "Meat, grasped 0.03 from its centre toward panda-0 and released with its origin 0.02 "
      "from the pot's centre toward panda-0, 3 cm above the rim: the pot's centre lies 0.80 m "
      "from panda-0's base, beyond a top-down reach (RoboFactory's drop pose is an unknown "
      "annotation); it falls onto the floor inside the walls. panda-1 draws the lid 0.2 back "
      "toward its base while lifting it 0.30, so that panda-0's wrist has room over the pot. "
      "One open (RoboFactory opens three times; the second and third only idle). p2 is a latch "
      "(has held).";
  return t;
}

}  // namespace ltldiff::arm::tasks

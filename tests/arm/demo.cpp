// Demonstration generation: phases derived from hand-made formulas (order, parallel, hand-over,
// swapped, unrealisable), the LTLf generator on every task and formula (kept within 3 attempts,
// satisfied by the trace evaluator, successful), the demonstrations following a formula's order,
// the modulation rule, the baseline, and datasets that do not depend on the thread count.
#include "ltldiff/arm/demo.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/ltlf/evaluate.hpp"

using namespace ltldiff::arm;

namespace {

// The phases of a task's solution under `formula`, as lists of segment names.
std::vector<std::vector<std::string>> phases_of(const task& t, const std::string& formula) {
  const compiled_formula f(t, {"test", formula, ""});
  std::mt19937_64 e(demo_seed(0, 0));
  const world w(t.make_scene(e));
  demo_recorder rec(t);
  rec.record(w);
  const solution_structure s = t.structure();
  const phase_plan plan = derive_phases(t, s, f.automaton, rec.last_letter());
  std::vector<std::vector<std::string>> out;
  for (const phase& p : plan.phases) {
    std::vector<std::string> names;
    for (std::size_t i : p.segments) names.push_back(s.segments[i].name);
    out.push_back(names);
  }
  return out;
}

using names = std::vector<std::vector<std::string>>;

// The first state at which proposition k holds, or -1.
long first_true(const demo_arrays& a, std::size_t k) {
  for (std::size_t s = 0; s <= a.steps; ++s)
    if (a.props[s * a.propositions + k]) return long(s);
  return -1;
}

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("phases follow the formula's order, not the shortest accepting path",
          "[arm][demo][phases]") {
  const task& pick = find_task("pick_meat");
  // The paper's formula: the shortest accepting word is one letter (!p1 & p3); the segments can
  // only grasp, then lift.
  CHECK(phases_of(pick, pick.formula) ==
        names{{"panda-0 grasps the meat"}, {"panda-0 lifts the meat"}});
  // No order of the segments reaches p3 before p1.
  CHECK_THROWS_AS(phases_of(pick, "!p1 U p3"), phase_error);
  CHECK_THROWS_WITH(phases_of(pick, "!p1 U p3"),
                    Catch::Contains("pick_meat: no order of the solution's segments satisfies"));
  // A formula that asks for nothing the segments do still runs them all, in their order.
  CHECK(phases_of(pick, "true").size() == 2);
}

TEST_CASE("phases: parallel, swapped, hand-over, synchronised", "[arm][demo][phases]") {
  const task& lift = find_task("lift_barrier");
  const std::string grip0 = "panda-0 grips its end", grip1 = "panda-1 grips its end",
                    up = "both lift the barrier";
  CHECK(phases_of(lift, lift.formula) == names{{grip0, grip1}, {up}});  // in parallel
  CHECK(phases_of(lift, lift.formula + " & (!p2 U p1)") == names{{grip0}, {grip1}, {up}});
  CHECK(phases_of(lift, lift.formula + " & (!p1 U p2)") == names{{grip1}, {grip0}, {up}});
  // Both grips before the lift, whatever the formula: the lift needs p3 (= p1 & p2).
  CHECK(phases_of(lift, "true") == names{{grip0, grip1}, {up}});

  const task& shoe = find_task("pass_shoe");
  CHECK(phases_of(shoe, shoe.formula) == names{{"panda-0 takes the shoe to the hand-off point"},
                                               {"panda-1 takes the shoe to the goal"}});
  const task& food = find_task("place_food");
  const std::string meat = "panda-0 picks up the meat", lid = "panda-1 lifts the lid",
                    drop = "panda-0 drops the meat into the pot";
  CHECK(phases_of(food, food.formula) == names{{meat, lid}, {drop}});
  CHECK(phases_of(food, food.formula + " & (!p2 U p1)") == names{{lid}, {meat}, {drop}});
  CHECK(phases_of(food, food.formula + " & (!p1 U p2)") == names{{meat}, {lid}, {drop}});
  // The food may not go in before the lid is off and the meat held: no order satisfies this.
  CHECK_THROWS_AS(phases_of(food, food.formula + " & (!p1 U p3)"), phase_error);
}

TEST_CASE("a malformed structure is refused by name", "[arm][demo][phases]") {
  task t = find_task("pick_meat");
  const auto base = t.structure;
  t.structure = [base] {
    solution_structure s = base();
    s.segments[1].needs = {"p9"};
    return s;
  };
  CHECK_THROWS_WITH(phases_of(t, t.formula),
                    Catch::Contains("segment 'panda-0 lifts the meat' names 'p9'"));
  t.structure = [base] {
    solution_structure s = base();
    s.segments[0].agents = {3};
    return s;
  };
  CHECK_THROWS_WITH(phases_of(t, t.formula), Catch::Contains("names agent 3 of 1"));
}

TEST_CASE("LTLf demonstrations of every task and formula are kept and verified",
          "[arm][demo][generator]") {
  for (const task& t : all_tasks()) {
    for (const task_variant& v : t.formulas()) {
      const compiled_formula f(t, v);
      ltldiff::ltlf::formula_store store;
      const ltldiff::ltlf::formula phi =
          ltldiff::ltlf::weak_next_reading(store, ltldiff::ltlf::parse(store, v.formula));
      int kept = 0, within3 = 0;
      const int n = 24;
      std::string failures;
      for (int i = 0; i < n; ++i) {
        const demo d = generate_demo(t, f, generator::ltlf, demo_seed(7, std::size_t(i)));
        kept += d.kept;
        within3 += d.kept && d.attempts <= 3;
        if (!d.kept) {
          failures += "seed " + std::to_string(d.seed) + ": " + d.failure + "\n";
          continue;
        }
        INFO(t.name << " " << v.name << " seed " << d.seed);
        // Independent checks: the trace evaluator on the recorded propositions, and the success
        // check on a world replayed to the final state from the recorded actions.
        CHECK(ltldiff::ltlf::holds(store, phi, detail::props_trace(t, d.arrays)));
        std::mt19937_64 e(d.seed);
        world w(t.make_scene(e));
        for (std::size_t s = 0; s < d.arrays.steps; ++s)
          w.step(std::span<const double>(d.arrays.action)
                     .subspan(s * t.agents * action_size, t.agents * action_size));
        CHECK(t.success(w));
      }
      INFO(t.name << " " << v.name << ": " << kept << "/" << n << " kept\n" << failures);
      CHECK(within3 >= 0.95 * n);
    }
  }
}

TEST_CASE("demonstrations follow the order their formula asks for", "[arm][demo][generator]") {
  const task& lift = find_task("lift_barrier");
  const task& food = find_task("place_food");
  struct order {
    const task* t;
    std::string variant;
    std::size_t before, after;  // proposition indices
  };
  for (const order& o : {order{&lift, "panda0_first", 0, 1}, order{&lift, "panda1_first", 1, 0},
                         order{&food, "lid_first", 0, 1}, order{&food, "food_first", 1, 0}}) {
    const std::vector<task_variant> all = o.t->formulas();
    const auto v = std::find_if(all.begin(), all.end(),
                                [&](const task_variant& x) { return x.name == o.variant; });
    REQUIRE(v != all.end());
    const compiled_formula f(*o.t, *v);
    for (std::size_t i = 0; i < 8; ++i) {
      const demo d = generate_demo(*o.t, f, generator::ltlf, demo_seed(3, i));
      REQUIRE(d.kept);
      INFO(o.t->name << " " << o.variant << " seed " << d.seed);
      CHECK(first_true(d.arrays, o.before) >= 0);
      CHECK(first_true(d.arrays, o.before) < first_true(d.arrays, o.after));
    }
  }
}

TEST_CASE("the modulation rule: same formula same parameters, another structure others",
          "[arm][demo][modulation]") {
  const task& lift = find_task("lift_barrier");
  const std::vector<task_variant> all = lift.formulas();
  const compiled_formula paper(lift, all[0]), first(lift, all[1]);
  const motion_parameters a = modulate(paper.embedding, true), b = modulate(first.embedding, true);
  CHECK(a.speed_scale != b.speed_scale);
  CHECK(a.smoothness != b.smoothness);
  // More waits (U) and invariants: slower and smoother.
  CHECK(b.speed_scale < a.speed_scale);
  CHECK(b.smoothness > a.smoothness);
  CHECK(b.approach_scale > a.approach_scale);  // from higher up
  CHECK(a.approach_scale >= 1);
  CHECK(b.placement_fraction < a.placement_fraction);  // nearer the centre
  CHECK(b.placement_fraction >= 0);
  const motion_parameters c = modulate(compiled_formula(lift, all[0]).embedding, true);
  CHECK(c.speed_scale == a.speed_scale);
  CHECK(c.smoothness == a.smoothness);
  // Segments touching none of the formula's propositions keep the nominal parameters.
  CHECK(modulate(paper.embedding, false).speed_scale == 1);
  CHECK(modulate(paper.embedding, false).smoothness == 0);
  // Bounds: the speed stays within ±25 %, smoothness within [0, 1].
  for (double level : {-10.0, 0.0, 10.0}) {
    std::vector<double> z(128, 0);
    z[9] = level;  // G in block 1
    const motion_parameters p = modulate(z, true);
    CHECK(p.speed_scale >= 0.75);
    CHECK(p.speed_scale <= 1.25);
    CHECK(p.smoothness >= 0);
    CHECK(p.smoothness <= 1);
  }
  // With modulation on, a demo uses the rule's parameters up to the per-attempt jitter; off, the
  // nominal ones up to the same jitter.
  demo_options on, off;
  off.modulate = false;
  const demo d_on = generate_demo(lift, paper, generator::ltlf, demo_seed(0, 0), on);
  const demo d_off = generate_demo(lift, paper, generator::ltlf, demo_seed(0, 0), off);
  REQUIRE(d_on.kept);
  REQUIRE(d_off.kept);
  CHECK(d_on.parameters[0].smoothness > d_off.parameters[0].smoothness + 0.3);
  CHECK(d_on.steps > d_off.steps);  // smoother motion takes longer within the joint speed
}

TEST_CASE("the baseline runs RoboFactory's schedule and keeps on success alone",
          "[arm][demo][baseline]") {
  const task& food = find_task("place_food");
  const compiled_formula paper(food, food.formulas()[0]);
  const demo d = generate_demo(food, paper, generator::baseline, demo_seed(0, 1));
  REQUIRE(d.kept);
  CHECK(d.success);
  const std::vector<script_step> steps = scripted_solution(food);
  REQUIRE(d.phases.size() == steps.size());
  for (std::size_t k = 0; k < steps.size(); ++k) CHECK(d.phases[k].name == steps[k].name);
  // Without jitter, it is the scripted solution itself, step for step.
  demo_options plain;
  plain.jitter = false;
  const demo same = generate_demo(food, paper, generator::baseline, demo_seed(0, 1), plain);
  const episode e = run_script(food, demo_seed(0, 1));
  CHECK(same.steps == e.steps);
  std::vector<double> scripted;
  for (const auto& a : e.actions) scripted.insert(scripted.end(), a.begin(), a.end());
  REQUIRE(same.arrays.action.size() == scripted.size());
  CHECK(std::memcmp(same.arrays.action.data(), scripted.data(), scripted.size() * sizeof(double)) ==
        0);
}

TEST_CASE("failed attempts are counted, named and never kept", "[arm][demo][generator]") {
  const task& pick = find_task("pick_meat");
  // A lift segment without primitives: its last milestone never comes.
  task broken = pick;
  const auto base = pick.structure;
  broken.structure = [base] {
    solution_structure s = base();
    s.segments[1].steps.clear();
    return s;
  };
  const compiled_formula paper(broken, broken.formulas()[0]);
  demo_options o;
  o.max_attempts = 2;
  const demo stuck = generate_demo(broken, paper, generator::ltlf, demo_seed(0, 0), o);
  CHECK_FALSE(stuck.kept);
  CHECK(stuck.attempts == 2);
  CHECK(stuck.arrays.steps == 0);
  CHECK(stuck.phases.empty());
  CHECK_THAT(stuck.failure, Catch::Contains("phase 2 (panda-0 lifts the meat): segment 'panda-0 "
                                            "lifts the meat' played its primitives but its last "
                                            "milestone (p3) did not hold within 40 steps"));
  // A milestone left undeclared: the abstract run accepts "never lifted while held" (G !p2),
  // the recorded trace does not, and the monitor rejects the attempt.
  task undeclared = pick;
  undeclared.structure = [base] {
    solution_structure s = base();
    s.segments[1].milestones = {{"p3"}};
    return s;
  };
  const compiled_formula never(undeclared, {"never_lifted", "G !p2", ""});
  const demo rejected = generate_demo(undeclared, never, generator::ltlf, demo_seed(0, 0));
  CHECK_FALSE(rejected.kept);
  CHECK(rejected.attempts == 5);
  CHECK_THAT(rejected.failure, Catch::Contains("entered the formula's rejecting states"));
  // Without jitter a retry would repeat the run: one attempt.
  o.jitter = false;
  CHECK(generate_demo(broken, paper, generator::ltlf, demo_seed(0, 0), o).attempts == 1);
  o.max_attempts = 0;
  CHECK_THROWS_WITH(generate_demo(pick, paper, generator::ltlf, demo_seed(0, 0), o),
                    Catch::Contains("max_attempts must be at least 1"));
}

TEST_CASE("the jitter spreads both ways around the modulated parameters",
          "[arm][demo][modulation]") {
  bool below = false, above = false, slower = false, faster = false;
  for (int k = 0; k < 40; ++k) {
    std::mt19937_64 e = detail::attempt_engine(demo_seed(0, std::size_t(k)), 0);
    const motion_parameters p = jittered({1.0, 0.5, 1, 0}, draw_jitter(e));
    below = below || p.smoothness < 0.5, above = above || p.smoothness > 0.5;
    slower = slower || p.speed_scale < 1, faster = faster || p.speed_scale > 1;
    CHECK(std::abs(p.smoothness - 0.5) <= 0.1);
    CHECK(std::abs(p.speed_scale - 1) <= 0.08);
  }
  CHECK(below);
  CHECK(above);
  CHECK(slower);
  CHECK(faster);
}

TEST_CASE("a dataset does not depend on the number of threads", "[arm][demo][dataset]") {
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() /
      ("ltldiff_demo_test_" +
       std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  std::filesystem::remove_all(root);
  const task& t = find_task("long_pipeline_delivery");
  const auto write = [&](unsigned jobs, const std::string& name) {
    generation_request q;
    q.demos = 20;
    q.seed = 11;
    q.options.max_attempts = 1;  // some scenes are given up, so batches and skips both count
    q.jobs = jobs;
    dataset_writer writer(root / name);
    std::mt19937_64 e(demo_seed(q.seed, 0));
    const world start(t.make_scene(e));
    dataset_manifest m =
        describe_dataset(t, start, "ltlf", q.seed, dataset_variants(t, generator::ltlf));
    const generation_progress p = generate_demos(
        t, q,
        [&](demo&& d, const compiled_formula& f) {
          const demo_arrays arrays = std::move(d.arrays);
          writer.add(entry_of(std::move(d), f), arrays);
        },
        [](const generation_progress&) {});
    CHECK(p.kept == 20);
    writer.commit(std::move(m));
  };
  write(1, "one");
  write(3, "three");
  const auto listing = [&](const std::string& name) {
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root / name))
      if (entry.is_regular_file())
        files.push_back(std::filesystem::relative(entry.path(), root / name).string());
    std::sort(files.begin(), files.end());
    return files;
  };
  const std::vector<std::string> files = listing("one");
  CHECK(files == listing("three"));
  CHECK(files.size() == 1 + 20 * 7);  // the manifest and seven arrays per episode
  for (const std::string& f : files) {
    INFO(f);
    CHECK(read_bytes(root / "one" / f) == read_bytes(root / "three" / f));
  }
  std::filesystem::remove_all(root);
}

// Every task: its formula is the paper's (data/specs), its scripted solution succeeds on ≥ 95
// of 100 seeds and satisfies the WX reading, scenes are deterministic, and the propositions'
// gradients match finite differences near their boundaries.
#include "ltldiff/arm/tasks.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "data_dir.hpp"
#include "world_driver.hpp"

using namespace ltldiff::arm;
using ltldiff::arm::test::at_joint;

namespace {

std::string spec_field(const std::string& name, const std::string& field) {
  std::ifstream in(ltldiff::support::data_path("specs/") + name + ".json");
  REQUIRE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::string key = "\"" + field + "\": ";
  const std::size_t at = text.find(key);
  REQUIRE(at != std::string::npos);
  const std::size_t begin = text.find('"', at + key.size()) + 1;
  return text.substr(begin, text.find('"', begin) - begin);
}

}  // namespace

TEST_CASE("each task carries the paper's formula and agent count", "[arm][tasks]") {
  for (const task& t : all_tasks()) {
    INFO(t.name);
    CHECK(t.formula == spec_field(t.name, "ltl_formula"));
    CHECK(t.title == spec_field(t.name, "task"));
    CHECK(t.make_scene);
    std::mt19937_64 e(0);
    CHECK(t.make_scene(e).arms.size() == t.agents);
  }
  CHECK(find_task("pick_meat").agents == 1);
  CHECK_THROWS_WITH(find_task("pick_fish"), Catch::Contains("no task 'pick_fish'"));
}

TEST_CASE("scripted solutions succeed and satisfy the WX reading", "[arm][tasks][script]") {
  for (const task& t : all_tasks()) {
    int successes = 0, satisfied = 0;
    std::string failures;
    for (std::uint64_t seed = 0; seed < 100; ++seed) {
      const episode e = run_script(t, seed);
      successes += e.success;
      satisfied += e.success && e.satisfied;
      if (!e.success && failures.size() < 2000)
        failures +=
            "seed " + std::to_string(seed) + ": " + (e.planned ? "check failed" : e.failure) + "\n";
    }
    INFO(t.name << ": " << successes << " successes\n" << failures);
    CHECK(successes >= 95);
    CHECK(satisfied == successes);
  }
}

TEST_CASE("same seed, same scene and episode; different seeds, different scenes", "[arm][tasks]") {
  for (const task& t : all_tasks()) {
    INFO(t.name);
    const episode a = run_script(t, 7), b = run_script(t, 7), c = run_script(t, 8);
    CHECK(a.actions == b.actions);
    CHECK(a.trace == b.trace);
    CHECK(a.margins == b.margins);
    std::mt19937_64 e7(7), e8(8);
    const scene s7 = t.make_scene(e7), s8 = t.make_scene(e8);
    bool differs = false;
    for (std::size_t j = 0; j < s7.objects.size(); ++j)
      differs = differs || s7.objects[j].pose.translation != s8.objects[j].pose.translation;
    CHECK(differs);
    CHECK(a.actions != c.actions);
  }
}

TEST_CASE("proposition gradients match finite differences near their boundaries",
          "[arm][tasks][gradient]") {
  // Every state of seed 0's scripted run where a margin lies within 2 cm of zero (up to 12 per
  // proposition): the gradient against differences of the margin over each joint, the world
  // copied and the arm placed (held objects follow). Where the margin is smooth (the two
  // one-sided differences agree) the gradient equals the central difference; at a kink (a min
  // switching, a width measured straight across a face) it lies between the one-sided ones.
  for (const task& t : all_tasks()) {
    std::mt19937_64 engine(0);
    world w(t.make_scene(engine));
    std::vector<int> states(t.propositions.size(), 0), smooth(states), kinks(states);
    std::vector<double> worst(t.propositions.size(), 0);
    const double h = 1e-6;
    const auto probe = [&](const world& s) {
      const margin_context c(s);
      for (std::size_t k = 0; k < t.propositions.size(); ++k) {
        if (states[k] >= 12) continue;
        const margin m = t.propositions[k].evaluate(c);
        if (std::abs(m.value) > 0.02 || m.gradient.norm() < 1e-9) continue;
        ++states[k];
        for (std::size_t i = 0; i < s.arms(); ++i)
          for (int j = 0; j < 7; ++j) {
            const auto value = [&](const world& copy) {
              return t.propositions[k].evaluate(margin_context(copy)).value;
            };
            const double forward = (at_joint(s, value, i, j, h) - m.value) / h;
            const double backward = (m.value - at_joint(s, value, i, j, -h)) / h;
            const double g = m.gradient[Eigen::Index(7 * i) + j];
            double error = 0;
            if (std::abs(forward - backward) > 1e-4) {
              ++kinks[k];
              error = std::max(
                  0.0, std::max(std::min(forward, backward) - g, g - std::max(forward, backward)));
            } else {
              ++smooth[k];
              error = std::abs((forward + backward) / 2 - g);
            }
            worst[k] = std::max(worst[k], error);
          }
      }
    };
    probe(w);
    script_options o;
    o.max_steps = t.max_steps;
    executor x(w, o, [&](const world& s, std::span<const double>) { probe(s); });
    for (script_step& s : scripted_solution(t)) s.run(x);
    int total = 0;
    for (int n : smooth) total += n;
    INFO(t.name);
    CHECK(total > 0);  // some proposition depends smoothly on the joints near its boundary
    for (std::size_t k = 0; k < t.propositions.size(); ++k) {
      INFO(t.name << " " << t.propositions[k].name << ": " << states[k] << " states, " << smooth[k]
                  << " smooth and " << kinks[k] << " kinked joint differences");
      CHECK(worst[k] < 1e-5);
    }
  }
}

TEST_CASE("a script with a primitive dropped or two swapped is reported violated",
          "[arm][tasks][script]") {
  // Per task, seed 0: the index of a step whose removal, and of a step whose exchange with the
  // next, breaks the order the formula asks for (the unedited run satisfies it, tested above).
  struct edits {
    const char* task;
    long drop, swap;
  };
  const edits table[] = {
      {"pick_meat", 2, 2},
      {"stack_cube", 2, 4},
      {"strike_cube", 5, 4},
      {"lift_barrier", 2, 2},
      {"pass_shoe", 9, 8},
      {"place_food", 5, 4},
      {"two_robots_stack_cube", 8, 7},
      {"camera_alignment", 4, 3},
      {"three_robots_stack_cube", 10, 10},
      {"take_photo", 6, 5},
      {"long_pipeline_delivery", 23, 26},
  };
  CHECK(std::size(table) == all_tasks().size());
  for (const edits& e : table) {
    const task& t = find_task(e.task);
    INFO(t.name << ": drop " << e.drop << " (" << scripted_solution(t)[std::size_t(e.drop)].name
                << "), swap " << e.swap << " (" << scripted_solution(t)[std::size_t(e.swap)].name
                << ")");
    REQUIRE(run_script(t, 0).satisfied);
    const episode dropped = run_script(t, 0, {.drop = e.drop});
    const episode swapped = run_script(t, 0, {.swap = e.swap});
    CHECK(dropped.planned);  // a violation, not a plan that failed
    CHECK(swapped.planned);
    CHECK_FALSE(dropped.satisfied);
    CHECK_FALSE(swapped.satisfied);
    CHECK(dropped.steps < run_script(t, 0).steps);  // the step was really left out
  }
}

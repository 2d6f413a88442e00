// Cell results and what is made of them: the Wilson interval against hand-computed values, the
// methods' names, a cell's JSON (round trips, the file's text, every refusal by file and field),
// the paper's tables as data (checked against the arm world's tasks and the averages it
// prints), collect() and the markdown tables against hand-made expected text, and the SVG bar
// chart parsed back (one bar per cell, heights proportional to the rates, whiskers at the
// interval's ends).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/detail/read_file.hpp"
#include "ltldiff/detail/write_file.hpp"
#include "ltldiff/experiment/cell_result.hpp"
#include "ltldiff/experiment/chart.hpp"
#include "ltldiff/experiment/paper_results.hpp"
#include "ltldiff/experiment/tables.hpp"
#include "temp_dir.hpp"

using namespace ltldiff::experiment;
namespace fs = std::filesystem;
using Catch::Matchers::StartsWith;

namespace {

// A cell of a paper task with `successes` of `episodes`; the other figures fixed.
cell_result make_cell(const std::string& task, const std::string& method, std::size_t demos,
                      std::size_t successes, std::size_t episodes) {
  cell_result c;
  const paper_task* p = find_paper_task(task);
  c.task = task;
  c.title = p ? std::string(p->title) : task;
  c.agents = p ? p->agents : 1;
  c.method = method;
  c.demos = demos;
  c.episodes = episodes;
  c.successes = successes;
  c.satisfied = successes;
  c.mean_steps = 250;
  c.training_steps = 4000;
  c.networks_trained = 1;
  c.wall_s = 10;
  c.seed = 1;
  c.command = "ltldiff experiment cell --task " + task + " --demos " + std::to_string(demos) +
              " --method " + method + " --seed 1";
  c.version = "0.1.0";
  c.evaluation_seeds_first = 1000000;
  c.evaluation_seeds_count = episodes;
  set_rates(c);
  return c;
}

// A cell file as a person writes it: Pick Meat, Base, 50 demos, 12 of 20, the interval to six
// decimals (Wilson, 12 / 20: [0.3865815008, 0.7811934676]).
const std::string hand_written_cell = R"({
  "task": "pick_meat",
  "title": "Pick Meat",
  "agents": 1,
  "method": "base",
  "demos": 50,
  "seed": 1,
  "episodes": 20,
  "successes": 12,
  "success_rate": 0.6,
  "ci95": [0.386582, 0.781193],
  "satisfied": 10,
  "satisfied_rate": 0.5,
  "collision_episodes": 2,
  "mean_steps": 231.5,
  "training_steps": 4000,
  "networks_trained": 1,
  "wall_s": 12.34,
  "evaluation_seeds_first": 1000000,
  "evaluation_seeds_count": 20,
  "variants": [],
  "proposition_failures": [],
  "command": "ltldiff experiment cell --task pick_meat --demos 50 --method base --seed 1",
  "version": "0.1.0"
}
)";

// parse_cell of hand_written_cell after `edit` on its JSON, named "cells/a.json".
template <class Edit>
cell_result parse_edited(Edit&& edit) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(hand_written_cell);
  edit(j);
  return parse_cell(j.dump(), "cells/a.json");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The Wilson interval and the methods

TEST_CASE("wilson_interval matches hand-computed 95 % intervals", "[experiment][wilson]") {
  // Decimal arithmetic to 40 digits of p̂ + z²/2n ± z·sqrt(p̂(1−p̂)/n + z²/4n²), over 1 + z²/n.
  struct row {
    std::size_t s, n;
    double low, high;
  };
  const row r = GENERATE(row{15, 20, 0.5312991224, 0.8881382986},
                         row{0, 20, 0.0, 0.1611251581},  // z² / (n + z²)
                         row{20, 20, 0.8388748419, 1.0}, row{50, 100, 0.4038315304, 0.5961684696},
                         row{1, 1, 0.2065493144, 1.0}, row{1, 8, 0.0224174915, 0.4708881822},
                         row{63, 100, 0.5322052958, 0.7181763947});
  CAPTURE(r.s, r.n);
  const std::array<double, 2> ci = wilson_interval(r.s, r.n);
  CHECK(ci[0] == Approx(r.low).margin(1e-9));
  CHECK(ci[1] == Approx(r.high).margin(1e-9));
}

TEST_CASE("wilson_interval is exact at its edges and refuses impossible counts",
          "[experiment][wilson]") {
  CHECK(wilson_interval(0, 0) == std::array<double, 2>{0.0, 1.0});
  CHECK(wilson_interval(0, 37)[0] == 0.0);
  CHECK(wilson_interval(37, 37)[1] == 1.0);
  for (std::size_t s = 0; s <= 30; ++s) {
    const auto [low, high] = wilson_interval(s, 30);
    CAPTURE(s);
    CHECK(low <= double(s) / 30);
    CHECK(double(s) / 30 <= high);
    CHECK(high - low > 0);
  }
  // A wider z, a wider interval: 90 % inside 95 %.
  const auto ninety = wilson_interval(15, 20, 1.6448536269514722);
  CHECK(ninety[0] > wilson_interval(15, 20)[0]);
  CHECK(ninety[1] < wilson_interval(15, 20)[1]);
  CHECK_THROWS_WITH(wilson_interval(21, 20),
                    "ltldiff::experiment::wilson_interval: 21 successes in 20 trials");
  CHECK_THROWS_WITH(wilson_interval(1, 20, 0.0),
                    "ltldiff::experiment::wilson_interval: z must be finite and > 0");
}

TEST_CASE("method_title names each method and refuses other keys", "[experiment][method]") {
  static_assert(method_index("base") == 0 && method_index("shielded") == 5 &&
                method_index("no_dfa_state") == 6);
  static_assert(!is_method("ltlr"));
  CHECK(method_title("base") == "Base");
  CHECK(method_title("ltldog_r") == "LTLDoG-R");
  CHECK(method_title("ltldiff") == "LTLDiff");
  CHECK(method_title("gen") == "Gen");
  CHECK(method_title("train") == "Train");
  CHECK(method_title("shielded") == "Shielded");
  CHECK(method_title("no_dfa_state") == "No DFA state");
  CHECK_THROWS_AS(method_title("ltlr"), ltldiff::error);
  CHECK_THROWS_WITH(method_title("ltlr"),
                    "ltldiff::experiment::method_title: unknown method 'ltlr' (methods: base, "
                    "ltldog_r, ltldiff, gen, train, shielded, no_dfa_state)");
}

// ---------------------------------------------------------------------------------------------
// A cell's JSON

TEST_CASE("a cell reads back from its file exactly", "[experiment][cell][json]") {
  const ltldiff::support::temp_dir tmp("ltldiff_results_test");
  cell_result c = make_cell("lift_barrier", "ltldiff", 100, 17, 20);
  c.satisfied = 18;
  set_rates(c);
  c.collision_episodes = 3;
  c.mean_steps = 402.0416666666667;
  c.wall_s = 3.0612345;
  c.seed = 18446744073709551615u;  // every uint64 survives JSON
  c.variants = {{"paper", 20, 17, 18}, {"lift_left_first", 10, 4, 5}};
  c.proposition_failures = {{"barrier lifted", 2}, {"both grasp", 0}};
  const fs::path file = tmp.path / "cell.json";
  write_cell(file, c);
  CHECK(read_cell(file) == c);
  CHECK(ltldiff::detail::read_file(file) == cell_text(c));

  SECTION("through nlohmann's to_json and from_json") {
    const nlohmann::json j = c;
    CHECK(j.get<cell_result>() == c);
    const nlohmann::ordered_json o = c;
    CHECK(o.get<cell_result>() == c);
    CHECK(o.begin().key() == "task");
    CHECK(std::prev(o.end()).key() == "version");
  }
  SECTION("the file's text: one member a line, ci95 and arrays of scalars on one line") {
    const auto number = [](double x) { return nlohmann::json(x).dump(); };
    const std::string expected =
        "{\n"
        "  \"task\": \"lift_barrier\",\n"
        "  \"title\": \"Lift Barrier\",\n"
        "  \"agents\": 2,\n"
        "  \"method\": \"ltldiff\",\n"
        "  \"demos\": 100,\n"
        "  \"seed\": 18446744073709551615,\n"
        "  \"episodes\": 20,\n"
        "  \"successes\": 17,\n"
        "  \"success_rate\": 0.85,\n"
        "  \"ci95\": [" +
        number(c.ci95[0]) + ", " + number(c.ci95[1]) +
        "],\n"
        "  \"satisfied\": 18,\n"
        "  \"satisfied_rate\": 0.9,\n"
        "  \"collision_episodes\": 3,\n"
        "  \"mean_steps\": 402.0416666666667,\n"
        "  \"training_steps\": 4000,\n"
        "  \"networks_trained\": 1,\n"
        "  \"wall_s\": 3.0612345,\n"
        "  \"evaluation_seeds_first\": 1000000,\n"
        "  \"evaluation_seeds_count\": 20,\n"
        "  \"variants\": [\n"
        "    {\n"
        "      \"variant\": \"paper\",\n"
        "      \"episodes\": 20,\n"
        "      \"successes\": 17,\n"
        "      \"satisfied\": 18\n"
        "    },\n"
        "    {\n"
        "      \"variant\": \"lift_left_first\",\n"
        "      \"episodes\": 10,\n"
        "      \"successes\": 4,\n"
        "      \"satisfied\": 5\n"
        "    }\n"
        "  ],\n"
        "  \"proposition_failures\": [\n"
        "    {\n"
        "      \"proposition\": \"barrier lifted\",\n"
        "      \"episodes\": 2\n"
        "    },\n"
        "    {\n"
        "      \"proposition\": \"both grasp\",\n"
        "      \"episodes\": 0\n"
        "    }\n"
        "  ],\n"
        "  \"command\": \"ltldiff experiment cell --task lift_barrier --demos 100 --method "
        "ltldiff --seed 1\",\n"
        "  \"version\": \"0.1.0\"\n"
        "}\n";
    CHECK(cell_text(c) == expected);
  }
}

TEST_CASE("a hand-written cell file reads, its rounded rates within tolerance",
          "[experiment][cell][json]") {
  const cell_result c = parse_cell(hand_written_cell, "cells/a.json");
  CHECK(c.task == "pick_meat");
  CHECK(c.successes == 12);
  CHECK(c.ci95 == std::array<double, 2>{0.386582, 0.781193});
  CHECK(c.wall_s == 12.34);
  CHECK(c.variants.empty());
  // Fields not in the format are ignored.
  CHECK(parse_edited([](auto& j) { j["machine"] = "2 cores"; }) == c);
}

TEST_CASE("the cell reader names the file and the field it refuses", "[experiment][cell][json]") {
  const std::string big = "18446744073709551615";
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j.erase("demos"); }),
                    "cells/a.json: missing field 'demos'");
  CHECK_THROWS_WITH(
      parse_edited([](auto& j) { j["demos"] = "50"; }),
      "cells/a.json: demos: expected a whole number from 0 to " + big + ", found \"50\"");
  CHECK_THROWS_WITH(
      parse_edited([](auto& j) { j["demos"] = -50; }),
      "cells/a.json: demos: expected a whole number from 0 to " + big + ", found -50");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["task"] = 3; }),
                    "cells/a.json: task: expected a string, found 3");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["wall_s"] = "slow"; }),
                    "cells/a.json: wall_s: expected a number, found \"slow\"");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["successes"] = 21; }),
                    "cells/a.json: successes: 21 is more than the episodes (20)");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["collision_episodes"] = 21; }),
                    "cells/a.json: collision_episodes: 21 is more than the episodes (20)");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["success_rate"] = 0.65; }),
                    "cells/a.json: success_rate: 0.650000 is not 12 / 20 = 0.600000");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["satisfied_rate"] = 0.6; }),
                    "cells/a.json: satisfied_rate: 0.600000 is not 10 / 20 = 0.500000");
  CHECK_THROWS_WITH(parse_edited([](auto& j) {
                      j["ci95"] = {0.4, 0.8};
                    }),
                    "cells/a.json: ci95: [0.400000, 0.800000] is not the 95 % Wilson interval "
                    "of 12 / 20, [0.386582, 0.781193]");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["ci95"] = {0.4}; }),
                    "cells/a.json: ci95: expected 2 numbers [low, high], found [0.4]");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["ci95"][1] = nullptr; }),
                    "cells/a.json: ci95[1]: expected a number, found null");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["method"] = "ltlr"; }),
                    "cells/a.json: method: unknown method 'ltlr' (methods: base, ltldog_r, "
                    "ltldiff, gen, train, shielded, no_dfa_state)");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["title"] = ""; }), "cells/a.json: title: empty");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["mean_steps"] = -1; }),
                    "cells/a.json: mean_steps: must be finite and ≥ 0");
  CHECK_THROWS_WITH(
      parse_edited([](auto& j) {
        j["variants"] = {
            {{"variant", "paper"}, {"episodes", 20}, {"successes", 30}, {"satisfied", 1}}};
      }),
      "cells/a.json: variants[0].successes: 30 is more than the episodes (20)");
  CHECK_THROWS_WITH(parse_edited([](auto& j) {
                      j["variants"] = {{{"variant", "paper"}, {"episodes", 20}, {"successes", 3}}};
                    }),
                    "cells/a.json: variants[0]: missing field 'satisfied'");
  CHECK_THROWS_WITH(parse_edited([](auto& j) { j["variants"] = {1}; }),
                    "cells/a.json: variants[0]: expected an object, found 1");
  CHECK_THROWS_WITH(
      parse_edited([](auto& j) {
        const nlohmann::ordered_json v = {
            {"variant", "paper"}, {"episodes", 2}, {"successes", 1}, {"satisfied", 1}};
        j["variants"] = {v, v};
      }),
      "cells/a.json: variants[1].variant: 'paper' appears twice");
  CHECK_THROWS_WITH(parse_edited([](auto& j) {
                      j["proposition_failures"] = {{{"proposition", "grasped"}, {"episodes", 21}}};
                    }),
                    "cells/a.json: proposition_failures[0].episodes: 21 is more than the "
                    "episodes (20)");
  CHECK_THROWS_WITH(parse_cell("[1]", "cells/a.json"),
                    "cells/a.json: (the top): expected an object, found [1]");
  CHECK_THROWS_WITH(parse_cell("{\"task\": ", "cells/a.json"),
                    StartsWith("cells/a.json: not valid JSON: "));
  CHECK_THROWS_AS(parse_cell("{}", "cells/a.json"), ltldiff::error);
}

TEST_CASE("read_cell and write_cell name the file; a bad cell is not written",
          "[experiment][cell][json]") {
  const ltldiff::support::temp_dir tmp("ltldiff_results_test");
  const fs::path missing = tmp.path / "none.json";
  CHECK_THROWS_WITH(read_cell(missing), "cannot open cell result '" + missing.string() +
                                            "': No such file or directory");
  cell_result c = make_cell("pick_meat", "base", 50, 12, 20);
  c.successes = 21;
  const fs::path file = tmp.path / "bad.json";
  CHECK_THROWS_WITH(write_cell(file, c), "ltldiff::experiment::write_cell: '" + file.string() +
                                             "': successes: 21 is more than the episodes (20)");
  CHECK_FALSE(fs::exists(file));
  c = make_cell("pick_meat", "base", 50, 12, 20);
  c.success_rate = 0.5;
  CHECK_THROWS_WITH(cell_text(c),
                    "ltldiff::experiment::cell_text: success_rate: 0.500000 is not "
                    "12 / 20 = 0.600000");
}

// ---------------------------------------------------------------------------------------------
// The paper's tables as data

TEST_CASE("the paper's rows are its tasks in its order, as the arm world has them",
          "[experiment][paper]") {
  static_assert(paper_tasks.size() == 11);
  // CHECK, not static_assert: -fsanitize=null makes pointer comparisons non-constant in GCC.
  CHECK(find_paper_task("pick_meat") == &paper_tasks[0]);
  CHECK(find_paper_task("nothing") == nullptr);
  const std::vector<std::string> order{"pick_meat",
                                       "stack_cube",
                                       "strike_cube",
                                       "pass_shoe",
                                       "place_food",
                                       "lift_barrier",
                                       "two_robots_stack_cube",
                                       "camera_alignment",
                                       "three_robots_stack_cube",
                                       "take_photo",
                                       "long_pipeline_delivery"};
  REQUIRE(order.size() == paper_tasks.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const paper_task& p = paper_tasks[k];
    CAPTURE(k);
    CHECK(p.task == order[k]);
    const ltldiff::arm::task& t = ltldiff::arm::find_task(p.task);
    CHECK(p.title == t.title);
    CHECK(p.agents == t.agents);
    if (k > 0) CHECK(p.agents >= paper_tasks[k - 1].agents);  // grouped by agent count
  }
}

TEST_CASE("the paper's printed averages are its rows' means rounded half up",
          "[experiment][paper]") {
  // This checks the transcription: a mistyped rate would (almost always) break its average.
  for (const paper_average& a : paper_averages)
    for (std::size_t d = 0; d < paper_demos.size(); ++d) {
      CAPTURE(a.agents, paper_demos[d]);
      std::array<int, 3> sum1{};
      std::array<int, 2> sum2{};
      int rows = 0;
      for (const paper_task& t : paper_tasks) {
        if (t.agents != a.agents) continue;
        ++rows;
        for (std::size_t m = 0; m < 3; ++m) sum1[m] += t.table1[d][m];
        for (std::size_t m = 0; m < 2; ++m) sum2[m] += t.table2[d][m];
      }
      for (std::size_t m = 0; m < 3; ++m)
        CHECK(a.table1[d][m] == (2 * sum1[m] + rows) / (2 * rows));
      for (std::size_t m = 0; m < 2; ++m)
        CHECK(a.table2[d][m] == (2 * sum2[m] + rows) / (2 * rows));
    }
}

TEST_CASE("paper_rate finds the paper's entry for a cell, and nothing it does not report",
          "[experiment][paper]") {
  static_assert(paper_rate("pick_meat", "base", 50) == 32);
  CHECK(paper_rate("pick_meat", "ltldog_r", 100) == 82);
  CHECK(paper_rate("lift_barrier", "ltldiff", 150) == 96);
  CHECK(paper_rate("camera_alignment", "train", 100) == 67);
  CHECK(paper_rate("pass_shoe", "gen", 150) == 10);
  CHECK(paper_rate("take_photo", "ltldiff", 150) == 24);
  CHECK_FALSE(paper_rate("pick_meat", "shielded", 50));
  CHECK_FALSE(paper_rate("pick_meat", "base", 20));
  CHECK_FALSE(paper_rate("toy", "base", 50));
  CHECK(paper_average_rate(2, "ltldiff", 150) == 47);
  CHECK(paper_average_rate(3, "gen", 100) == 21);
  CHECK_FALSE(paper_average_rate(5, "base", 50));
}

// ---------------------------------------------------------------------------------------------
// collect and the tables

namespace {

// The grid folder of the table tests: one hand-written file, the rest written by write_cell,
// and files collect must pass over. Pick Meat / Base 50 at 12 of 20 and Camera Alignment /
// LTLDiff 150 at 1 of 8 (12.5 %, rounded up); the 1-agent Base average at 50 demos is the tie
// (60 + 15) / 2 = 37.5.
void write_grid(const fs::path& dir) {
  ltldiff::detail::write_file(dir / "a_pick_meat_base_50.json", hand_written_cell);
  const auto put = [&](const cell_result& c) {
    write_cell(dir / (c.task + "_" + c.method + "_" + std::to_string(c.demos) + ".json"), c);
  };
  put(make_cell("pick_meat", "ltldog_r", 50, 15, 20));
  put(make_cell("pick_meat", "ltldiff", 50, 20, 20));
  put(make_cell("stack_cube", "base", 50, 3, 20));
  put(make_cell("lift_barrier", "base", 100, 0, 20));
  put(make_cell("lift_barrier", "ltldiff", 100, 17, 20));
  put(make_cell("camera_alignment", "ltldiff", 150, 1, 8));
  put(make_cell("take_photo", "shielded", 50, 5, 20));
  put(make_cell("pick_meat", "gen", 50, 9, 20));
  put(make_cell("pick_meat", "train", 50, 14, 20));
  put(make_cell("stack_cube", "train", 50, 5, 20));
  put(make_cell("strike_cube", "train", 50, 10, 20));
  // Not cells: another extension, a temporary, a folder (with a cell in it), a folder named *.json.
  ltldiff::detail::write_file(dir / "notes.txt", "not a cell");
  ltldiff::detail::write_file(dir / "z.json.tmp", "{");
  fs::create_directories(dir / "old");
  ltldiff::detail::write_file(dir / "old" / "a.json", hand_written_cell);
  fs::create_directories(dir / "folder.json");
}

}  // namespace

TEST_CASE("collect reads the cell files of a folder in name order", "[experiment][collect]") {
  const ltldiff::support::temp_dir tmp("ltldiff_results_test");
  write_grid(tmp.path);
  const std::vector<cell_result> cells = collect(tmp.path);
  REQUIRE(cells.size() == 12);
  CHECK(cells[0] == parse_cell(hand_written_cell, "a"));
  CHECK(cells[1].task == "camera_alignment");  // camera_alignment_ltldiff_150.json
  CHECK(cells[11].task == "take_photo");
  CHECK(collect(tmp.path / "old").size() == 1);
  fs::create_directories(tmp.path / "empty");
  CHECK(collect(tmp.path / "empty").empty());
}

TEST_CASE("collect refuses two files of one cell, naming both", "[experiment][collect]") {
  const ltldiff::support::temp_dir tmp("ltldiff_results_test");
  write_grid(tmp.path);
  ltldiff::detail::write_file(tmp.path / "b_again.json", hand_written_cell);
  CHECK_THROWS_WITH(collect(tmp.path),
                    (tmp.path / "b_again.json").string() +
                        ": the same cell (task pick_meat, method base, 50 demos) as " +
                        (tmp.path / "a_pick_meat_base_50.json").string());
  CHECK_THROWS_WITH(
      collect(tmp.path / "none"),
      "cannot collect cells from '" + (tmp.path / "none").string() + "': no such folder");
  CHECK_THROWS_WITH(
      collect(tmp.path / "notes.txt"),
      "cannot collect cells from '" + (tmp.path / "notes.txt").string() + "': not a folder");
  ltldiff::detail::write_file(tmp.path / "b_again.json", "{}");
  CHECK_THROWS_WITH(collect(tmp.path),
                    (tmp.path / "b_again.json").string() + ": missing field 'task'");
}

TEST_CASE("collect reproduces a hand-made Table 1", "[experiment][collect][tables]") {
  const ltldiff::support::temp_dir tmp("ltldiff_results_test");
  write_grid(tmp.path);
  const std::string expected =
      "| Agents | Task | 50 · Base | 50 · LTLDoG-R | 50 · LTLDiff | 50 · Shielded | 100 · Base | "
      "100 · LTLDoG-R | 100 · LTLDiff | 100 · Shielded | 150 · Base | 150 · LTLDoG-R | 150 · "
      "LTLDiff | 150 · Shielded |\n"
      "|:--|:--|:-:|:-:|:-:|:-:|:-:|:-:|:-:|:-:|:-:|:-:|:-:|:-:|\n"
      "| 1-agent | Pick Meat | 60 (32) | 75 (65) | 100 (80) | – | – (61) | – (82) | – (93) | – | "
      "– (58) | – (76) | – (87) | – |\n"
      "|  | Stack Cube | 15 (17) | – (13) | – (9) | – | – (38) | – (27) | – (18) | – | – (44) | "
      "– (32) | – (21) | – |\n"
      "|  | Strike Cube | – (26) | – (66) | – (80) | – | – (42) | – (55) | – (64) | – | – (40) | "
      "– (62) | – (75) | – |\n"
      "|  | Average | 38† (25) | 75† (48) | 100† (56) | – | – (47) | – (55) | – (58) | – | – "
      "(47) | – (57) | – (61) | – |\n"
      "| 2-agent | Pass Shoe | – (9) | – (5) | – (0) | – | – (20) | – (12) | – (3) | – | – (12) "
      "| – (9) | – (7) | – |\n"
      "|  | Place Food | – (5) | – (18) | – (25) | – | – (23) | – (23) | – (23) | – | – (20) | "
      "– (23) | – (25) | – |\n"
      "|  | Lift Barrier | – (24) | – (67) | – (81) | – | 0 (60) | – (82) | 85 (92) | – | – "
      "(58) | – (84) | – (96) | – |\n"
      "|  | Two Robots Stack Cube | – (14) | – (22) | – (27) | – | – (27) | – (32) | – (35) | – "
      "| – (20) | – (48) | – (60) | – |\n"
      "|  | Average | – (13) | – (28) | – (33) | – | 0† (33) | – (37) | 85† (38) | – | – (28) | "
      "– (41) | – (47) | – |\n"
      "| 3-agent | Camera Alignment | – (7) | – (45) | – (56) | – | – (10) | – (60) | – (73) | – "
      "| – (19) | – (55) | 13 (67) | – |\n"
      "|  | Three Robots Stack Cube | – (8) | – (9) | – (10) | – | – (2) | – (3) | – (3) | – | "
      "– (22) | – (14) | – (7) | – |\n"
      "|  | Average | – (8) | – (27) | – (33) | – | – (6) | – (32) | – (38) | – | – (21) | – "
      "(35) | 13† (37) | – |\n"
      "| 4-agent | Take Photo | – (5) | – (9) | – (12) | 25 | – (8) | – (10) | – (12) | – | – "
      "(20) | – (16) | – (24) | – |\n"
      "|  | Long Pipeline Delivery | – (0) | – (0) | – (0) | – | – (0) | – (0) | – (0) | – | – "
      "(0) | – (0) | – (0) | – |\n"
      "|  | Average | – (3) | – (5) | – (6) | 25† | – (4) | – (5) | – (6) | – | – (10) | – (8) "
      "| – (12) | – |\n"
      "\n"
      "Success rate (%) over each cell's 8 to 20 episodes: ours (kinematic world, "
      "low-dimensional state), then the paper's in parentheses (SAPIEN, RGB observations); – "
      "where there is no cell. Ours is successes / episodes rounded half up; Average is the mean "
      "over the group's tasks present, rounded half up, beside the paper's printed average; † "
      "marks an average over fewer tasks than the group has; Shielded, the shielded closed "
      "loop, is not one of the paper's methods.\n";
  CHECK(table1_markdown(collect(tmp.path)) == expected);
}

TEST_CASE("collect reproduces a hand-made Table 2", "[experiment][collect][tables]") {
  const ltldiff::support::temp_dir tmp("ltldiff_results_test");
  write_grid(tmp.path);
  const std::string expected =
      "| Agents | Task | 50 · Gen | 50 · Train | 100 · Gen | 100 · Train | 150 · Gen | 150 · "
      "Train |\n"
      "|:--|:--|:-:|:-:|:-:|:-:|:-:|:-:|\n"
      "| 1-agent | Pick Meat | 45 (45) | 70 (74) | – (72) | – (86) | – (68) | – (80) |\n"
      "|  | Stack Cube | – (6) | 25 (7) | – (10) | – (15) | – (12) | – (20) |\n"
      "|  | Strike Cube | – (55) | 50 (74) | – (52) | – (59) | – (60) | – (69) |\n"
      "|  | Average | 45† (35) | 48 (52) | – (45) | – (53) | – (47) | – (56) |\n"
      "| 2-agent | Pass Shoe | – (1) | – (0) | – (5) | – (3) | – (10) | – (7) |\n"
      "|  | Place Food | – (15) | – (23) | – (20) | – (22) | – (23) | – (23) |\n"
      "|  | Lift Barrier | – (60) | – (75) | – (70) | – (85) | – (75) | – (89) |\n"
      "|  | Two Robots Stack Cube | – (18) | – (25) | – (30) | – (33) | – (45) | – (56) |\n"
      "|  | Average | – (24) | – (31) | – (31) | – (36) | – (38) | – (44) |\n"
      "| 3-agent | Camera Alignment | – (10) | – (52) | – (40) | – (67) | – (55) | – (62) |\n"
      "|  | Three Robots Stack Cube | – (8) | – (9) | – (1) | – (3) | – (2) | – (7) |\n"
      "|  | Average | – (9) | – (31) | – (21) | – (35) | – (29) | – (35) |\n"
      "| 4-agent | Take Photo | – (6) | – (9) | – (6) | – (11) | – (7) | – (12) |\n"
      "|  | Long Pipeline Delivery | – (0) | – (0) | – (0) | – (0) | – (0) | – (0) |\n"
      "|  | Average | – (3) | – (5) | – (3) | – (6) | – (4) | – (6) |\n"
      "\n"
      "Success rate (%) over each cell's 20 episodes: ours (kinematic world, low-dimensional "
      "state), then the paper's in parentheses (SAPIEN, RGB observations); – where there is no "
      "cell. Ours is successes / episodes rounded half up; Average is the mean over the group's "
      "tasks present, rounded half up, beside the paper's printed average; † marks an average "
      "over fewer tasks than the group has.\n";
  CHECK(table2_markdown(collect(tmp.path)) == expected);
}

TEST_CASE("Table 1 without cells is the paper's, and has no Shielded column",
          "[experiment][tables]") {
  const std::string table = table1_markdown({});
  CHECK(table.find("Shielded") == std::string::npos);
  CHECK(table.find("| 1-agent | Pick Meat | – (32) | – (65) | – (80) | – (61) |") !=
        std::string::npos);
  CHECK(table.find("†") == std::string::npos);
  CHECK(table.find("over each cell's episodes:") != std::string::npos);
}

TEST_CASE("Table 2 grows a No DFA state column when such a cell is given", "[experiment][tables]") {
  CHECK(table2_markdown({}).find("No DFA state") == std::string::npos);
  const std::vector<cell_result> cells{make_cell("lift_barrier", "no_dfa_state", 100, 3, 20),
                                       make_cell("lift_barrier", "train", 100, 9, 20)};
  const std::string table = table2_markdown(cells);
  CHECK(table.find("| 100 · Gen | 100 · Train | 100 · No DFA state |") != std::string::npos);
  // Ours only, after Train: 9/20 = 45 %, 3/20 = 15 % (no paper figure).
  CHECK(table.find("| Lift Barrier | – (60) | – (75) | – | – (70) | 45 (85) | 15 |") !=
        std::string::npos);
  CHECK(table.find("No DFA state, LTLDiff with g_φ not told the DFA state") != std::string::npos);
}

TEST_CASE("the tables refuse two cells with one key", "[experiment][tables]") {
  const std::vector<cell_result> cells{make_cell("pick_meat", "base", 50, 1, 2),
                                       make_cell("pick_meat", "base", 50, 2, 2)};
  CHECK_THROWS_WITH(table1_markdown(cells),
                    "ltldiff::experiment::table1_markdown: two cells for task pick_meat, method "
                    "base, 50 demos");
  CHECK_THROWS_WITH(cells_markdown(cells),
                    "ltldiff::experiment::cells_markdown: two cells for task pick_meat, method "
                    "base, 50 demos");
}

TEST_CASE("cells_markdown lists every figure of every cell in the tables' order",
          "[experiment][tables]") {
  cell_result pick = parse_cell(hand_written_cell, "a");
  cell_result lift = make_cell("lift_barrier", "ltldiff", 100, 17, 20);
  lift.satisfied = 18;
  set_rates(lift);
  lift.mean_steps = 402.04;
  lift.networks_trained = 0;
  lift.wall_s = 3.06;
  lift.variants = {{"paper", 20, 17, 18}, {"lift_left_first", 10, 4, 5}};
  lift.proposition_failures = {{"barrier lifted", 2}};
  cell_result camera = make_cell("camera_alignment", "ltldiff", 150, 1, 8);
  camera.satisfied = 0;
  set_rates(camera);
  camera.collision_episodes = 8;
  cell_result toy = make_cell("toy", "base", 50, 0, 0);
  toy.title = "Toy | Task";
  // Given out of order: the paper's tasks come first, in its order, the others after.
  const std::vector<cell_result> cells{toy, camera, lift, pick};
  const std::string expected =
      "| Task | Method | Demos | Episodes | Success % | 95 % CI | Satisfied % | Collisions | "
      "Mean steps | Trained | Steps/network | Wall s |\n"
      "|:--|:--|--:|--:|--:|:-:|--:|--:|--:|--:|--:|--:|\n"
      "| Pick Meat | Base | 50 | 20 | 60 | 38.7–78.1 | 50 | 2 | 231.5 | 1 | 4000 | 12.3 |\n"
      "| Lift Barrier | LTLDiff | 100 | 20 | 85 | 64.0–94.8 | 90 | 0 | 402.0 | 0 | 4000 | 3.1 |\n"
      "| Camera Alignment | LTLDiff | 150 | 8 | 13 | 2.2–47.1 | 0 | 8 | 250.0 | 1 | 4000 | 10.0 "
      "|\n"
      "| Toy \\| Task | Base | 50 | 0 | – | 0.0–100.0 | – | 0 | 250.0 | 1 | 4000 | 10.0 |\n"
      "\n"
      "Success: RoboFactory's check passed; 95 % CI: its Wilson interval (%); Satisfied: the "
      "executed proposition trace satisfies the task's formula; Collisions: episodes with a "
      "collision; Mean steps: world steps per episode; Trained: networks trained for the cell "
      "(the others came from the cache); Steps/network: training steps per network; Wall s: the "
      "cell's wall time, training included.\n"
      "\n"
      "| Task | Method | Demos | Variant | Episodes | Success % | Satisfied % |\n"
      "|:--|:--|--:|:--|--:|--:|--:|\n"
      "| Lift Barrier | LTLDiff | 100 | paper | 20 | 85 | 90 |\n"
      "| Lift Barrier | LTLDiff | 100 | lift_left_first | 10 | 40 | 50 |\n"
      "\n"
      "Per formula variant: the policy told that variant's z_φ; Satisfied: the executed trace "
      "satisfies that variant's formula.\n"
      "\n"
      "| Task | Method | Demos | Proposition | Never held |\n"
      "|:--|:--|--:|:--|--:|\n"
      "| Lift Barrier | LTLDiff | 100 | barrier lifted | 2 / 20 |\n"
      "\n"
      "Never held: the episodes in which the proposition was false at every step.\n";
  CHECK(cells_markdown(cells) == expected);
  // Without variants or proposition failures, only the first table.
  const std::string one = cells_markdown(std::vector<cell_result>{pick});
  CHECK(one.find("Variant") == std::string::npos);
  CHECK(one.find("Never held") == std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// The SVG bar chart

namespace {

using attributes = std::map<std::string, std::string>;

// The attributes of the first element `tag` with class `css_class` in `text`. (A hand parser:
// GCC 12's <regex> trips -Wmaybe-uninitialized in the sanitizer build.)
attributes element(const std::string& text, const std::string& tag, const std::string& css_class) {
  const std::string open = "<" + tag + " class=\"" + css_class + "\"";
  const std::size_t at = text.find(open);
  REQUIRE(at != std::string::npos);
  const std::size_t end = text.find('>', at);
  REQUIRE(end != std::string::npos);
  const std::string body = text.substr(at + open.size(), end - at - open.size());
  attributes a;
  for (std::size_t k = 0;;) {
    const std::size_t equals = body.find("=\"", k);
    if (equals == std::string::npos) break;
    const std::size_t close = body.find('"', equals + 2);
    REQUIRE(close != std::string::npos);
    const std::size_t name = body.rfind(' ', equals) + 1;
    a[body.substr(name, equals - name)] = body.substr(equals + 2, close - equals - 2);
    k = close + 1;
  }
  return a;
}

double number(const attributes& a, const std::string& name) {
  REQUIRE(a.count(name));
  return std::stod(a.at(name));
}

// The parts of `text` between each `open` and the next (or the end).
std::vector<std::string> blocks(const std::string& text, const std::string& open) {
  std::vector<std::string> out;
  for (std::size_t at = text.find(open); at != std::string::npos;) {
    const std::size_t next = text.find(open, at + open.size());
    out.push_back(text.substr(at, next == std::string::npos ? std::string::npos : next - at));
    at = next;
  }
  return out;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("the bar chart has a bar per cell, its height the rate, its whisker the interval",
          "[experiment][chart]") {
  const ltldiff::support::temp_dir tmp("ltldiff_results_test");
  write_grid(tmp.path);
  const std::vector<cell_result> cells = collect(tmp.path);
  const std::vector<std::string> methods{"base", "ltldog_r", "ltldiff", "gen", "train"};
  const std::vector<std::size_t> demos{50, 100, 150};
  const std::string svg = bar_chart_svg(cells, 1, demos, methods);
  CAPTURE(svg);

  const std::vector<std::string> panels = blocks(svg, "<g class=\"panel\"");
  REQUIRE(panels.size() == 3);
  std::size_t bars = 0;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const std::string& panel = panels[p];
    CHECK(element(panel, "g", "panel").at("data-demos") == std::to_string(demos[p]));
    const double zero = number(element(panel, "line", "grid\" data-percent=\"0"), "y1");
    const double hundred = number(element(panel, "line", "grid\" data-percent=\"100"), "y1");
    const double scale = zero - hundred;  // px per rate 1
    REQUIRE(scale > 0);
    for (const std::string& cell : blocks(panel, "<g class=\"cell\">")) {
      const attributes bar = element(cell, "rect", "bar");
      const attributes whisker = element(cell, "line", "whisker");
      const cell_result* c = ltldiff::experiment::detail::find_cell(
          cells, bar.at("data-task"), bar.at("data-method"), std::stoul(bar.at("data-demos")));
      REQUIRE(c);
      CAPTURE(c->task, c->method, c->demos);
      CHECK(c->demos == demos[p]);
      CHECK(c->agents == 1);
      const double rate = double(c->successes) / double(c->episodes);
      // Two decimals per coordinate: within 0.01 px.
      CHECK(number(bar, "height") == Approx(rate * scale).margin(0.01));
      CHECK(number(bar, "y") + number(bar, "height") == Approx(zero).margin(0.01));
      CHECK(number(whisker, "y1") == Approx(zero - c->ci95[0] * scale).margin(0.01));
      CHECK(number(whisker, "y2") == Approx(zero - c->ci95[1] * scale).margin(0.01));
      CHECK(number(whisker, "x1") ==
            Approx(number(bar, "x") + number(bar, "width") / 2).margin(0.01));
      ++bars;
    }
  }
  std::size_t expected_bars = 0;
  for (const cell_result& c : cells)
    if (c.agents == 1 && std::find(methods.begin(), methods.end(), c.method) != methods.end())
      ++expected_bars;
  CHECK(expected_bars == 8);
  CHECK(bars == expected_bars);
  CHECK(count(svg, "<rect class=\"bar\"") == expected_bars);
  // Every other (task, method, demos) has its "–"; every one has the paper's tick, and the legend
  // one more.
  CHECK(count(svg, "<g class=\"missing\">") == 3 * 5 * 3 - expected_bars);
  CHECK(count(svg, "<line class=\"paper\"") == 3 * 5 * 3 + 1);
  // The paper's tick of Pick Meat, Base, 50 demos at 32 %.
  const std::string first = panels[0];
  const double zero = number(element(first, "line", "grid\" data-percent=\"0"), "y1");
  const double hundred = number(element(first, "line", "grid\" data-percent=\"100"), "y1");
  const attributes tick = element(blocks(first, "<g class=\"paper\">")[0], "line", "paper");
  CHECK(number(tick, "y1") == Approx(zero - 0.32 * (zero - hundred)).margin(0.01));

  SECTION("deterministic, self-contained text") {
    CHECK(bar_chart_svg(cells, 1, demos, methods) == svg);
    CHECK(svg.find("-0.00") == std::string::npos);
    CHECK(svg.find("<script") == std::string::npos);
    CHECK(svg.find("href") == std::string::npos);
    CHECK(svg.find("url(") == std::string::npos);
    CHECK(count(svg, "<g class=\"cell\">") == count(svg, "</title>\n<rect class=\"bar\""));
  }
  SECTION("the bars of a group in the methods' order") {
    const std::string panel = panels[0];
    const std::vector<std::string> in_panel = blocks(panel, "<g class=\"cell\">");
    REQUIRE(in_panel.size() == 8);  // every 1-agent cell is at 50 demos; Pick Meat's five first
    double previous = 0;
    for (std::size_t k = 0; k < 5; ++k) {
      const attributes bar = element(in_panel[k], "rect", "bar");
      CHECK(bar.at("data-task") == "pick_meat");
      CHECK(bar.at("data-method") == methods[k]);
      CHECK(number(bar, "x") > previous);
      previous = number(bar, "x");
    }
  }
}

TEST_CASE("the bar chart's titles and legend say what is drawn", "[experiment][chart]") {
  const std::vector<cell_result> cells{make_cell("camera_alignment", "ltldiff", 150, 1, 8)};
  const std::string svg = bar_chart_svg(cells, 3);
  CHECK(svg.find(">3-agent tasks: success rate (%), ours and the paper&apos;s</text>") !=
        std::string::npos);
  for (const char* text :
       {">Base</text>", ">LTLDoG-R</text>", ">LTLDiff</text>", ">paper (SAPIEN, RGB)</text>",
        ">95 % Wilson interval</text>", ">50 demonstrations</text>", ">150 demonstrations</text>",
        ">Camera Alignment</text>", ">Three Robots</text>", ">Stack Cube</text>"})
    CHECK(svg.find(text) != std::string::npos);
  CHECK(svg.find("<title>Camera Alignment, LTLDiff, 150 demonstrations: 13 % of 8 episodes, 95 % "
                 "interval 2.2–47.1 %, paper 67 %</title>") != std::string::npos);
  CHECK(count(svg, "<rect class=\"bar\"") == 1);
}

TEST_CASE("the bar chart draws every method, each in its own colour", "[experiment][chart]") {
  std::vector<cell_result> cells;
  std::vector<std::string> methods;
  for (const std::string_view m : method_keys) {
    methods.emplace_back(m);
    cells.push_back(make_cell("lift_barrier", std::string(m), 50, 1, 20));
  }
  const std::string svg = bar_chart_svg(cells, 2, {50}, methods);
  CHECK(count(svg, "<rect class=\"bar\"") == method_keys.size());
  std::set<std::string> colours(ltldiff::experiment::detail::method_palette.begin(),
                                ltldiff::experiment::detail::method_palette.end());
  CHECK(colours.size() == method_keys.size());
  for (const std::string& c : colours) CHECK(svg.find(c) != std::string::npos);
  CHECK(svg.find(">No DFA state</text>") != std::string::npos);
}

TEST_CASE("the bar chart refuses what it cannot draw", "[experiment][chart]") {
  const std::string where = "ltldiff::experiment::bar_chart_svg: ";
  CHECK_THROWS_WITH(bar_chart_svg({}, 5), where + "no task of the paper has 5 agents");
  CHECK_THROWS_WITH(bar_chart_svg({}, 1, {}), where + "no demonstration counts");
  CHECK_THROWS_WITH(bar_chart_svg({}, 1, {50}, {}), where + "no methods");
  CHECK_THROWS_WITH(bar_chart_svg({}, 1, {50}, {"ltlr"}),
                    where +
                        "unknown method 'ltlr' (methods: base, ltldog_r, ltldiff, gen, train, "
                        "shielded, no_dfa_state)");
  CHECK_THROWS_WITH(bar_chart_svg({}, 1, {50}, {"base", "base"}),
                    where + "method 'base' appears twice");
  CHECK_THROWS_WITH(bar_chart_svg({}, 1, {50, 50}), where + "demonstration count 50 appears twice");
  const std::vector<cell_result> twice{make_cell("pick_meat", "base", 50, 1, 2),
                                       make_cell("pick_meat", "base", 50, 2, 2)};
  CHECK_THROWS_WITH(
      bar_chart_svg(twice, 1),
      "ltldiff::experiment::bar_chart_svg: two cells for task pick_meat, method base, "
      "50 demos");
}

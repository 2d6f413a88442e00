#include "ltldiff/spec/spec.hpp"

#include <filesystem>

#include <catch2/catch.hpp>

#include "data_dir.hpp"
#include "ltldiff/ltlf/embedding.hpp"
#include "ltldiff/ltlf/evaluate.hpp"
#include "ltldiff/ltlf/read_trace.hpp"
#include "paper_formulas.hpp"

using ltldiff::spec::identifier_of;
using ltldiff::spec::task_spec;
namespace lf = ltldiff::ltlf;

namespace {
const char* pick_meat = R"json({
  "task": "Pick Meat",
  "propositions": ["meat grasped", "meat lifted", "meat reaches target height"],
  "ltl_formula": "G(!p3 -> (!p3 U p1)) & G(p1 -> X(F p2)) & G(p2 -> F p3)"
})json";

std::string message(std::string_view json, ltldiff::spec::spec_options o = {}) {
  try {
    (void)task_spec::parse(json, "s.json", o);
  } catch (const ltldiff::spec_error& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("identifiers are snake_case forms of the proposition text", "[spec]") {
  CHECK(identifier_of("meat grasped") == "meat_grasped");
  CHECK(identifier_of("Agent 1 grasps  barrier!") == "agent_1_grasps_barrier");
  CHECK(identifier_of("pot's lid -- opened") == "pot_s_lid_opened");
  CHECK(identifier_of("3 cubes") == "_3_cubes");
  CHECK(identifier_of("!!!").empty());
}

TEST_CASE("a specification parses and resolves its atoms", "[spec]") {
  task_spec s = task_spec::parse(pick_meat);
  CHECK(s.task() == "Pick Meat");
  CHECK(s.propositions().size() == 3);
  CHECK(s.atoms() ==
        std::vector<std::string>{"meat_grasped", "meat_lifted", "meat_reaches_target_height"});
  CHECK(s.formula_string() ==
        "G(!meat_reaches_target_height -> !meat_reaches_target_height U meat_grasped) & "
        "G(meat_grasped -> X F meat_lifted) & G(meat_lifted -> F meat_reaches_target_height)");
  CHECK(s.warnings().empty());
}

TEST_CASE("p1..pn, quoted text and identifiers name the same atoms", "[spec]") {
  const auto with = [](std::string formula) {
    return std::string(
               R"({"task": "t", "propositions": ["meat grasped", "meat lifted"], "ltl_formula": )") +
           nlohmann::json(formula).dump() + "}";
  };
  task_spec a = task_spec::parse(with("p1 U p2"));
  task_spec b = task_spec::parse(with("\"meat grasped\" U \"meat lifted\""));
  task_spec c = task_spec::parse(with("meat_grasped U meat_lifted"));
  task_spec d = task_spec::parse(with("p1 U meat_lifted"));
  CHECK(a.formula_string() == "meat_grasped U meat_lifted");
  CHECK(b.formula_string() == a.formula_string());
  CHECK(c.formula_string() == a.formula_string());
  CHECK(d.formula_string() == a.formula_string());
  CHECK(a.embedding() == b.embedding());
}

TEST_CASE("specification errors name the field, line and column", "[spec]") {
  CHECK(message("{\"task\": \"t\",\n \"propositions\": [\"a\"],\n}") ==
        "s.json:3:1: malformed JSON: syntax error while parsing object key - unexpected '}'; "
        "expected string literal");
  CHECK(message("[1]") == "s.json:1:1: a specification must be a JSON object");
  // Found by fuzzing: a number too large for any type is not a syntax error to nlohmann.
  CHECK(message("{\"task\": \"t\",\n  \"agents\": 7e7777777777}") ==
        "s.json:2:13: malformed JSON: number overflow parsing '7e7777777777'");
  CHECK(message(R"({"propositions": ["a"], "ltl_formula": "F p1"})") ==
        "s.json:1:1: field 'task': missing (required)");
  CHECK(message(R"({"task": 3, "propositions": ["a"], "ltl_formula": "F p1"})") ==
        "s.json:1:10: field 'task': must be a string");
  CHECK(message(R"({"task": "t", "propositions": [], "ltl_formula": "F p1"})") ==
        "s.json:1:31: field 'propositions': must be a non-empty array of strings");
  CHECK(message("{\"task\": \"t\",\n  \"propositions\": [\"a\", \"b\", \"a\"], \"ltl_formula\": "
                "\"F p1\"}") ==
        "s.json:2:30: field 'propositions': duplicate proposition 'a' (also proposition 1)");
  CHECK(message(R"({"task": "t", "propositions": ["A b", "a  b"], "ltl_formula": "F p1"})") ==
        "s.json:1:39: field 'propositions': propositions 1 and 2 have the same identifier 'a_b'");
  CHECK(message(R"({"task": "t", "propositions": ["x", "p1"], "ltl_formula": "F p1"})") ==
        "s.json:1:37: field 'propositions': proposition 2's identifier 'p1' is also the "
        "positional name of proposition 1");
  CHECK(message(R"({"task": "t", "propositions": ["a"]})") ==
        "s.json:1:1: field 'ltl_formula': missing (required)");
  CHECK(message(R"({"task": "t", "propositions": ["a"], "ltl_formula": "G(p1 ->"})") ==
        "s.json:1:53: field 'ltl_formula': ltlf parse error at byte 7: expected a formula, found "
        "end of input\n  G(p1 ->\n         ^");
  CHECK(message(R"({"task": "t", "propositions": ["a"], "ltl_formula": "F p2"})") ==
        "s.json:1:53: field 'ltl_formula': 'p2' is not a declared proposition (write p1..p1, a "
        "proposition's text in double quotes, or its identifier: [a])");
  CHECK(message(R"({"task": "t", "propositions": ["a"], "ltl_formula": "p1 & !p1"})") ==
        "s.json:1:53: field 'ltl_formula': has no temporal operator (a task needs at least one "
        "of X WX F G U R W)");
  CHECK(message(R"({"task": "t", "propositions": ["a", "b"], "ltl_formula": "F p1"})",
                {.unused_propositions_are_errors = true}) ==
        "s.json:1:37: field 'propositions': proposition 2 ('b') is declared but the formula "
        "never uses it");
  CHECK(message(R"({"task": "t", "agents": 0, "propositions": ["a"], "ltl_formula": "F a"})") ==
        "s.json:1:25: field 'agents': must be a positive integer");
}

TEST_CASE("unused propositions and unknown fields are warnings by default", "[spec]") {
  task_spec s = task_spec::parse(
      R"({"task": "t", "propositions": ["a", "b"], "ltl_formula": "F p1", "note": 1})");
  CHECK(s.warnings() ==
        std::vector<std::string>{"proposition 2 ('b') is declared but the formula never uses it",
                                 "unknown field 'note' ignored"});
}

TEST_CASE("to_json writes a specification that parses back the same", "[spec]") {
  task_spec s = task_spec::parse(pick_meat);
  task_spec t = task_spec::parse(s.to_json());
  CHECK(t.task() == s.task());
  CHECK(t.propositions() == s.propositions());
  CHECK(t.formula_string() == s.formula_string());
}

TEST_CASE("the paper's 11 task files load and match the appendix table", "[spec][paper]") {
  const auto paper =
      ltldiff::support::read_paper_formulas(ltldiff::support::data_path("paper_formulas.txt"));
  std::size_t loaded = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(ltldiff::support::data_path("specs"))) {
    INFO(entry.path());
    task_spec s =
        task_spec::read_file(entry.path().string(), {.unused_propositions_are_errors = true});
    const auto row =
        std::find_if(paper.begin(), paper.end(), [&](const auto& t) { return t.name == s.task(); });
    REQUIRE(row != paper.end());
    CHECK(s.agents() == row->agents);
    CHECK(s.propositions() == row->propositions);
    CHECK(s.ltl_formula() == row->formula);
    CHECK_FALSE(s.description().empty());
    CHECK_FALSE(s.target_condition().empty());
    CHECK(s.warnings().empty());
    // The resolved formula embeds as the appendix formula over p1..pn.
    lf::formula_store p;
    CHECK(s.embedding() ==
          lf::embed<float>(p, lf::parse(p, row->formula), ltldiff::support::atom_names(*row)));
    ++loaded;
  }
  CHECK(loaded == 11);
}

TEST_CASE("a specification file that cannot be opened is an error naming it", "[spec]") {
  CHECK_THROWS_WITH(task_spec::read_file("/nonexistent/x.json"),
                    "cannot open specification '/nonexistent/x.json': No such file or directory");
}

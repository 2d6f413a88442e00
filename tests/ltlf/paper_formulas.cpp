// The paper's 11 formulas (data/paper_formulas.txt) on hand-written traces. Traces use the
// compact notation over p1..pn; each comment says why the verdict is what it is.
//
// A finding that shapes every trace here: in LTLf, X is strong (false at the last step), so
// G(p -> X(F q)) forbids p at the last step. Three of the formulas are therefore unsatisfiable
// on every finite trace; see docs/ltlf.md, "The paper's formulas on finite traces".
#include <catch2/catch.hpp>

#include "data_dir.hpp"
#include "ltldiff/ltlf.hpp"
#include "paper_formulas.hpp"

using namespace ltldiff::ltlf;

namespace {

struct expectation {
  std::string task;
  std::vector<std::string> satisfying;
  std::vector<std::string> violating;
};

const std::vector<expectation> expectations = {
    {"Pick Meat",
     // grasp, lift while grasped, reach the height: the grasp flag is off at the final step,
     // because p1 -> X(F p2) cannot hold at the last step.
     {"{};p1;p1,p2;p2,p3"},
     {// the grasp still holds at the last step: X(F p2) is false there
      "{};p1;p1,p2;p1,p2,p3",
      // lifted but never at the target height: p2 -> F p3 fails
      "p1;p1,p2;p2",
      // the height is reached before any grasp: !p3 U p1 fails at step 0
      "{};p3"}},
    {"Stack Cube",
     // grasp, then the placement with alignment and height
     {"{};p1;p2,p3,p4"},
     {// placed but not above the red cube: p2 -> (p3 & p4) fails
      "{};p1;p2,p3",
      // placed before it was ever grasped: !p2 U p1 fails at step 0
      "{};p2,p3,p4"}},
    {"Strike Cube",
     // identified (kept until the strike), grasped, above the cube, struck while above
     {"p1;p1,p2;p1,p2,p3;p2,p3,p4"},
     {// struck while the hammer is not above the cube: p4 -> p3 fails
      "p1;p1,p2;p2,p4",
      // identification lapses before the strike: at step 1 !p4 U p1 has no p1 left
      "p1;p2;p2,p3;p2,p3,p4"}},
    {"Lift Barrier",
     // one arm, both arms, lifted and stable (the grasp flag off at the last step)
     {"p1;p1,p2,p3;p1,p2,p3;p4,p5"},
     {// both arms grasp but "both grasp" is false: (p1 & p2) -> p3 fails at step 1
      "p1;p1,p2;p3;p4,p5",
      // at the height but not stable: p4 -> p5 fails
      "p1,p2,p3;p4"}},
    {"Pass Shoe",
     // first arm grasps (until the pass), pass with second arm grasping, then target
     {"p1;p1,p2,p3;p2,p3,p4"},
     {// at the target without the second arm's grasp: p4 -> p3 fails
      "p1;p1,p2,p3;p2,p4",
      // the shoe never reaches the target: (p2 & p3) -> F p4 fails
      "p1;p1,p2,p3;p2,p3"}},
    {"Place Food",
     // lid opened, then lid and food both, then food in the pot near the centre
     {"p1;p1,p2;p3,p4"},
     {// food grasped but the lid never opened: (p1 | p2) -> F(p1 & p2) fails
      "p2;p3,p4",
      // inside the pot but off centre: p3 -> p4 fails
      "p1;p1,p2;p3"}},
    {"Two Robots Stack Cube",
     {},  // unsatisfiable: see the exhaustive test below
     {    // the intended run: blue cube placed, red grasped, red stacked — still violated
      "p1;p1,p2;p1,p3,p4,p5", "{};p1;p1,p2;p1,p2,p3,p4,p5"}},
    {"Camera Alignment",
     // object and camera in place with the sides grasped, then aligned with the grasp released
     {"p3;p1,p2,p3;p1,p2,p4"},
     {// the grasp flag still on at the last step: (p1 & p2 & p3) -> X(F p4) fails there
      "p3;p1,p2,p3;p1,p2,p3,p4",
      // aligned before the object reached its position: p4 -> (p1 & p2) fails
      "p2,p3;p2,p4"}},
    {"Three Robots Stack Cube",
     {},  // unsatisfiable
     {"p1;p1,p2;p1,p2,p3,p4", "p1;p2;p2,p3,p4"}},
    {"Take Photo",
     {},  // unsatisfiable
     {"p1,p2;p1,p2,p3,p4;p1,p2,p3,p4,p5", "p1,p2,p3,p4;p5"}},
    {"Long Pipeline Delivery",
     // Only satisfiable with the shoe at the target (p5, hence p4) from the moment the first
     // arm lets go: every !p5 step needs a p1 now or later, and p1 needs a strictly later p2,
     // p2 a later p3, p3 a later p4 & F p5.
     {"p1;p1,p4,p5;p2,p4,p5;p3,p4,p5;p4,p5"},
     {// the intended order, target reached only at the end: at step 3 (!p5) there is no p1
      // left before p5 — !p5 U p1 fails
      "p1;p1,p2;p1,p2,p3;p3;p4,p5",
      // the final placement without the target: p5 -> p4 fails
      "p1;p1,p4,p5;p2,p4,p5;p3,p5;p4,p5"}},
};

const std::vector<ltldiff::support::paper_task>& tasks() {
  static const auto t =
      ltldiff::support::read_paper_formulas(ltldiff::support::data_path("paper_formulas.txt"));
  return t;
}

bool check_both(formula_store& s, formula f, const trace& tr) {
  const bool fast = holds(s, f, tr);
  REQUIRE(fast == naive_holds(s, f, tr));
  return fast;
}

}  // namespace

TEST_CASE("the data file holds the paper's 11 tasks", "[ltlf][paper]") {
  REQUIRE(tasks().size() == 11);
  CHECK(tasks()[0].name == "Pick Meat");
  CHECK(tasks()[0].propositions ==
        std::vector<std::string>{"meat grasped", "meat lifted", "meat reaches target height"});
  CHECK(tasks()[10].name == "Long Pipeline Delivery");
  int agents = 0;
  for (const auto& t : tasks()) agents += t.agents;
  CHECK(agents == 1 + 1 + 1 + 2 + 2 + 2 + 2 + 3 + 3 + 4 + 4);
  formula_store s;
  for (const auto& t : tasks()) {
    INFO(t.name);
    const formula f = parse(s, t.formula);
    // Every declared proposition is used, and nothing else.
    auto atoms = program(s, f).atoms();
    std::sort(atoms.begin(), atoms.end());
    CHECK(atoms == ltldiff::support::atom_names(t));
  }
}

TEST_CASE("the paper's formulas on hand-written traces", "[ltlf][paper]") {
  REQUIRE(expectations.size() == tasks().size());
  for (std::size_t i = 0; i < tasks().size(); ++i) {
    const auto& task = tasks()[i];
    const auto& e = expectations[i];
    REQUIRE(task.name == e.task);
    formula_store s;
    const formula f = parse(s, task.formula);
    const auto props = ltldiff::support::atom_names(task);
    for (const auto& text : e.satisfying) {
      INFO(task.name << " should satisfy " << text);
      CHECK(check_both(s, f, parse_trace_string(text, props)));
    }
    for (const auto& text : e.violating) {
      INFO(task.name << " should violate " << text);
      CHECK_FALSE(check_both(s, f, parse_trace_string(text, props)));
    }
  }
}

// At the last step: X is false, so the triggers of every X (p1, the p2 of the middle
// conjunct, or the conjunction of p1..p4) are false; the G(... -> ...) consequent then forbids
// the goal proposition; and G(!goal -> (!goal U trigger)) demands the trigger now. Exhaustive
// check on all traces up to length 3, through the batch evaluator.
TEST_CASE("Two/Three Robots Stack Cube and Take Photo are unsatisfiable", "[ltlf][paper]") {
  for (const char* name : {"Two Robots Stack Cube", "Three Robots Stack Cube", "Take Photo"}) {
    const auto& task = *std::find_if(tasks().begin(), tasks().end(),
                                     [&](const auto& t) { return t.name == name; });
    INFO(name);
    formula_store s;
    evaluator ev(s, parse(s, task.formula));
    const auto props = ltldiff::support::atom_names(task);
    const std::size_t P = props.size();
    std::vector<std::size_t> lengths;
    for (std::size_t T = 1; T <= 3; ++T)
      for (std::size_t code = 0; code < (std::size_t{1} << (P * T)); ++code) lengths.push_back(T);
    trace_batch batch(props, lengths);
    std::size_t lane = 0;
    for (std::size_t T = 1; T <= 3; ++T)
      for (std::size_t code = 0; code < (std::size_t{1} << (P * T)); ++code, ++lane)
        for (std::size_t bit = 0; bit < P * T; ++bit)
          if ((code >> bit) & 1u) batch.set(lane, bit % P, bit / P);
    const std::vector<bool> verdicts = ev.holds(batch);
    CHECK(std::count(verdicts.begin(), verdicts.end(), true) == 0);
  }
}

TEST_CASE("reading X as weak WX makes the three unsatisfiable formulas satisfiable",
          "[ltlf][paper]") {
  const std::vector<std::pair<std::string, std::string>> repaired = {
      {"Two Robots Stack Cube", "{};p1;p1,p2;p1,p2,p3,p4,p5"},
      {"Three Robots Stack Cube", "p1;p1,p2;p1,p2,p3,p4"},
      {"Take Photo", "p1,p2;p1,p2,p3,p4;p1,p2,p3,p4,p5"},
  };
  // No structured binding: clang 14's lambdas cannot capture one.
  for (const auto& entry : repaired) {
    const std::string &name = entry.first, &text = entry.second;
    const auto& task = *std::find_if(tasks().begin(), tasks().end(),
                                     [&](const auto& t) { return t.name == name; });
    std::string weak = task.formula;
    for (std::size_t at; (at = weak.find(" X(")) != std::string::npos;) weak.replace(at, 3, " WX(");
    INFO(name << ": " << weak);
    formula_store s;
    const trace tr = parse_trace_string(text, ltldiff::support::atom_names(task));
    CHECK(check_both(s, parse(s, weak), tr));
    CHECK_FALSE(check_both(s, parse(s, task.formula), tr));
  }
}

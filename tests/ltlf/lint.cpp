#include "ltldiff/ltlf/lint.hpp"

#include <filesystem>

#include <catch2/catch.hpp>

#include "data_dir.hpp"
#include "ltldiff/ltlf/evaluate.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/spec/spec.hpp"

using namespace ltldiff::ltlf;

TEST_CASE("unsatisfiable formulas: a minimal conflict, and the X-as-WX check", "[ltlf][lint]") {
  formula_store s;
  const lint_report r = lint(s, parse(s, "F b & G a & F !a"));
  CHECK(r.unsatisfiable);
  CHECK_FALSE(r.usable());
  CHECK(r.conflict == std::vector<std::string>{"G a", "F !a"});
  CHECK_FALSE(r.weak_next_repairs);
  const lint_report x = lint(s, parse(s, "G(a -> X a) & F a"));
  CHECK(x.unsatisfiable);
  CHECK(x.weak_next_repairs);
  REQUIRE(x.weak_next_witness);
  CHECK(holds(s, parse(s, "G(a -> WX a) & F a"), *x.weak_next_witness));
  CHECK(x.to_string().find("reading X as WX makes it satisfiable") != std::string::npos);
}

TEST_CASE("the X-as-WX check weakens nested X too", "[ltlf][lint]") {
  // a & F !a forces two steps; then G X(c & X d) needs the inner X weak at the second to last step.
  formula_store s;
  const lint_report r = lint(s, parse(s, "a & F !a & G X(c & X d)"));
  CHECK(r.unsatisfiable);
  CHECK(r.weak_next_repairs);
  REQUIRE(r.weak_next_witness);
  CHECK(holds(s, parse(s, "a & F !a & G WX(c & WX d)"), *r.weak_next_witness));
  CHECK(lint(s, parse(s, "a & F !a & G WX(c & X d)")).unsatisfiable);  // outer X alone: no repair
}

TEST_CASE("valid formulas and witnesses", "[ltlf][lint]") {
  formula_store s;
  const lint_report v = lint(s, parse(s, "F a | G !a"));
  CHECK(v.valid);
  CHECK(v.to_string() == "valid: every finite trace satisfies it (it constrains nothing)\n");
  const formula f = parse(s, "a U b");
  const lint_report ok = lint(s, f, {"a", "b", "c"});
  CHECK(ok.usable());
  REQUIRE(ok.witness);
  CHECK(holds(s, f, *ok.witness));
  CHECK_FALSE(holds(s, f, *ok.counterexample));
  CHECK(ok.unused_propositions == std::vector<std::string>{"c"});
}

TEST_CASE("vacuous occurrences", "[ltlf][lint]") {
  formula_store s;
  // a | F a: the first a adds nothing (F a already covers step 0).
  const lint_report r = lint(s, parse(s, "a | F a"));
  REQUIRE(r.vacuous.size() == 1);
  CHECK(r.vacuous[0].occurrence == "a");
  CHECK(r.vacuous[0].index == 2);
  CHECK(r.vacuous[0].as_false);
  CHECK_FALSE(r.vacuous[0].as_true);
  CHECK(lint(s, parse(s, "a U b")).vacuous.empty());
}

TEST_CASE("lint over the paper's 11 specifications", "[ltlf][lint][paper]") {
  // The findings recorded in docs/lint.md.
  std::map<std::string, std::string> findings;
  for (const auto& entry :
       std::filesystem::directory_iterator(ltldiff::support::data_path("specs"))) {
    ltldiff::spec::task_spec t = ltldiff::spec::task_spec::read_file(entry.path().string());
    const lint_report r = lint(t.store(), t.formula(), t.atoms());
    INFO(t.task() << ":\n" << r.to_string());
    CHECK(r.unused_propositions.empty());
    CHECK_FALSE(r.valid);
    const bool unsat = t.task() == "Two Robots Stack Cube" ||
                       t.task() == "Three Robots Stack Cube" || t.task() == "Take Photo";
    CHECK(r.unsatisfiable == unsat);
    if (unsat) CHECK(r.weak_next_repairs);
    findings[t.task()] = r.to_string();
  }
  CHECK(findings.size() == 11);
}

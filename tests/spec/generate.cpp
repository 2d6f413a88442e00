#include "ltldiff/spec/generate.hpp"

#include <fstream>
#include <iterator>

#include <catch2/catch.hpp>
#include "data_dir.hpp"

using namespace ltldiff::spec;

namespace {

std::string spec_json(std::string_view formula,
                      std::string_view props = R"(["item grasped", "item lifted"])") {
  return std::string(R"({"task": "Lift", "propositions": )") + std::string(props) +
         R"(, "ltl_formula": ")" + std::string(formula) + "\"}";
}

// Answers generation calls from a script and re-examination calls with a fixed reply.
struct scripted_model {
  std::vector<std::string> answers;
  std::string reexamination = "1";
  std::size_t calls = 0, reexaminations = 0;
  std::string last_reexamination_prompt;
  std::string operator()(std::string_view system, std::string_view user) {
    if (system == reexamine_system_prompt) {
      ++reexaminations;
      last_reexamination_prompt = std::string(user);
      return reexamination;
    }
    if (answers.at(calls) == "THROW") {
      ++calls;
      throw ltldiff::error::create("connection refused");
    }
    return answers.at(calls++);
  }
};

scripted_model ten_candidates() {
  scripted_model m;
  m.answers = {
      "```json\n" + spec_json("G(p1 -> F p2)") + "\n```",                // 1 kept, group 1
      "Here you go: " + spec_json("G(!p1 | F p2)") + " Hope it helps.",  // 2 kept, ≡ 1
      R"({"task": "Lift", "propositions": ["item grasped"], "ltl_formula": "F p1",})",  // 3 bad
                                                                                        // JSON
      spec_json("F p3"),                                           // 4 undeclared
      spec_json("G(p1 -> F p2)"),                                  // 5 duplicate of 1
      spec_json("p1 U p2"),                                        // 6 kept, group 2
      "I think the task is about lifting.",                        // 7 no JSON
      spec_json("p2 U p1", R"(["item lifted", "item grasped"])"),  // 8 duplicate of 6
      spec_json("G(p1 -> F p2) & (p1 | !p1)"),                     // 9 kept, ≡ 1
      "THROW",                                                     // 10 model fails
  };
  return m;
}

}  // namespace

TEST_CASE("every candidate is validated and reported", "[spec][generate]") {
  scripted_model m = ten_candidates();
  std::vector<std::size_t> progress;
  generate_options o;
  o.on_candidate = [&](const candidate& c) { progress.push_back(c.index); };
  const generation_result r = generate_spec("Task: Lift", m, o);
  CHECK(m.calls == 10);
  CHECK(progress == std::vector<std::size_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  const auto& c = r.report.candidates;
  REQUIRE(c.size() == 10);
  using s = candidate_status;
  const std::vector<s> status{s::kept, s::kept,     s::rejected,  s::rejected, s::duplicate,
                              s::kept, s::rejected, s::duplicate, s::kept,     s::rejected};
  for (std::size_t i = 0; i < 10; ++i) CHECK(c[i].status == status[i]);
  CHECK(c[2].reason ==
        "candidate 3:1:74: malformed JSON: syntax error while parsing object key - unexpected "
        "'}'; expected string literal");
  CHECK(c[3].reason.find("'p3' is not a declared proposition") != std::string::npos);
  CHECK(c[4].reason == "the same specification as candidate 1");
  CHECK(c[6].reason == "no JSON object in the answer");
  CHECK(c[7].reason == "the same specification as candidate 6");
  CHECK(c[9].reason == "the model call failed: connection refused");
  CHECK(c[0].formula == "G(item_grasped -> F item_lifted)");
  // Equivalence (minimal DFAs): 1, 2, 5 and 9 say the same; 6 and 8 something else.
  CHECK(c[0].group == c[1].group);
  CHECK(c[0].group == c[8].group);
  CHECK(c[5].group == c[7].group);
  CHECK(c[0].group != c[5].group);
}

TEST_CASE("the model re-examines the distinct candidates and picks one", "[spec][generate]") {
  scripted_model m = ten_candidates();
  m.reexamination = "After re-examining, candidate 3 fits best.";
  const generation_result r = generate_spec("Task: Lift", m);
  CHECK(m.reexaminations == 1);
  // Shown: the four distinct valid candidates (1, 2, 6, 9), numbered 1..4; "3" is candidate 6.
  CHECK(m.last_reexamination_prompt.find("[4] ") != std::string::npos);
  CHECK(m.last_reexamination_prompt.find("[5] ") == std::string::npos);
  CHECK(m.last_reexamination_prompt.find("Task: Lift") == 18);
  REQUIRE(r.spec);
  CHECK(r.report.chosen == 6);
  CHECK(r.spec->formula_string() == "item_grasped U item_lifted");
  CHECK(r.report.selection == "chosen by the model on re-examination (its option 3 of 4)");
}

TEST_CASE("an unusable re-examination falls back to the largest equivalent group",
          "[spec][generate]") {
  for (const char* reply : {"I cannot decide.", "7", "0", "THROW"}) {
    INFO(reply);
    scripted_model m = ten_candidates();
    m.reexamination = reply;
    const generation_result r = generate_spec("Task: Lift", m);
    REQUIRE(r.spec);
    // Group {1, 2, 5, 9} has 4 of the 6 valid candidates; 1 and 2 tie on length, 1 is first.
    CHECK(r.report.chosen == 1);
    CHECK(r.report.selection.find("the largest group of equivalent candidates (4 of 6 valid), "
                                  "shortest formula") != std::string::npos);
  }
}

TEST_CASE("ties between groups go to the shortest formula", "[spec][generate]") {
  scripted_model m;
  m.answers = {spec_json("G(p1 -> F p2) & F p1"), spec_json("F p2 & G p1")};
  generate_options o;
  o.k = 2;
  o.reexamine = false;
  const generation_result r = generate_spec("Task: Lift", m, o);
  CHECK(m.reexaminations == 0);
  REQUIRE(r.spec);
  CHECK(r.report.chosen == 2);
  CHECK(r.report.selection ==
        "re-examination off; the largest group of equivalent candidates (1 of 2 valid), "
        "shortest formula");
}

TEST_CASE("unsatisfiable and valid candidates are rejected with the reason", "[spec][generate]") {
  scripted_model m;
  m.answers = {spec_json("G p1 & F !p1"), spec_json("G(p1 -> X p1) & F p1"),
               spec_json("F p1 | G !p1 | F p2"), spec_json("F p1 & F p2")};
  generate_options o;
  o.k = 4;
  const generation_result r = generate_spec("Task: Lift", m, o);
  const auto& c = r.report.candidates;
  CHECK(c[0].reason ==
        "unsatisfiable: no finite trace satisfies it (its minimal DFA accepts nothing)");
  CHECK(c[1].reason ==
        "unsatisfiable: no finite trace satisfies it (its minimal DFA accepts nothing); "
        "reading X as WX would make it satisfiable");
  CHECK(c[2].reason == "valid: every finite trace satisfies it (it constrains nothing)");
  REQUIRE(r.spec);
  CHECK(r.report.chosen == 4);
}

TEST_CASE("a single distinct candidate needs no re-examination", "[spec][generate]") {
  scripted_model m;
  m.answers = {spec_json("F p1 & F p2"), "oops", spec_json("F p1 & F p2")};
  generate_options o;
  o.k = 3;
  const generation_result r = generate_spec("Task: Lift", m, o);
  CHECK(m.reexaminations == 0);
  REQUIRE(r.spec);
  CHECK(r.report.chosen == 1);
  CHECK(r.report.selection == "the only distinct valid candidate");
}

TEST_CASE("no valid candidate gives no specification and the reasons", "[spec][generate]") {
  scripted_model m;
  m.answers = {"nothing", spec_json("p1 & p2"), "THROW"};
  generate_options o;
  o.k = 3;
  const generation_result r = generate_spec("Task: Lift", m, o);
  CHECK_FALSE(r.spec);
  CHECK(r.report.chosen == 0);
  CHECK(r.report.selection == "no valid candidate");
  CHECK(r.report.candidates[1].reason.find("has no temporal operator") != std::string::npos);
}

TEST_CASE("a candidate's rejection is a reason, not an exception", "[spec][generate]") {
  const auto no_json = ltldiff::spec::detail::examine_candidate("nothing", 1, {});
  CHECK_FALSE(no_json.spec);
  CHECK(no_json.rejection == extract_json_object("nothing").reason);
  const auto undeclared = ltldiff::spec::detail::examine_candidate(spec_json("F p3"), 4, {});
  CHECK_FALSE(undeclared.spec);
  CHECK(undeclared.rejection.starts_with("candidate 4:1:"));  // the validation message, verbatim
  const auto ok = ltldiff::spec::detail::examine_candidate(spec_json("F p1 & F p2"), 1, {});
  REQUIRE(ok.spec);
  CHECK(ok.rejection.empty());
  scripted_model m;
  m.answers = {"nothing", "THROW"};
  generate_options o;
  o.k = 2;
  const generation_result r = generate_spec("Task: Lift", m, o);
  CHECK(r.report.candidates[0].reason == no_json.rejection);
  CHECK(r.report.candidates[1].reason == "the model call failed: connection refused");
  CHECK(r.report.candidates[1].status == candidate_status::rejected);
}

TEST_CASE("the prompts are the paper's", "[spec][prompt]") {
  CHECK(paper_system_prompt.starts_with("You are an expert in robotics and formal methods.\n"));
  CHECK(paper_system_prompt.find("- Use ! for negation.\n") != std::string_view::npos);
  CHECK(paper_system_prompt.ends_with("Return only the JSON object.\n"));
  CHECK(task_description("Take Photo", 4, "A camera and an object.", "Aligned.") ==
        "Task: Take Photo\nAgent: 4\nA camera and an object.\n\nTarget Condition:\nAligned.\n");
}

TEST_CASE("the system prompt in the header is the one in data/prompts", "[spec][prompt]") {
  std::ifstream in(ltldiff::support::data_path("prompts/paper_system_prompt.txt"),
                   std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(file == paper_system_prompt);
}

// ltldiff/spec/generate.hpp — the paper's LTLf generator: ask a language model k times,
// validate every candidate, then re-examine (the model picks one) or fall back to a
// deterministic choice among semantically equivalent candidates.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/dfa.hpp"
#include "ltldiff/ltlf/lint.hpp"
#include "ltldiff/ltlf/transform.hpp"
#include "ltldiff/spec/extract.hpp"
#include "ltldiff/spec/prompt.hpp"
#include "ltldiff/spec/spec.hpp"

namespace ltldiff::spec {

// A language model: any callable std::string(std::string_view system, std::string_view user).
template <class M>
concept language_model = requires(M& m, std::string_view s) {
  { m(s, s) } -> std::convertible_to<std::string>;
};

enum class candidate_status { kept, duplicate, rejected };

[[nodiscard]] constexpr std::string_view to_string(candidate_status s) noexcept {
  return s == candidate_status::kept        ? "kept"
         : s == candidate_status::duplicate ? "duplicate"
                                            : "rejected";
}

struct candidate {
  std::size_t index = 0;  // 1-based, in the order asked
  std::string answer;     // the model's raw text
  candidate_status status = candidate_status::rejected;
  std::string reason;     // why rejected, or which candidate it duplicates
  std::string written;    // valid candidates: ltl_formula as the model wrote it
  std::string formula;    // valid candidates: the resolved formula, canonical form
  std::size_t group = 0;  // valid candidates: equivalence group, 1-based
};

struct generation_report {
  std::vector<candidate> candidates;
  std::size_t chosen = 0;  // index of the chosen candidate, 0 if none
  std::string selection;   // how it was chosen
};

struct generation_result {
  std::optional<task_spec> spec;
  generation_report report;
};

struct generate_options {
  std::size_t k = 10;       // candidates to ask for (the paper: ten)
  spec_options validation;  // passed to task_spec::parse
  bool reexamine = true;    // ask the model to choose among distinct candidates
  std::function<void(const candidate&)> on_candidate;  // progress, after each candidate
};

namespace detail {

// The first whole number in a re-examination answer, if it names one of `count` candidates.
[[nodiscard]] inline std::optional<std::size_t> chosen_number(std::string_view answer,
                                                              std::size_t count) {
  const std::size_t d = answer.find_first_of("0123456789");
  if (d == std::string_view::npos) return std::nullopt;
  std::size_t n = 0, i = d;
  for (; i < answer.size() && answer[i] >= '0' && answer[i] <= '9' && n <= count; ++i)
    n = n * 10 + static_cast<std::size_t>(answer[i] - '0');
  if (n < 1 || n > count) return std::nullopt;
  return n;
}

// A model's answer examined: the specification it gives, or why it is rejected.
struct examined_candidate {
  std::optional<task_spec> spec;
  std::string rejection;  // set exactly when spec is empty
};

// Extracts, validates and lints one answer. A rejection is a value: the extraction's reason,
// the validation or automaton error's message, or the lint finding.
[[nodiscard]] inline examined_candidate examine_candidate(std::string_view answer,
                                                          std::size_t index,
                                                          const spec_options& validation) {
  const extracted_json ex = extract_json_object(answer);
  if (!ex.ok()) return {std::nullopt, ex.reason};
  examined_candidate out;
  ltlf::lint_report lint;
  try {
    out.spec = task_spec::parse(ex.json, "candidate " + std::to_string(index), validation);
    lint = ltlf::lint(out.spec->store(), out.spec->formula(), {}, 0);
  } catch (const std::exception& e) {  // spec_error, or a formula too deep for the automaton
    return {std::nullopt, e.what()};
  }
  // A formula nothing satisfies, or everything does, cannot guide anything.
  if (!lint.usable()) {
    std::string why = lint.to_string();
    why = why.substr(0, why.find('\n'));
    if (lint.weak_next_repairs) why += "; reading X as WX would make it satisfiable";
    return {std::nullopt, why};
  }
  return out;
}

}  // namespace detail

// Asks `model` for options.k candidates for the task `description` (the paper's system
// prompt; the description as the user message, e.g. made by task_description()), keeps the
// valid ones, and chooses one:
//  - a single distinct valid candidate is chosen outright;
//  - otherwise the model re-examines the task and the distinct candidates and names one;
//  - if that answer is unusable (or options.reexamine is off), the largest group of
//    equivalent candidates wins (the same propositions and the same language, decided on
//    their minimal DFAs; duplicates count), ties going to the shortest formula, then to the
//    earliest candidate.
// Candidates that are unsatisfiable or valid (lint) are rejected with the reason.
// A model call that throws rejects that candidate. The report lists every candidate and why.
template <language_model Model>
[[nodiscard]] generation_result generate_spec(std::string_view description, Model&& model,
                                              const generate_options& options = {}) {
  generation_result result;
  auto& report = result.report;
  std::vector<task_spec> specs;      // the kept candidates, in order
  std::vector<std::size_t> spec_of;  // candidate → index into specs (duplicates too)
  std::map<std::pair<std::vector<std::string>, std::string>, std::size_t> seen;  // → candidate
  for (std::size_t i = 1; i <= options.k; ++i) {
    candidate c;
    c.index = i;
    spec_of.push_back(SIZE_MAX);
    std::optional<task_spec> spec;
    bool answered = true;
    try {
      c.answer = model(paper_system_prompt, description);
    } catch (const std::exception& e) {
      answered = false;
      c.reason = std::string("the model call failed: ") + e.what();
    }
    if (answered) {
      detail::examined_candidate ex = detail::examine_candidate(c.answer, i, options.validation);
      c.reason = std::move(ex.rejection);
      spec = std::move(ex.spec);
    }
    if (spec) {
      c.written = spec->ltl_formula();
      c.formula = spec->formula_string();
      std::vector<std::string> key_props = spec->propositions();
      std::sort(key_props.begin(), key_props.end());
      auto [it, fresh] = seen.emplace(std::make_pair(key_props, c.formula), i);
      if (fresh) {
        c.status = candidate_status::kept;
        spec_of.back() = specs.size();
        specs.push_back(std::move(*spec));
      } else {
        c.status = candidate_status::duplicate;
        c.reason = "the same specification as candidate " + std::to_string(it->second);
        spec_of.back() = spec_of[it->second - 1];
      }
    } else {
      c.status = candidate_status::rejected;
    }
    report.candidates.push_back(std::move(c));
    if (options.on_candidate) options.on_candidate(report.candidates.back());
  }
  if (specs.empty()) {
    report.selection = "no valid candidate";
    return result;
  }

  // Equivalence groups over the kept specifications: the same propositions and the same
  // language (decided on minimal DFAs), compared in one shared store.
  std::vector<std::size_t> group_of(specs.size());
  {
    ltlf::formula_store shared;
    std::vector<std::pair<std::vector<std::string>, ltlf::formula>> reps;  // per group
    for (std::size_t s = 0; s < specs.size(); ++s) {
      std::vector<std::string> atoms = specs[s].atoms();
      std::sort(atoms.begin(), atoms.end());
      const ltlf::formula f = ltlf::copy(specs[s].store(), specs[s].formula(), shared);
      std::size_t g = 0;
      while (g < reps.size() && !(reps[g].first == atoms &&
                                  ltlf::check_equivalence(shared, reps[g].second, f).equivalent))
        ++g;
      if (g == reps.size()) reps.emplace_back(atoms, f);
      group_of[s] = g + 1;
    }
  }
  std::vector<std::size_t> first_kept(specs.size()), group_size(specs.size() + 1, 0);
  for (auto& c : report.candidates) {
    if (c.status == candidate_status::rejected) continue;
    const std::size_t s = spec_of[c.index - 1];
    c.group = group_of[s];
    ++group_size[c.group];
    if (c.status == candidate_status::kept) first_kept[s] = c.index;
  }

  std::optional<std::size_t> chosen;  // into specs
  if (specs.size() == 1) {
    chosen = 0;
    report.selection = "the only distinct valid candidate";
  } else if (options.reexamine) {
    std::vector<std::string> shown;
    for (const task_spec& s : specs) shown.push_back(s.to_json(-1));
    std::string answer;
    try {
      answer = model(reexamine_system_prompt, reexamine_prompt(description, shown));
      if (const auto n = detail::chosen_number(answer, specs.size())) {
        chosen = *n - 1;
        report.selection = "chosen by the model on re-examination (its option " +
                           std::to_string(*n) + " of " + std::to_string(specs.size()) + ")";
      } else {
        report.selection = "re-examination answer unusable ('" + answer.substr(0, 60) + "'); ";
      }
    } catch (const std::exception& e) {
      report.selection = std::string("re-examination failed (") + e.what() + "); ";
    }
  } else {
    report.selection = "re-examination off; ";
  }
  if (!chosen) {
    std::size_t best = 0;
    for (std::size_t s = 1; s < specs.size(); ++s) {
      const auto size = [&](std::size_t x) { return group_size[group_of[x]]; };
      const auto len = [&](std::size_t x) { return specs[x].formula_string().size(); };
      if (size(s) > size(best) || (size(s) == size(best) && len(s) < len(best))) best = s;
    }
    chosen = best;
    const auto valid =
        std::count_if(report.candidates.begin(), report.candidates.end(),
                      [](const candidate& c) { return c.status != candidate_status::rejected; });
    report.selection += "the largest group of equivalent candidates (" +
                        std::to_string(group_size[group_of[best]]) + " of " +
                        std::to_string(valid) + " valid), shortest formula";
  }
  report.chosen = first_kept[*chosen];
  result.spec = std::move(specs[*chosen]);
  return result;
}

}  // namespace ltldiff::spec

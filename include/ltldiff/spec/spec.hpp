// ltldiff/spec/spec.hpp — task specifications: the paper's {task, propositions, ltl_formula}
// JSON, validated, with the formula's atoms resolved to the declared propositions.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ltldiff/detail/join_names.hpp"
#include "ltldiff/detail/read_file.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/embedding.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "ltldiff/ltlf/transform.hpp"
#include "ltldiff/spec/detail/json_position.hpp"

namespace ltldiff::spec {

// The identifier a proposition's text is known by in formulas and traces: ASCII letters
// lowercased, digits kept, every other run of characters one '_', no '_' at either end, and
// a leading '_' if it would start with a digit. "agent 1 grasps barrier" → agent_1_grasps_barrier.
[[nodiscard]] inline std::string identifier_of(std::string_view text) {
  std::string id;
  bool gap = false;
  for (char c : text) {
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!alnum) {
      gap = !id.empty();
      continue;
    }
    if (gap) id += '_';
    gap = false;
    id += (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
  }
  if (!id.empty() && id[0] >= '0' && id[0] <= '9') id.insert(0, 1, '_');
  return id;
}

struct spec_options {
  // A declared proposition the formula never uses: an error if true, else a warning.
  bool unused_propositions_are_errors = false;
};

// A validated specification. Invariants: task non-empty; propositions non-empty, distinct,
// with distinct identifiers; the formula parses, uses only declared propositions (as atoms
// named by their identifiers, see atoms()) and has a temporal operator. Move-only (it owns the
// formula store).
class task_spec {
 public:
  // Parses and validates JSON text. Errors are spec_error naming the field and its line and
  // column in `json`. In ltl_formula a proposition may be written as p1..pn (1-based, the
  // paper's appendix), as its text in double quotes, or as its identifier (identifier_of).
  [[nodiscard]] static task_spec parse(std::string_view json, std::string_view source = "<spec>",
                                       spec_options options = {});
  // Reads and validates a file; errors name the file.
  [[nodiscard]] static task_spec read_file(const std::string& path, spec_options options = {}) {
    return parse(ltldiff::detail::read_file(path, "specification"), path, options);
  }

  [[nodiscard]] const std::string& task() const noexcept { return task_; }
  [[nodiscard]] const std::vector<std::string>& propositions() const noexcept { return props_; }
  // The identifier of each proposition, in declared order: the atoms of formula().
  [[nodiscard]] const std::vector<std::string>& atoms() const noexcept { return atoms_; }
  // The formula as written in the JSON.
  [[nodiscard]] const std::string& ltl_formula() const noexcept { return formula_text_; }
  // The formula with every proposition resolved to its identifier.
  [[nodiscard]] ltlf::formula formula() const noexcept { return formula_; }
  [[nodiscard]] ltlf::formula_store& store() noexcept { return store_; }
  [[nodiscard]] const ltlf::formula_store& store() const noexcept { return store_; }
  // Optional fields of ltldiff's own task files (0 / empty when absent).
  [[nodiscard]] int agents() const noexcept { return agents_; }
  [[nodiscard]] const std::string& description() const noexcept { return description_; }
  [[nodiscard]] const std::string& target_condition() const noexcept { return target_; }
  // Non-fatal findings: unused propositions (unless errors), unknown fields.
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept { return warnings_; }

  // The resolved formula in canonical form, over the identifiers.
  [[nodiscard]] std::string formula_string() const { return ltlf::to_string(store_, formula_); }
  // The paper's embedding z_φ over the declared propositions.
  template <class Scalar = float>
  [[nodiscard]] std::vector<Scalar> embedding(std::size_t dim = ltlf::paper_embedding_dim) {
    return ltlf::embed<Scalar>(store_, formula_, atoms_, dim);
  }

  // The specification as JSON (the paper's three fields, then the optional ones present).
  [[nodiscard]] std::string to_json(int indent = 2) const {
    nlohmann::ordered_json j;
    j["task"] = task_;
    if (agents_ > 0) j["agents"] = agents_;
    if (!description_.empty()) j["description"] = description_;
    if (!target_.empty()) j["target_condition"] = target_;
    j["propositions"] = props_;
    j["ltl_formula"] = formula_text_;
    return j.dump(indent);
  }

 private:
  task_spec() = default;

  std::string task_, formula_text_, description_, target_;
  std::vector<std::string> props_, atoms_, warnings_;
  int agents_ = 0;
  ltlf::formula_store store_;
  ltlf::formula formula_;
};

inline task_spec task_spec::parse(std::string_view text, std::string_view source,
                                  spec_options options) {
  const std::size_t object = detail::skip_space(text, 0);
  // Every error points at a field (or an element of it), or at the document.
  const auto fail = [&](const std::string& field, std::optional<std::size_t> offset,
                        const std::string& reason) -> spec_error {
    const auto pos = detail::position_of(text, offset.value_or(object));
    std::string m(source);
    m += ':' + std::to_string(pos.line) + ':' + std::to_string(pos.column) + ": ";
    if (!field.empty()) m += "field '" + field + "': ";
    m += reason;
    return spec_error::create(m, field, pos.line, pos.column);
  };
  const auto at = [&](std::string_view key, std::size_t element = detail::whole_value) {
    return detail::field_offset(text, object, key, element);
  };

  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    std::string why = e.what();
    if (const auto colon = why.find(": ", why.find("column")); colon != std::string::npos)
      why = why.substr(colon + 2);
    throw fail("", e.byte > 0 ? e.byte - 1 : 0, "malformed JSON: " + why);
  } catch (const nlohmann::json::exception& e) {
    // Not a syntax error: a number too large for any type ("number overflow parsing '1e999'").
    std::string why = e.what();
    why = why.substr(why.find(']') + 2);
    std::optional<std::size_t> where;
    if (const auto q = why.find('\''); q != std::string::npos)
      if (const auto p = text.find(why.substr(q + 1, why.rfind('\'') - q - 1));
          p != std::string_view::npos)
        where = p;
    throw fail("", where, "malformed JSON: " + why);
  }
  if (!j.is_object()) throw fail("", {}, "a specification must be a JSON object");

  task_spec s;
  const auto string_field = [&](const char* key, bool required) -> std::string {
    if (!j.contains(key)) {
      if (required) throw fail(key, {}, "missing (required)");
      return {};
    }
    if (!j[key].is_string()) throw fail(key, at(key), "must be a string");
    return j[key].get<std::string>();
  };
  s.task_ = string_field("task", true);
  if (s.task_.empty()) throw fail("task", at("task"), "must not be empty");
  s.description_ = string_field("description", false);
  s.target_ = string_field("target_condition", false);
  if (j.contains("agents")) {
    if (!j["agents"].is_number_integer() || j["agents"].get<long long>() < 1 ||
        j["agents"].get<long long>() > 1000)
      throw fail("agents", at("agents"), "must be a positive integer");
    s.agents_ = j["agents"].get<int>();
  }

  if (!j.contains("propositions")) throw fail("propositions", {}, "missing (required)");
  const auto& props = j["propositions"];
  if (!props.is_array() || props.empty())
    throw fail("propositions", at("propositions"), "must be a non-empty array of strings");
  std::unordered_map<std::string, std::size_t> by_text, by_id;  // → 0-based index
  for (std::size_t i = 0; i < props.size(); ++i) {
    const std::string n = std::to_string(i + 1);
    if (!props[i].is_string() || props[i].get<std::string>().empty())
      throw fail("propositions", at("propositions", i),
                 "proposition " + n + " must be a non-empty string");
    const std::string text_i = props[i].get<std::string>();
    if (auto [it, fresh] = by_text.emplace(text_i, i); !fresh)
      throw fail("propositions", at("propositions", i),
                 "duplicate proposition '" + text_i + "' (also proposition " +
                     std::to_string(it->second + 1) + ")");
    const std::string id = identifier_of(text_i);
    if (id.empty())
      throw fail("propositions", at("propositions", i),
                 "proposition " + n + " ('" + text_i + "') has no letter or digit to name it by");
    if (auto [it, fresh] = by_id.emplace(id, i); !fresh)
      throw fail("propositions", at("propositions", i),
                 "propositions " + std::to_string(it->second + 1) + " and " + n +
                     " have the same identifier '" + id + "'");
    s.props_.push_back(text_i);
    s.atoms_.push_back(id);
  }
  // A proposition whose identifier is "p<j>" for another j would make p<j> ambiguous.
  for (std::size_t i = 0; i < s.atoms_.size(); ++i) {
    const std::string& id = s.atoms_[i];
    if (id.size() < 2 || id.size() > 7 || id[0] != 'p' ||
        id.find_first_not_of("0123456789", 1) != std::string::npos)
      continue;
    const std::size_t j_index = std::stoul(id.substr(1));
    if (j_index >= 1 && j_index <= s.atoms_.size() && j_index != i + 1)
      throw fail("propositions", at("propositions", i),
                 "proposition " + std::to_string(i + 1) + "'s identifier '" + id +
                     "' is also the positional name of proposition " + std::to_string(j_index));
  }

  s.formula_text_ = string_field("ltl_formula", true);
  ltlf::formula_store raw;
  ltlf::formula parsed;
  try {
    parsed = ltlf::parse(raw, s.formula_text_);
  } catch (const parse_error& e) {
    throw fail("ltl_formula", at("ltl_formula"), e.what());
  }
  // Resolve every atom: p<i>, the exact text, or the identifier.
  std::vector<bool> used(s.props_.size());
  s.formula_ = ltlf::copy(raw, parsed, s.store_, [&](const std::string& name) {
    std::optional<std::size_t> index;
    if (auto it = by_text.find(name); it != by_text.end())
      index = it->second;
    else if (auto it2 = by_id.find(name); it2 != by_id.end())
      index = it2->second;
    else if (name.size() >= 2 && name[0] == 'p' &&
             name.find_first_not_of("0123456789", 1) == std::string::npos && name[1] != '0') {
      const std::size_t k = name.size() <= 6 ? std::stoul(name.substr(1)) : 0;
      if (k >= 1 && k <= s.props_.size()) index = k - 1;
    }
    if (!index)
      throw fail("ltl_formula", at("ltl_formula"),
                 "'" + name + "' is not a declared proposition (write p1..p" +
                     std::to_string(s.props_.size()) +
                     ", a proposition's text in double quotes, or its identifier: " +
                     ltldiff::detail::join_names(s.atoms_) + ")");
    used[*index] = true;
    return s.store_.atom(s.atoms_[*index]);
  });

  bool temporal = false;
  for (ltlf::formula g : ltlf::subformulas(s.formula_)) temporal |= ltlf::is_temporal(g.kind());
  if (!temporal)
    throw fail("ltl_formula", at("ltl_formula"),
               "has no temporal operator (a task needs at least one of X WX F G U R W)");
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (used[i]) continue;
    const std::string why = "proposition " + std::to_string(i + 1) + " ('" + s.props_[i] +
                            "') is declared but the formula never uses it";
    if (options.unused_propositions_are_errors)
      throw fail("propositions", at("propositions", i), why);
    s.warnings_.push_back(why);
  }
  for (const auto& [key, value] : j.items())
    if (key != "task" && key != "propositions" && key != "ltl_formula" && key != "agents" &&
        key != "description" && key != "target_condition")
      s.warnings_.push_back("unknown field '" + key + "' ignored");
  return s;
}

}  // namespace ltldiff::spec

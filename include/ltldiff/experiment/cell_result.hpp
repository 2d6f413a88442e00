// ltldiff/experiment/cell_result.hpp — what one cell of the experiment grid (a task, a method,
// a demonstration count) measured: the record, the 95 % Wilson interval of its success rate,
// the methods' names, and the record as JSON on disk with a reader that names the field it
// refuses.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ltldiff/arm/detail/dataset_json.hpp"
#include "ltldiff/detail/read_file.hpp"
#include "ltldiff/detail/write_file.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/experiment/detail/text.hpp"

namespace ltldiff::experiment {

// The grid's methods by key, in the order the tables list them: the paper's Table 1 (base,
// ltldog_r, ltldiff), its Table 2 ablations (gen, train), and two that are not the paper's: the
// shielded closed loop, and LTLDiff with g_φ not told the DFA state (the ablation of that input).
inline constexpr std::array<std::string_view, 7> method_keys{
    "base", "ltldog_r", "ltldiff", "gen", "train", "shielded", "no_dfa_state"};
inline constexpr std::array<std::string_view, 7> method_titles{
    "Base", "LTLDoG-R", "LTLDiff", "Gen", "Train", "Shielded", "No DFA state"};

// The position of `key` in method_keys, or method_keys.size() if it is none of them.
[[nodiscard]] constexpr std::size_t method_index(std::string_view key) noexcept {
  std::size_t k = 0;
  while (k < method_keys.size() && method_keys[k] != key) ++k;
  return k;
}
[[nodiscard]] constexpr bool is_method(std::string_view key) noexcept {
  return method_index(key) < method_keys.size();
}

namespace detail {

// "unknown method 'x' (methods: base, ltldog_r, ltldiff, gen, train, shielded, no_dfa_state)"
[[nodiscard]] inline std::string unknown_method(std::string_view key) {
  std::string m = "unknown method '" + std::string(key) + "' (methods: ";
  for (std::size_t k = 0; k < method_keys.size(); ++k)
    m.append(k ? ", " : "").append(method_keys[k]);
  return m + ")";
}

}  // namespace detail

// "Base", "LTLDoG-R", ...: the tables' name for a method key; ltldiff::error naming the key
// and listing the keys for any other.
[[nodiscard]] inline std::string_view method_title(std::string_view key) {
  const std::size_t k = method_index(key);
  if (k == method_keys.size())
    throw error::create("ltldiff::experiment::method_title: " + detail::unknown_method(key));
  return method_titles[k];
}

// The Wilson score interval of `successes` in `n` Bernoulli trials at normal quantile z (the
// default: 95 %, two-sided). Unlike p̂ ± z·se it stays inside [0, 1] and keeps a width > 0 at
// 0 and at n successes, where its lower bound is exactly 0 and its upper exactly 1. n = 0 gives
// {0, 1}: nothing is known. successes > n, or a z that is not finite and > 0, is an
// ltldiff::error.
[[nodiscard]] inline std::array<double, 2> wilson_interval(std::size_t successes, std::size_t n,
                                                           double z = 1.959963984540054) {
  if (successes > n)
    throw error::create("ltldiff::experiment::wilson_interval: " + std::to_string(successes) +
                        " successes in " + std::to_string(n) + " trials");
  if (!(std::isfinite(z) && z > 0))
    throw error::create("ltldiff::experiment::wilson_interval: z must be finite and > 0");
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double denominator = 1 + z2 / nn;
  const double centre = (p + z2 / (2 * nn)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  // At 0 and n successes the bound on that side is exactly 0 or 1; rounding could miss it.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == n ? 1.0 : std::min(1.0, centre + half)};
}

// The results of one formula variant in a cell (LTLDiff told that variant's z_φ).
struct variant_result {
  std::string variant;  // the task's variant name: "paper", ...
  std::size_t episodes = 0;
  std::size_t successes = 0;  // RoboFactory's check passed
  std::size_t satisfied = 0;  // the executed proposition trace satisfies that variant's formula

  bool operator==(const variant_result&) const = default;
};

// One cell of the grid. Invariant (check_cell): successes, satisfied and collision_episodes
// are at most episodes; success_rate and satisfied_rate are those counts over episodes (0 when
// there are none) and ci95 the Wilson interval of successes; method is one of method_keys.
// set_rates() fills the three from the counts.
struct cell_result {
  std::string task;   // "pick_meat"
  std::string title;  // "Pick Meat"
  std::size_t agents = 1;
  std::string method;  // a key of method_keys
  std::size_t demos = 0;
  std::size_t episodes = 0;
  std::size_t successes = 0;
  double success_rate = 0;
  std::array<double, 2> ci95{0.0, 1.0};
  std::size_t satisfied = 0;  // episodes whose proposition trace satisfies the task's formula
  double satisfied_rate = 0;
  std::size_t collision_episodes = 0;  // episodes with at least one collision
  double mean_steps = 0;               // world steps per episode, over all episodes
  std::size_t training_steps = 0;      // optimiser steps per network
  std::size_t networks_trained = 0;    // trained in this run, not read from the cache
  double wall_s = 0;                   // the whole cell, training included
  std::uint64_t seed = 0;
  std::string command;  // the command line that produced the cell
  std::string version;  // ltldiff's version
  std::vector<variant_result> variants;
  // Per proposition, the episodes in which it never held.
  std::vector<std::pair<std::string, std::size_t>> proposition_failures;
  // The evaluation episodes' seeds: evaluation_seeds_first + k for k < evaluation_seeds_count.
  std::uint64_t evaluation_seeds_first = 0;
  std::size_t evaluation_seeds_count = 0;

  bool operator==(const cell_result&) const = default;
};

// Sets success_rate, ci95 and satisfied_rate from the counts (successes > episodes is
// wilson_interval's ltldiff::error).
inline void set_rates(cell_result& r) {
  const double n = static_cast<double>(r.episodes);
  r.success_rate = r.episodes ? static_cast<double>(r.successes) / n : 0.0;
  r.satisfied_rate = r.episodes ? static_cast<double>(r.satisfied) / n : 0.0;
  r.ci95 = wilson_interval(r.successes, r.episodes);
}

namespace detail {

using fields = arm::detail::json_fields;

// How far a stored rate or bound may be from the one its counts give: text rounded to six
// decimals reads, a wrong count does not (1 / 10⁴ episodes is 10⁻⁴).
inline constexpr double rate_tolerance = 1e-6;

[[nodiscard]] inline std::string count_ratio(std::size_t a, std::size_t b) {
  return std::to_string(a) + " / " + std::to_string(b);
}

// The rules every cell keeps, written or read; `f` names it in errors, with the field.
inline void check_cell(const cell_result& r, const fields& f) {
  if (r.task.empty()) f.fail("task", "empty");
  if (r.title.empty()) f.fail("title", "empty");
  if (r.agents < 1) f.fail("agents", "must be ≥ 1");
  if (!is_method(r.method)) f.fail("method", unknown_method(r.method));
  const auto at_most_episodes = [&](std::string_view field, std::size_t count, std::size_t episodes,
                                    const std::string& where) {
    if (count > episodes)
      f.fail(
          where.empty() ? std::string(field) : fields::path(where, field),
          std::to_string(count) + " is more than the episodes (" + std::to_string(episodes) + ")");
  };
  at_most_episodes("successes", r.successes, r.episodes, "");
  at_most_episodes("satisfied", r.satisfied, r.episodes, "");
  at_most_episodes("collision_episodes", r.collision_episodes, r.episodes, "");
  const auto rate = [&](std::string_view field, double stored, std::size_t count) {
    const double exact = r.episodes ? double(count) / double(r.episodes) : 0.0;
    if (!(std::abs(stored - exact) <= rate_tolerance))
      f.fail(std::string(field), fixed(stored, 6) + " is not " + count_ratio(count, r.episodes) +
                                     " = " + fixed(exact, 6));
  };
  rate("success_rate", r.success_rate, r.successes);
  rate("satisfied_rate", r.satisfied_rate, r.satisfied);
  const std::array<double, 2> ci = wilson_interval(r.successes, r.episodes);
  if (!(std::abs(r.ci95[0] - ci[0]) <= rate_tolerance &&
        std::abs(r.ci95[1] - ci[1]) <= rate_tolerance))
    f.fail("ci95", "[" + fixed(r.ci95[0], 6) + ", " + fixed(r.ci95[1], 6) +
                       "] is not the 95 % Wilson interval of " +
                       count_ratio(r.successes, r.episodes) + ", [" + fixed(ci[0], 6) + ", " +
                       fixed(ci[1], 6) + "]");
  if (!(std::isfinite(r.mean_steps) && r.mean_steps >= 0))
    f.fail("mean_steps", "must be finite and ≥ 0");
  if (!(std::isfinite(r.wall_s) && r.wall_s >= 0)) f.fail("wall_s", "must be finite and ≥ 0");
  std::set<std::string> seen;
  for (std::size_t k = 0; k < r.variants.size(); ++k) {
    const variant_result& v = r.variants[k];
    const std::string at = fields::path("variants", k);
    if (v.variant.empty()) f.fail(fields::path(at, "variant"), "empty");
    if (!seen.insert(v.variant).second)
      f.fail(fields::path(at, "variant"), "'" + v.variant + "' appears twice");
    at_most_episodes("successes", v.successes, v.episodes, at);
    at_most_episodes("satisfied", v.satisfied, v.episodes, at);
  }
  seen.clear();
  for (std::size_t k = 0; k < r.proposition_failures.size(); ++k) {
    const auto& [name, count] = r.proposition_failures[k];
    const std::string at = fields::path("proposition_failures", k);
    if (name.empty()) f.fail(fields::path(at, "proposition"), "empty");
    if (!seen.insert(name).second)
      f.fail(fields::path(at, "proposition"), "'" + name + "' appears twice");
    at_most_episodes("episodes", count, r.episodes, at);
  }
}

// Json: nlohmann::ordered_json (the file's order) or nlohmann::json (sorted keys).
template <class Json>
[[nodiscard]] Json cell_json(const cell_result& r) {
  Json j;
  j["task"] = r.task;
  j["title"] = r.title;
  j["agents"] = r.agents;
  j["method"] = r.method;
  j["demos"] = r.demos;
  j["seed"] = r.seed;
  j["episodes"] = r.episodes;
  j["successes"] = r.successes;
  j["success_rate"] = r.success_rate;
  j["ci95"] = r.ci95;
  j["satisfied"] = r.satisfied;
  j["satisfied_rate"] = r.satisfied_rate;
  j["collision_episodes"] = r.collision_episodes;
  j["mean_steps"] = r.mean_steps;
  j["training_steps"] = r.training_steps;
  j["networks_trained"] = r.networks_trained;
  j["wall_s"] = r.wall_s;
  j["evaluation_seeds_first"] = r.evaluation_seeds_first;
  j["evaluation_seeds_count"] = r.evaluation_seeds_count;
  j["variants"] = Json::array();
  for (const variant_result& v : r.variants)
    j["variants"].push_back({{"variant", v.variant},
                             {"episodes", v.episodes},
                             {"successes", v.successes},
                             {"satisfied", v.satisfied}});
  j["proposition_failures"] = Json::array();
  for (const auto& [name, count] : r.proposition_failures)
    j["proposition_failures"].push_back({{"proposition", name}, {"episodes", count}});
  j["command"] = r.command;
  j["version"] = r.version;
  return j;
}

// The fields as cell_json writes them, each checked for its type by name; then check_cell.
// Fields not in the format are ignored.
[[nodiscard]] inline cell_result cell_from_json(const nlohmann::json& root, const fields& f) {
  using json = nlohmann::json;
  f.expect_object(root, "(the top)");
  const auto get = [&](const json& o, const std::string& parent, std::string_view key) {
    return std::pair<const json&, std::string>(f.member(o, parent, key), fields::path(parent, key));
  };
  const auto text = [&](const json& o, const std::string& parent, std::string_view key) {
    const auto [j, at] = get(o, parent, key);
    return f.text(j, at);
  };
  const auto count = [&](const json& o, const std::string& parent, std::string_view key) {
    const auto [j, at] = get(o, parent, key);
    return static_cast<std::size_t>(f.whole(j, at, std::numeric_limits<std::size_t>::max()));
  };
  const auto number = [&](std::string_view key) {
    const auto [j, at] = get(root, "", key);
    return f.number(j, at);
  };
  const auto each = [&](std::string_view key, auto&& visit) {
    const auto [j, at] = get(root, "", key);
    f.expect_array(j, at);
    for (std::size_t k = 0; k < j.size(); ++k) {
      const std::string element = fields::path(at, k);
      f.expect_object(j[k], element);
      visit(j[k], element);
    }
  };
  cell_result r;
  r.task = text(root, "", "task");
  r.title = text(root, "", "title");
  r.agents = count(root, "", "agents");
  r.method = text(root, "", "method");
  r.demos = count(root, "", "demos");
  {
    const auto [j, at] = get(root, "", "seed");
    r.seed = f.whole(j, at);
  }
  r.episodes = count(root, "", "episodes");
  r.successes = count(root, "", "successes");
  r.success_rate = number("success_rate");
  {
    const auto [j, at] = get(root, "", "ci95");
    f.expect_array(j, at);
    if (j.size() != 2) f.fail(at, "expected 2 numbers [low, high], found " + j.dump());
    for (std::size_t k = 0; k < 2; ++k) r.ci95[k] = f.number(j[k], fields::path(at, k));
  }
  r.satisfied = count(root, "", "satisfied");
  r.satisfied_rate = number("satisfied_rate");
  r.collision_episodes = count(root, "", "collision_episodes");
  r.mean_steps = number("mean_steps");
  r.training_steps = count(root, "", "training_steps");
  r.networks_trained = count(root, "", "networks_trained");
  r.wall_s = number("wall_s");
  {
    const auto [j, at] = get(root, "", "evaluation_seeds_first");
    r.evaluation_seeds_first = f.whole(j, at);
  }
  r.evaluation_seeds_count = count(root, "", "evaluation_seeds_count");
  each("variants", [&](const json& o, const std::string& at) {
    r.variants.push_back({text(o, at, "variant"), count(o, at, "episodes"),
                          count(o, at, "successes"), count(o, at, "satisfied")});
  });
  each("proposition_failures", [&](const json& o, const std::string& at) {
    r.proposition_failures.emplace_back(text(o, at, "proposition"), count(o, at, "episodes"));
  });
  r.command = text(root, "", "command");
  r.version = text(root, "", "version");
  check_cell(r, f);
  return r;
}

}  // namespace detail

// The cell as JSON, nlohmann's to_json customisation point (`nlohmann::ordered_json j = r;`
// keeps the members in the order the files have them).
inline void to_json(nlohmann::ordered_json& j, const cell_result& r) {
  j = detail::cell_json<nlohmann::ordered_json>(r);
}
inline void to_json(nlohmann::json& j, const cell_result& r) {
  j = detail::cell_json<nlohmann::json>(r);
}

// The cell in `j`, every field checked by name as read_cell checks a file ("cell JSON: demos:
// expected a whole number ..."): nlohmann's from_json customisation point (`j.get<cell_result>()`).
inline void from_json(const nlohmann::json& j, cell_result& r) {
  r = detail::cell_from_json(j, detail::fields("cell JSON"));
}
inline void from_json(const nlohmann::ordered_json& j, cell_result& r) {
  from_json(nlohmann::json(j), r);
}

// The cell in JSON text; `source` names it in errors ("cells/a.json: successes: 21 is more
// than the episodes (20)").
[[nodiscard]] inline cell_result parse_cell(std::string_view text, const std::string& source) {
  const detail::fields f(source);
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    f.fail("", std::string("not valid JSON: ") + e.what());
  }
  return detail::cell_from_json(root, f);
}

// The cell as the text of its file: 2-space indentation, ci95 on one line, a final newline.
// A cell that breaks check_cell is an ltldiff::error naming the field.
// `where` names the caller in that error.
[[nodiscard]] inline std::string cell_text(
    const cell_result& r, const std::string& where = "ltldiff::experiment::cell_text") {
  detail::check_cell(r, detail::fields(where));
  std::string out;
  arm::detail::append_json(out, detail::cell_json<nlohmann::ordered_json>(r));
  out += '\n';
  return out;
}

// Reads the cell file at `path`: ltldiff::error naming the file and the field it refuses
// ("cells/a.json: missing field 'demos'", "...: method: unknown method 'x' (methods: ...)").
[[nodiscard]] inline cell_result read_cell(const std::filesystem::path& path) {
  return parse_cell(ltldiff::detail::read_file(path, "cell result"), path.string());
}

// Writes the cell to `path` (a temporary beside it, then renamed); a cell the reader would
// refuse is not written.
inline void write_cell(const std::filesystem::path& path, const cell_result& r) {
  ltldiff::detail::write_file(
      path, cell_text(r, "ltldiff::experiment::write_cell: '" + path.string() + "'"),
      "cell result");
}

}  // namespace ltldiff::experiment

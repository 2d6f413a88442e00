// ltldiff/arm/detail/manifest_io.hpp — a dataset manifest to and from its JSON text, and the
// rules every manifest keeps, written or read, each refusal naming the field.
#pragma once

#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ltldiff/arm/dataset_manifest.hpp"
#include "ltldiff/arm/detail/dataset_json.hpp"
#include "ltldiff/ltlf/embedding.hpp"

namespace ltldiff::arm::detail {

using dataset_json = nlohmann::ordered_json;

[[nodiscard]] inline dataset_json dataset_units() {
  return dataset_json{{"length", "m"},
                      {"angle", "rad"},
                      {"time", "s"},
                      {"frame", "world"},
                      {"quaternion", "w x y z"}};
}

[[nodiscard]] inline std::string manifest_text(const dataset_manifest& m) {
  dataset_json j;
  j["format"] = std::string(dataset_format);
  j["task"] = m.task;
  j["agents"] = m.agents;
  j["generator"] = m.generator;
  j["seed"] = m.seed;
  j["dt"] = m.dt;
  j["formula"] = m.formula;
  j["paper_formula"] = m.paper_formula;
  j["propositions"] = m.propositions;
  j["objects"] = dataset_json::array();
  for (const dataset_object& o : m.objects)
    j["objects"].push_back({{"name", o.name},
                            {"size", o.size},
                            {"fixed", o.fixed},
                            {"holders_needed", o.holders_needed}});
  j["goals"] = dataset_json::array();
  for (const dataset_goal& g : m.goals)
    j["goals"].push_back({{"name", g.name}, {"x", g.x}, {"y", g.y}, {"radius", g.radius}});
  j["bases"] = dataset_json::array();
  for (const dataset_base& b : m.bases)
    j["bases"].push_back({{"x", b.x}, {"y", b.y}, {"yaw", b.yaw}});
  j["observation"] = m.observation;
  j["units"] = dataset_units();
  j["variants"] = dataset_json::array();
  for (const dataset_variant& v : m.variants)
    j["variants"].push_back({{"name", v.name}, {"formula", v.formula}});
  j["episodes"] = dataset_json::array();
  for (const demo_entry& e : m.episodes) {
    dataset_json phases = dataset_json::array();
    for (const demo_phase& p : e.phases) phases.push_back({{"name", p.name}, {"step", p.step}});
    j["episodes"].push_back({{"dir", e.dir},
                             {"steps", e.steps},
                             {"seed", e.seed},
                             {"variant", e.variant},
                             {"formula", e.formula},
                             {"embedding", e.embedding},
                             {"success", e.success},
                             {"satisfied", e.satisfied},
                             {"attempts", e.attempts},
                             {"phases", std::move(phases)}});
  }
  std::string out;
  append_json(out, j);
  out += '\n';
  return out;
}

// The rules every manifest keeps, written or read; `where` names it in errors, with the field.
inline void check_manifest(const dataset_manifest& m, const std::string& where) {
  const json_fields f(where);
  const auto finite = [](std::initializer_list<double> v) {
    for (const double x : v)
      if (!std::isfinite(x)) return false;
    return true;
  };
  const auto distinct = [&](const std::string& field, const std::string& name,
                            std::set<std::string>& seen) {
    if (name.empty()) f.fail(field, "a name is empty");
    if (!seen.insert(name).second) f.fail(field, "'" + name + "' appears twice");
  };
  if (m.task.empty()) f.fail("task", "empty");
  if (m.agents < 1 || m.agents > 8)
    f.fail("agents",
           "from 1 to 8 (holder.npy keeps one bit per agent), not " + std::to_string(m.agents));
  if (m.generator != "ltlf" && m.generator != "baseline")
    f.fail("generator", "'ltlf' or 'baseline', not '" + m.generator + "'");
  if (!(m.dt > 0 && std::isfinite(m.dt))) f.fail("dt", "must be finite and > 0");
  if (m.formula.empty()) f.fail("formula", "empty");
  if (m.paper_formula.empty()) f.fail("paper_formula", "empty");
  if (m.propositions.size() > 64) f.fail("propositions", "at most 64");
  std::set<std::string> seen;
  for (std::size_t k = 0; k < m.propositions.size(); ++k)
    distinct(json_fields::path("propositions", k), m.propositions[k], seen);
  seen.clear();
  for (std::size_t j = 0; j < m.objects.size(); ++j) {
    const dataset_object& o = m.objects[j];
    const std::string at = json_fields::path("objects", j);
    distinct(json_fields::path(at, "name"), o.name, seen);
    for (const double s : o.size)
      if (!(s > 0 && std::isfinite(s))) f.fail(json_fields::path(at, "size"), "sizes are > 0");
    if (o.holders_needed != 1 && o.holders_needed != 2)
      f.fail(json_fields::path(at, "holders_needed"), "1 or 2");
  }
  seen.clear();
  for (std::size_t g = 0; g < m.goals.size(); ++g) {
    const dataset_goal& goal = m.goals[g];
    const std::string at = json_fields::path("goals", g);
    distinct(json_fields::path(at, "name"), goal.name, seen);
    if (!finite({goal.x, goal.y}) || !(goal.radius > 0 && std::isfinite(goal.radius)))
      f.fail(at, "x and y finite, radius finite and > 0");
  }
  if (m.bases.size() != m.agents)
    f.fail("bases",
           std::to_string(m.bases.size()) + " bases for " + std::to_string(m.agents) + " agents");
  for (std::size_t i = 0; i < m.bases.size(); ++i)
    if (!finite({m.bases[i].x, m.bases[i].y, m.bases[i].yaw}))
      f.fail(json_fields::path("bases", i), "not finite");
  const std::size_t observation = 15 + 8 * m.objects.size() + 2 * m.goals.size();
  if (m.observation.size() != observation)
    f.fail("observation", std::to_string(m.observation.size()) + " names, expected " +
                              std::to_string(observation) + " (15, 8 per object, 2 per goal)");
  if (m.variants.empty() || m.variants.front().name != "paper")
    f.fail("variants", "the first is named 'paper'");
  std::set<std::string> variants;
  for (std::size_t v = 0; v < m.variants.size(); ++v) {
    const std::string at = json_fields::path("variants", v);
    distinct(json_fields::path(at, "name"), m.variants[v].name, variants);
    if (m.variants[v].formula.empty()) f.fail(json_fields::path(at, "formula"), "empty");
  }
  for (std::size_t k = 0; k < m.episodes.size(); ++k) {
    const demo_entry& e = m.episodes[k];
    const std::string at = json_fields::path("episodes", k);
    if (e.dir != episode_dir(k))
      f.fail(json_fields::path(at, "dir"), "'" + e.dir + "', expected '" + episode_dir(k) + "'");
    if (e.steps < 0) f.fail(json_fields::path(at, "steps"), "must be ≥ 0");
    if (!variants.count(e.variant))
      f.fail(json_fields::path(at, "variant"), "'" + e.variant + "' is not among the variants");
    if (e.formula.empty()) f.fail(json_fields::path(at, "formula"), "empty");
    if (e.embedding.size() != ltlf::paper_embedding_dim)
      f.fail(json_fields::path(at, "embedding"), std::to_string(e.embedding.size()) +
                                                     " numbers, expected " +
                                                     std::to_string(ltlf::paper_embedding_dim));
    for (const double x : e.embedding)
      if (!std::isfinite(x)) f.fail(json_fields::path(at, "embedding"), "not finite");
    if (e.attempts < 1) f.fail(json_fields::path(at, "attempts"), "must be ≥ 1");
    long previous = 0;
    for (std::size_t p = 0; p < e.phases.size(); ++p) {
      const std::string pat = json_fields::path(json_fields::path(at, "phases"), p);
      if (e.phases[p].name.empty()) f.fail(json_fields::path(pat, "name"), "empty");
      if (e.phases[p].step < previous || e.phases[p].step > e.steps)
        f.fail(json_fields::path(pat, "step"),
               std::to_string(e.phases[p].step) + " is not from " + std::to_string(previous) +
                   " (the previous phase's) to " + std::to_string(e.steps) + " (the steps)");
      previous = e.phases[p].step;
    }
  }
}

[[nodiscard]] inline dataset_manifest parse_manifest(std::string_view text,
                                                     const std::string& source) {
  using json = nlohmann::json;
  const json_fields f(source);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    f.fail("", std::string("not valid JSON: ") + e.what());
  }
  f.expect_object(root, "(the top)");
  const auto get = [&](const json& o, const std::string& parent,
                       std::string_view key) -> std::pair<const json&, std::string> {
    return {f.member(o, parent, key), json_fields::path(parent, key)};
  };
  const auto text_of = [&](const json& o, const std::string& parent, std::string_view key) {
    const auto [j, at] = get(o, parent, key);
    return f.text(j, at);
  };
  const auto number_of = [&](const json& o, const std::string& parent, std::string_view key) {
    const auto [j, at] = get(o, parent, key);
    return f.number(j, at);
  };
  // Each element of the array `key` of `o` as an object, with its path.
  const auto each = [&](const json& o, const std::string& parent, std::string_view key,
                        auto&& visit) {
    const auto [j, at] = get(o, parent, key);
    f.expect_array(j, at);
    for (std::size_t k = 0; k < j.size(); ++k) visit(j[k], json_fields::path(at, k));
  };
  const auto strings = [&](const json& o, const std::string& parent, std::string_view key) {
    std::vector<std::string> out;
    each(o, parent, key,
         [&](const json& x, const std::string& at) { out.push_back(f.text(x, at)); });
    return out;
  };

  const std::string format = text_of(root, "", "format");
  if (format != dataset_format)
    f.fail("format", "'" + format + "', expected '" + std::string(dataset_format) + "'");
  dataset_manifest m;
  m.task = text_of(root, "", "task");
  {
    const auto [j, at] = get(root, "", "agents");
    m.agents = std::size_t(f.whole(j, at, 64));
  }
  m.generator = text_of(root, "", "generator");
  {
    const auto [j, at] = get(root, "", "seed");
    m.seed = f.whole(j, at);
  }
  m.dt = number_of(root, "", "dt");
  m.formula = text_of(root, "", "formula");
  m.paper_formula = text_of(root, "", "paper_formula");
  m.propositions = strings(root, "", "propositions");
  each(root, "", "objects", [&](const json& o, const std::string& at) {
    f.expect_object(o, at);
    dataset_object d;
    d.name = text_of(o, at, "name");
    const auto [size, size_at] = get(o, at, "size");
    f.expect_array(size, size_at);
    if (size.size() != 3) f.fail(size_at, "expected 3 numbers (x, y, z)");
    for (std::size_t a = 0; a < 3; ++a)
      d.size[a] = f.number(size[a], json_fields::path(size_at, a));
    const auto [fixed, fixed_at] = get(o, at, "fixed");
    d.fixed = f.flag(fixed, fixed_at);
    const auto [holders, holders_at] = get(o, at, "holders_needed");
    d.holders_needed = int(f.whole(holders, holders_at, 2));
    m.objects.push_back(std::move(d));
  });
  each(root, "", "goals", [&](const json& o, const std::string& at) {
    f.expect_object(o, at);
    m.goals.push_back({text_of(o, at, "name"), number_of(o, at, "x"), number_of(o, at, "y"),
                       number_of(o, at, "radius")});
  });
  each(root, "", "bases", [&](const json& o, const std::string& at) {
    f.expect_object(o, at);
    m.bases.push_back({number_of(o, at, "x"), number_of(o, at, "y"), number_of(o, at, "yaw")});
  });
  m.observation = strings(root, "", "observation");
  {
    const auto [units, at] = get(root, "", "units");
    f.expect_object(units, at);
    const dataset_json expected = dataset_units();
    for (const auto& [key, value] : expected.items())
      if (text_of(units, at, key) != value.get<std::string>())
        f.fail(json_fields::path(at, key),
               "'" + text_of(units, at, key) + "', expected '" + value.get<std::string>() + "'");
  }
  each(root, "", "variants", [&](const json& o, const std::string& at) {
    f.expect_object(o, at);
    m.variants.push_back({text_of(o, at, "name"), text_of(o, at, "formula")});
  });
  each(root, "", "episodes", [&](const json& o, const std::string& at) {
    f.expect_object(o, at);
    demo_entry e;
    e.dir = text_of(o, at, "dir");
    const auto count_of = [&](std::string_view key) {
      const auto [j, field] = get(o, at, key);
      return f.count(j, field);
    };
    const auto flag_of = [&](std::string_view key) {
      const auto [j, field] = get(o, at, key);
      return f.flag(j, field);
    };
    e.steps = count_of("steps");
    {
      const auto [j, field] = get(o, at, "seed");
      e.seed = f.whole(j, field);
    }
    e.variant = text_of(o, at, "variant");
    e.formula = text_of(o, at, "formula");
    {
      const auto [j, field] = get(o, at, "embedding");
      f.expect_array(j, field);
      for (std::size_t k = 0; k < j.size(); ++k)
        e.embedding.push_back(f.number(j[k], json_fields::path(field, k)));
    }
    e.success = flag_of("success");
    e.satisfied = flag_of("satisfied");
    e.attempts = count_of("attempts");
    each(o, at, "phases", [&](const json& p, const std::string& pat) {
      f.expect_object(p, pat);
      const auto [step, step_at] = get(p, pat, "step");
      e.phases.push_back({text_of(p, pat, "name"), f.count(step, step_at)});
    });
    m.episodes.push_back(std::move(e));
  });
  check_manifest(m, source);
  return m;
}

}  // namespace ltldiff::arm::detail

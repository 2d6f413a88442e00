// ltldiff inspect: a demonstration dataset at a glance — the manifest's summary (task,
// generator, variants, steps, how many episodes succeeded and satisfied their formula) and one
// line per episode, after checking every field and every episode file's dtype and shape.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "../command.hpp"
#include "ltldiff/arm/dataset.hpp"
#include "nlohmann/json.hpp"

namespace ltldiff::cli {
namespace inspect_command_impl {
namespace {

namespace arm = ltldiff::arm;

struct summary {
  std::vector<std::size_t> per_variant;  // in the manifest's order of variants
  long steps = 0, attempts = 0;
  std::size_t kept = 0, satisfied = 0, success = 0;

  [[nodiscard]] double mean_attempts(std::size_t episodes) const {
    return episodes ? double(attempts) / double(episodes) : 0.0;
  }
};

summary summarise(const arm::dataset_manifest& m) {
  summary s;
  s.per_variant.assign(m.variants.size(), 0);
  for (const arm::demo_entry& e : m.episodes) {
    for (std::size_t v = 0; v < m.variants.size(); ++v)
      s.per_variant[v] += m.variants[v].name == e.variant;
    s.steps += e.steps;
    s.attempts += e.attempts;
    s.kept += e.success && e.satisfied;
    s.satisfied += e.satisfied;
    s.success += e.success;
  }
  return s;
}

std::string fixed2(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

std::string yes_no(bool b) {
  return b ? "yes" : "no";
}

void print_text(const std::string& dir, const arm::dataset_manifest& m, const summary& s) {
  const std::size_t n = m.episodes.size();
  std::string out = "dataset " + dir + ": task " + m.task + ", generator " + m.generator + ", " +
                    std::to_string(m.agents) + (m.agents == 1 ? " agent, " : " agents, ") +
                    std::to_string(n) + (n == 1 ? " episode" : " episodes") + " (seed " +
                    std::to_string(m.seed) + ", dt " + format_number(m.dt) + " s)\n";
  out += "formula: " + m.formula + "\n";
  out += "variants:";
  for (std::size_t v = 0; v < m.variants.size(); ++v)
    out += (v ? ", " : " ") + m.variants[v].name + " " + std::to_string(s.per_variant[v]);
  out += "\nsteps: " + std::to_string(s.steps) + " in all\n";
  out += "kept " + std::to_string(s.kept) + " (success and satisfied), satisfied " +
         std::to_string(s.satisfied) + ", success " + std::to_string(s.success) +
         "; mean attempts " + fixed2(s.mean_attempts(n)) + "\n";
  if (n) {
    std::vector<std::vector<std::string>> rows{
        {"dir", "seed", "variant", "steps", "success", "satisfied", "attempts"}};
    for (const arm::demo_entry& e : m.episodes)
      rows.push_back({e.dir, std::to_string(e.seed), e.variant, std::to_string(e.steps),
                      yes_no(e.success), yes_no(e.satisfied), std::to_string(e.attempts)});
    std::vector<std::size_t> width(rows.front().size(), 0);
    for (const auto& r : rows)
      for (std::size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
    out += '\n';
    for (const auto& r : rows) {
      for (std::size_t c = 0; c + 1 < r.size(); ++c) out += padded(r[c], width[c] + 2);
      out += r.back() + '\n';
    }
  }
  std::cout << out;
}

void print_json(const std::string& dir, const arm::dataset_manifest& m, const summary& s) {
  nlohmann::ordered_json variants = nlohmann::ordered_json::array();
  for (std::size_t v = 0; v < m.variants.size(); ++v)
    variants.push_back({{"name", m.variants[v].name},
                        {"formula", m.variants[v].formula},
                        {"episodes", s.per_variant[v]}});
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const arm::demo_entry& e : m.episodes)
    list.push_back({{"dir", e.dir},
                    {"seed", e.seed},
                    {"variant", e.variant},
                    {"steps", e.steps},
                    {"success", e.success},
                    {"satisfied", e.satisfied},
                    {"attempts", e.attempts}});
  const nlohmann::ordered_json j{{"dir", dir},
                                 {"task", m.task},
                                 {"generator", m.generator},
                                 {"agents", m.agents},
                                 {"seed", m.seed},
                                 {"dt", m.dt},
                                 {"formula", m.formula},
                                 {"episodes", m.episodes.size()},
                                 {"variants", std::move(variants)},
                                 {"steps", s.steps},
                                 {"kept", s.kept},
                                 {"satisfied", s.satisfied},
                                 {"success", s.success},
                                 {"mean_attempts", s.mean_attempts(m.episodes.size())},
                                 {"list", std::move(list)}};
  std::cout << j.dump() << '\n';
}

int run(args& a) {
  const bool json = a.flag("--json");
  const std::string dir = a.positionals(1, 1).front();
  const arm::dataset_manifest m = arm::read_manifest(dir);
  // Every episode's files are read, so a cut or mis-shaped array is reported here.
  for (std::size_t k = 0; k < m.episodes.size(); ++k) (void)arm::read_episode(dir, m, k);
  const summary s = summarise(m);
  if (json)
    print_json(dir, m, s);
  else
    print_text(dir, m, s);
  return 0;
}

}  // namespace
}  // namespace inspect_command_impl

extern const command inspect_command{
    "inspect", helper_summary("inspect"),
    "usage: ltldiff inspect DIR [--json]\n"
    "\n"
    "Reads DIR/manifest.json and every episode's arrays (docs/demonstrations.md, \"File\n"
    "format\"), checking each field and each file's dtype and shape, and prints the task, the\n"
    "generator, the agents, the episodes, the variants with their episode counts, the steps in\n"
    "all, how many episodes were kept (success and satisfied), satisfied their formula and\n"
    "succeeded, the mean attempts, then one line per episode: dir, seed, variant, steps,\n"
    "success, satisfied, attempts.\n"
    "  --json     one JSON object: dir, task, generator, agents, seed, dt, formula, episodes,\n"
    "             variants (name, formula, episodes), steps, kept, satisfied, success,\n"
    "             mean_attempts, list (per episode: dir, seed, variant, steps, success,\n"
    "             satisfied, attempts)\n"
    "Exit status: 0 read, 2 error (a missing or malformed manifest or array: the message names\n"
    "the file and the field).\n",
    inspect_command_impl::run};

}  // namespace ltldiff::cli

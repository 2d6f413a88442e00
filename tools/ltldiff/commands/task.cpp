// ltldiff task: the eleven RoboFactory tasks of the arm world — list them, show one, run its
// scripted solution (steps, success, the LTLf verdict of the proposition trace, collisions).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "../command.hpp"
#include "ltldiff/arm/svg.hpp"
#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/detail/write_file.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "nlohmann/json.hpp"

namespace ltldiff::cli {
namespace task_command_impl {
namespace {

namespace arm = ltldiff::arm;

// Metres and radians to the millimetre for people to read.
std::string fixed3(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", v == 0 ? 0.0 : v);
  return buffer;
}

int run_list() {
  std::vector<std::vector<std::string>> rows{{"name", "agents", "max steps", "title"}};
  for (const arm::task& t : arm::all_tasks())
    rows.push_back({t.name, std::to_string(t.agents), std::to_string(t.max_steps), t.title});
  std::vector<std::size_t> width(rows.front().size(), 0);
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
  std::string out;
  for (const auto& r : rows) {
    for (std::size_t c = 0; c + 1 < r.size(); ++c) out += padded(r[c], width[c] + 2);
    out += r.back() + '\n';
  }
  std::cout << out;
  return 0;
}

int run_show(const arm::task& t) {
  std::mt19937_64 engine(0);
  const arm::world w(t.make_scene(engine));
  ltlf::formula_store store;
  std::string out = t.title + " (" + t.name + "): " + std::to_string(t.agents) + " agent" +
                    (t.agents == 1 ? "" : "s") + ", at most " + std::to_string(t.max_steps) +
                    " steps of 0.05 s\n\nagents (base x, y, yaw):\n";
  for (std::size_t i = 0; i < w.arms(); ++i) {
    const arm::arm_base& b = w.scene_spec().arms[i];
    out += "  " + arm::world::agent_name(i) + "  " + fixed3(b.x) + ", " + fixed3(b.y) + ", " +
           fixed3(b.yaw) + " rad\n";
  }
  out += "objects (seed 0):\n";
  for (std::size_t j = 0; j < w.objects(); ++j) {
    const arm::object_spec& o = w.object_spec_of(j);
    const Eigen::Vector3d p = w.object(j).pose.translation;
    out += "  " + o.name + "  at " + fixed3(p.x()) + ", " + fixed3(p.y()) + ", " + fixed3(p.z()) +
           (o.fixed ? "  fixed" : "") + (o.holders_needed == 2 ? "  two-handed" : "") + "\n";
  }
  for (const arm::goal_disc& g : w.goals())
    out += "  goal " + g.name + "  at " + fixed3(g.centre.x()) + ", " + fixed3(g.centre.y()) +
           ", radius " + fixed3(g.radius) + "\n";
  out += "\npropositions:\n";
  for (const arm::proposition& p : t.propositions)
    out += "  " + p.name + "  " + p.text + ": " + p.definition + "\n";
  out += "\nformula (paper):  " + t.formula + "\n";
  out += "formula (read):   " + ltlf::to_string(store, arm::task_formula(store, t)) +
         "   (X read as WX)\n";
  out += "success:          " + t.success_text + "\n";
  if (!t.variants.empty()) out += "\nvariants (the demonstration generator's other formulas):\n";
  for (const arm::task_variant& v : t.variants)
    out += "  " + v.name + ": " + v.description + "\n    " + v.formula + "\n";
  if (!t.notes.empty()) out += "\nnotes: " + t.notes + "\n";
  std::cout << out;
  return 0;
}

int run_run(const arm::task& t, std::uint64_t seed, const std::optional<std::string>& svg,
            const std::optional<std::string>& csv, bool json) {
  const arm::episode e = arm::run_script(t, seed);
  if (csv) {
    std::string text;
    for (std::size_t k = 0; k < t.propositions.size(); ++k)
      text += (k ? "," : "") + t.propositions[k].name;
    text += '\n';
    const std::size_t states = e.trace.empty() ? 0 : e.trace.front().size();
    for (std::size_t s = 0; s < states; ++s) {
      for (std::size_t k = 0; k < e.trace.size(); ++k)
        text += std::string(k ? "," : "") + (e.trace[k][s] ? "1" : "0");
      text += '\n';
    }
    ltldiff::detail::write_file(*csv, text, "trace file");
  }
  if (svg) {
    // The final state with every TCP's path over the episode.
    std::mt19937_64 engine(seed);
    arm::world w(t.make_scene(engine));
    for (const std::vector<double>& a : e.actions) w.step(a);
    ltldiff::detail::write_file(*svg, arm::render_svg(w, e.tcp_paths), "SVG file");
  }
  if (json) {
    nlohmann::ordered_json j{{"task", t.name},
                             {"seed", seed},
                             {"steps", e.steps},
                             {"success", e.success},
                             {"satisfied", e.satisfied},
                             {"collisions", e.collision_steps},
                             {"collision_pairs", e.collisions},
                             {"planned", e.planned},
                             {"failure", e.failure}};
    std::cout << j.dump() << '\n';
  } else {
    std::cout << t.name << " seed " << seed << ": " << e.steps << " steps, "
              << (e.success ? "success" : "failure") << ", formula "
              << (e.satisfied ? "satisfied" : "violated") << " (X read as WX), "
              << e.collision_steps << " states with contacts\n";
    for (const std::string& c : e.collisions) std::cout << "  contact: " << c << '\n';
    if (!e.planned) std::cout << "  not planned: " << e.failure << '\n';
  }
  return e.success && e.satisfied ? 0 : 1;
}

int run(args& a) {
  const bool json = a.flag("--json");
  const auto seed_text = a.option("--seed");
  const auto svg = a.option("--svg");
  const auto csv = a.option("--csv");
  const std::vector<std::string> p = a.positionals(1, 2);
  const auto only_run = [&](const char* what) {
    if (json || seed_text || svg || csv)
      throw usage_error::create(std::string("--json, --seed, --svg and --csv are options of "
                                            "'task run', not 'task ") +
                                what + "'");
  };
  if (p[0] == "list") {
    if (p.size() != 1) throw usage_error::create("'task list' takes no task name");
    only_run("list");
    return run_list();
  }
  if (p[0] != "show" && p[0] != "run")
    throw usage_error::create("unknown sub-command '" + p[0] + "' (list, show or run)");
  if (p.size() != 2) throw usage_error::create("'task " + p[0] + "' needs a task name");
  const arm::task& t = arm::find_task(p[1]);
  if (p[0] == "show") {
    only_run("show");
    return run_show(t);
  }
  const std::uint64_t seed =
      seed_text ? parse_number<std::uint64_t>(*seed_text, "--seed") : std::uint64_t{0};
  return run_run(t, seed, svg, csv, json);
}

}  // namespace
}  // namespace task_command_impl

extern const command task_command{
    "task", helper_summary("task"),
    "usage: ltldiff task list\n"
    "       ltldiff task show NAME\n"
    "       ltldiff task run NAME [--seed S] [--svg out.svg] [--csv trace.csv] [--json]\n"
    "\n"
    "list  every task: name, agents, step cap, title.\n"
    "show  a task's agents, objects (the scene of seed 0), propositions with their physical\n"
    "      definitions, the paper's formula and the reading used (X as WX), the success check,\n"
    "      the formula variants of the demonstration generator.\n"
    "run   the scripted solution (RoboFactory's primitives: move, close, open) on the scene of\n"
    "      seed S (default 0): prints the steps, success, the formula's verdict on the recorded\n"
    "      proposition trace, and the contacts.\n"
    "  --svg F    a top and side view of the final state with every TCP's path\n"
    "  --csv F    the proposition trace: one column per proposition, one row per state (the\n"
    "             start, then after every step), 1 true, 0 false\n"
    "  --json     one JSON object: task, seed, steps, success, satisfied, collisions (states\n"
    "             with contacts), collision_pairs, planned, failure\n"
    "Exit status: 0 success with the formula satisfied, 1 otherwise, 2 error (unknown task, bad\n"
    "seed, unwritable file).\n",
    task_command_impl::run};

}  // namespace ltldiff::cli

// ltldiff experiment: the paper's experiments in the arm world (docs/results.md) — one cell, the
// grid of cells (printed as command lines for a cluster, or run here), the tables from a folder
// of cells, and --quick, the main demo.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <random>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "../command.hpp"
#include "ltldiff/arm/svg.hpp"
#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/detail/write_file.hpp"
#include "ltldiff/experiment/cell.hpp"
#include "ltldiff/experiment/chart.hpp"
#include "ltldiff/experiment/tables.hpp"

#ifndef LTLDIFF_VERSION
#error "LTLDIFF_VERSION comes from the project version in CMakeLists.txt"
#endif

namespace ltldiff::cli {

// The library headers' fingerprint (generated: tools/CMakeLists.txt), the cache's key.
extern const char* const source_fingerprint;
namespace experiment_command_impl {
namespace {

namespace ex = ltldiff::experiment;

// The options every sub-command may read, declared before the positionals.
struct experiment_options {
  std::optional<std::string> task, tasks, demos, method, methods, seed, episodes, cache, out, steps,
      guide_steps, jobs;
  bool print_commands = false, quiet = false, quick = false;

  explicit experiment_options(args& a);
  // usage_error for an option given that `sub` does not read.
  void only(std::string_view sub, std::initializer_list<std::string_view> allowed) const;
};

// Every option once. A selection picks cells, a setting changes what a cell computes (the grid
// hands it to each cell); both are recorded in a cell's command line. A place says where files
// go or how many processes run, and is not recorded.
enum class option_role { selection, setting, place };
struct value_option {
  std::string_view name;
  std::optional<std::string> experiment_options::*field;
  option_role role;
};
constexpr value_option value_options[] = {
    {"--task", &experiment_options::task, option_role::selection},
    {"--tasks", &experiment_options::tasks, option_role::selection},
    {"--demos", &experiment_options::demos, option_role::selection},
    {"--method", &experiment_options::method, option_role::selection},
    {"--methods", &experiment_options::methods, option_role::selection},
    {"--seed", &experiment_options::seed, option_role::setting},
    {"--episodes", &experiment_options::episodes, option_role::setting},
    {"--steps", &experiment_options::steps, option_role::setting},
    {"--guide-steps", &experiment_options::guide_steps, option_role::setting},
    {"--cache", &experiment_options::cache, option_role::place},
    {"--out", &experiment_options::out, option_role::place},
    {"--jobs", &experiment_options::jobs, option_role::place}};
constexpr std::pair<std::string_view, bool experiment_options::*> flag_options[] = {
    {"--print-commands", &experiment_options::print_commands},
    {"--quiet", &experiment_options::quiet},
    {"--quick", &experiment_options::quick}};

experiment_options::experiment_options(args& a) {
  for (const value_option& v : value_options) this->*v.field = a.option(v.name);
  for (const auto& [name, field] : flag_options) this->*field = a.flag(name);
}

void experiment_options::only(std::string_view sub,
                              std::initializer_list<std::string_view> allowed) const {
  const auto check = [&](std::string_view name, bool given) {
    if (given && std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      throw usage_error::create(std::string(name) + " is not an option of 'experiment " +
                                std::string(sub) + "'");
  };
  for (const value_option& v : value_options) check(v.name, bool(this->*v.field));
  for (const auto& [name, field] : flag_options)
    if (name != "--quick") check(name, this->*field);
}

// " --name value" for each given option of the roles asked for, in the table's order.
std::string options_text(const experiment_options& o, std::initializer_list<option_role> roles) {
  std::string text;
  for (const value_option& v : value_options)
    if (std::find(roles.begin(), roles.end(), v.role) != roles.end() && o.*v.field)
      text.append(" ").append(v.name).append(" ").append(*(o.*v.field));
  return text;
}

std::string fixed(double v, const char* format) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

// The request of a cell from the options (training settings shared by cell and grid).
ex::cell_request request(const experiment_options& o) {
  ex::cell_request q;
  q.code = source_fingerprint;
  if (o.seed) q.seed = parse_number<std::uint64_t>(*o.seed, "--seed", 0, 999'999);
  if (o.episodes) q.episodes = parse_number<std::size_t>(*o.episodes, "--episodes", 1, 100'000);
  if (o.cache) q.cache = *o.cache;
  if (o.steps) q.policy.train.steps = parse_number<std::size_t>(*o.steps, "--steps", 1, 10'000'000);
  if (o.guide_steps)
    q.guide.train.steps = parse_number<std::size_t>(*o.guide_steps, "--guide-steps", 1, 10'000'000);
  q.jobs = o.jobs ? parse_number<unsigned>(*o.jobs, "--jobs", 1, 1024)
                  : std::max(1u, std::thread::hardware_concurrency());
  return q;
}

void check_method(const std::string& m) {
  if (!ex::is_method(m)) throw usage_error::create(ex::detail::unknown_method(m));
}

int run_cell(const experiment_options& o, const std::string& command_line) {
  o.only("cell", {"--task", "--demos", "--method", "--seed", "--episodes", "--cache", "--out",
                  "--steps", "--guide-steps", "--jobs", "--quiet"});
  if (!o.task) throw usage_error::create("--task NAME is required (ltldiff task list)");
  if (!o.method) {
    std::string message = "--method M is required (";
    for (std::size_t k = 0; k < ex::method_keys.size(); ++k)
      message.append(k ? ", " : "").append(ex::method_keys[k]);
    throw usage_error::create(message.append(")"));
  }
  if (!o.demos) throw usage_error::create("--demos N is required");
  if (!o.out) throw usage_error::create("--out FILE.json is required");
  check_method(*o.method);
  ex::cell_request q = request(o);
  q.task = arm::find_task(*o.task).name;
  q.method = *o.method;
  q.demos = parse_number<std::size_t>(*o.demos, "--demos", 1, 100'000);
  (void)ex::parts_of(q.method);  // a method not built yet is refused before any work
  ex::cell_result r = ex::run_cell(q, o.quiet ? nullptr : &std::cerr, command_line);
  r.version = LTLDIFF_VERSION;
  ex::write_cell(*o.out, r);
  std::cout << r.task << " " << r.method << " " << r.demos << " demos: success " << r.successes
            << "/" << r.episodes << " [" << fixed(r.ci95[0], "%.2f") << ", "
            << fixed(r.ci95[1], "%.2f") << "], satisfied " << r.satisfied << ", collisions "
            << r.collision_episodes << ", " << fixed(r.wall_s, "%.1f") << " s -> " << *o.out
            << '\n';
  return 0;
}

// The grid's cells as command lines, in an order where cells sharing networks follow each other.
// By default Base and LTLDiff come first: they share nothing, so two cells running side by side
// build different networks, and LTLDoG-R (Base's policies), Gen and Train (the datasets) follow
// them and find what they share in the cache.
std::vector<std::string> grid_commands(const experiment_options& o, const std::string& self) {
  std::vector<std::string> tasks, methods, demos;
  if (o.tasks)
    tasks = split_list(*o.tasks);
  else
    for (const ex::paper_task& p : ex::paper_tasks) tasks.emplace_back(p.task);
  for (const std::string& t : tasks) (void)arm::find_task(t);
  methods = o.methods ? split_list(*o.methods)
                      : std::vector<std::string>{"base", "ltldiff", "ltldog_r", "gen", "train"};
  for (const std::string& m : methods) check_method(m);
  demos = split_list(o.demos ? *o.demos : "50,100,150");
  for (const std::string& d : demos) (void)parse_number<std::size_t>(d, "--demos", 1, 100'000);
  if (!o.out) throw usage_error::create("--out DIR is required (the cells' JSON files go there)");
  const std::string cache = o.cache ? *o.cache : (std::filesystem::path(*o.out) / "cache").string();
  std::vector<std::string> lines;
  for (const std::string& t : tasks)
    for (const std::string& d : demos)
      for (const std::string& m : methods) {
        std::string line = self + " experiment cell --task " + t + " --demos " + d + " --method " +
                           m + " --cache " + cache + " --quiet --jobs 1" +
                           options_text(o, {option_role::setting});
        line += " --out " +
                (std::filesystem::path(*o.out) / (t + "-" + m + "-" + d + ".json")).string();
        lines.push_back(std::move(line));
      }
  return lines;
}

// Printed command lines name `ltldiff` (installed on every machine of a cluster); cells run here
// use this very executable, wherever it was built.
int run_grid(const experiment_options& o) {
  o.only("grid", {"--tasks", "--demos", "--methods", "--seed", "--episodes", "--cache", "--out",
                  "--steps", "--guide-steps", "--jobs", "--print-commands"});
  if (o.print_commands) {
    for (const std::string& l : grid_commands(o, "ltldiff")) std::cout << l << '\n';
    return 0;
  }
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::vector<std::string> lines =
      grid_commands(o, ec ? "ltldiff" : "'" + self.string() + "'");
  const unsigned jobs = o.jobs ? parse_number<unsigned>(*o.jobs, "--jobs", 1, 1024) : 1;
  std::filesystem::create_directories(*o.out);
  // Local runs: `jobs` cells at a time, each its own process (a training uses one core).
  std::size_t next = 0, failed = 0, done = 0;
  std::vector<std::pair<pid_t, std::string>> running;
  while (next < lines.size() || !running.empty()) {
    while (running.size() < jobs && next < lines.size()) {
      const std::string& l = lines[next++];
      const pid_t pid = fork();
      if (pid == 0) {
        execl("/bin/sh", "sh", "-c", l.c_str(), static_cast<char*>(nullptr));
        _exit(127);
      }
      if (pid < 0) throw ltldiff::error::create("experiment grid: cannot start a cell");
      running.emplace_back(pid, l);
    }
    int status = 0;
    const pid_t pid = wait(&status);
    const auto it =
        std::find_if(running.begin(), running.end(), [&](const auto& r) { return r.first == pid; });
    if (it == running.end()) continue;
    ++done;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      ++failed;
      std::cerr << "experiment grid: failed: " << it->second << '\n';
    }
    std::cerr << "experiment grid: " << done << "/" << lines.size() << " cells done\n";
    running.erase(it);
  }
  std::cout << lines.size() - failed << " of " << lines.size() << " cells written to " << *o.out
            << '\n';
  return failed == 0 ? 0 : 2;
}

int run_collect(const experiment_options& o, const std::vector<std::string>& p) {
  o.only("collect", {"--out"});
  if (p.size() != 2) throw usage_error::create("'experiment collect' takes one folder");
  const std::vector<ex::cell_result> cells = ex::collect(p[1]);
  std::string text = "## Table 1\n\n" + ex::table1_markdown(cells) + "\n## Table 2\n\n" +
                     ex::table2_markdown(cells) + "\n## Cells\n\n" + ex::cells_markdown(cells);
  if (o.out) {
    ltldiff::detail::write_file(*o.out, text, "tables file");
    const std::filesystem::path base = std::filesystem::path(*o.out).replace_extension();
    // The grid's five methods, and the two beyond the paper where a cell has them.
    std::vector<std::string> methods{"base", "ltldog_r", "ltldiff", "gen", "train"};
    for (const char* extra : {"shielded", "no_dfa_state"})
      if (std::any_of(cells.begin(), cells.end(),
                      [&](const ex::cell_result& c) { return c.method == extra; }))
        methods.emplace_back(extra);
    for (std::size_t agents = 1; agents <= 4; ++agents)
      ltldiff::detail::write_file(base.string() + "-" + std::to_string(agents) + "-agent.svg",
                                  ex::bar_chart_svg(cells, agents, {50, 100, 150}, methods),
                                  "SVG file");
  } else {
    std::cout << text;
  }
  return 0;
}

// The main demo: Lift Barrier (or --task), 50 demonstrations per generator, Base / LTLDoG-R /
// LTLDiff and LTLDiff through the shield, 20 episodes each; a small table and one episode per
// method as SVG.
int run_quick(const experiment_options& o, const std::string& command_line) {
  o.only("--quick", {"--task", "--out", "--cache", "--jobs"});
  ex::cell_request q = request(o);
  const arm::task& t = arm::find_task(o.task ? *o.task : "lift_barrier");
  q.task = t.name;
  q.demos = 50;
  q.episodes = 20;
  q.variants = false;
  const std::filesystem::path out = o.out ? *o.out : "ltldiff-quick";
  if (!o.cache) q.cache = out / "cache";
  std::filesystem::create_directories(out);
  std::cerr << "ltldiff experiment --quick: " << t.title
            << ", 50 demonstrations per generator, 20 evaluation episodes per method\n";
  std::vector<ex::cell_result> cells;
  for (const char* m : {"base", "ltldog_r", "ltldiff", "shielded"}) {
    q.method = m;
    std::vector<policy::episode_result> episodes;
    ex::cell_result r = ex::run_cell(q, &std::cerr, command_line, &episodes);
    r.version = LTLDIFF_VERSION;
    ex::write_cell(out / (std::string(m) + ".json"), r);
    // One episode drawn: the first evaluation seed, the final state with every TCP's path.
    const policy::episode_result& e = episodes.front();
    std::mt19937_64 engine(ex::evaluation_seed_base);
    arm::world w(t.make_scene(engine));
    for (const std::vector<double>& a : e.episode.actions) w.step(a);
    ltldiff::detail::write_file(out / (std::string(m) + ".svg"),
                                arm::render_svg(w, e.episode.tcp_paths), "SVG file");
    cells.push_back(std::move(r));
  }
  std::cout << "\n"
            << t.title << ", 50 demonstrations, 20 episodes (seeds " << ex::evaluation_seed_base
            << " ...)\n\n| method | success | 95% CI | satisfied | collisions | mean steps | s |\n"
               "|---|---|---|---|---|---|---|\n";
  for (const ex::cell_result& r : cells)
    std::cout << "| " << ex::method_title(r.method) << " | " << r.successes << "/" << r.episodes
              << " | " << fixed(100 * r.ci95[0], "%.0f") << "–" << fixed(100 * r.ci95[1], "%.0f")
              << "% | " << r.satisfied << "/" << r.episodes << " | " << r.collision_episodes
              << " | " << fixed(r.mean_steps, "%.0f") << " | " << fixed(r.wall_s, "%.1f") << " |\n";
  std::cout << "\ncells and one episode per method (SVG) in " << out.string() << "/\n";
  return 0;
}

int run(args& a) {
  const experiment_options o(a);
  const std::vector<std::string> p = a.positionals(0, 2);
  std::string command_line = "ltldiff experiment";
  // The command as given (for the cell's record), rebuilt from what was read.
  for (const std::string& s : p) command_line += " " + s;
  command_line += options_text(o, {option_role::selection, option_role::setting});
  if (o.quick) {
    if (!p.empty()) throw usage_error::create("--quick takes no sub-command");
    return run_quick(o, command_line + " --quick");
  }
  if (p.empty()) throw usage_error::create("a sub-command is required (cell, grid or collect)");
  if (p[0] == "cell" && p.size() == 1) return run_cell(o, command_line);
  if (p[0] == "grid" && p.size() == 1) return run_grid(o);
  if (p[0] == "collect") return run_collect(o, p);
  throw usage_error::create("unknown sub-command '" + p[0] + "' (cell, grid or collect)");
}

}  // namespace
}  // namespace experiment_command_impl

extern const command experiment_command{
    "experiment", helper_summary("experiment"),
    "usage: ltldiff experiment --quick [--task T] [--out DIR]\n"
    "       ltldiff experiment cell --task T --demos N --method M --out FILE.json [--seed S]\n"
    "                               [--episodes E] [--cache DIR] [--steps K] [--guide-steps K]\n"
    "                               [--jobs J] [--quiet]\n"
    "       ltldiff experiment grid --out DIR [--tasks T,...] [--demos 50,100,150]\n"
    "                               [--methods M,...] [--seed S] [--episodes E] [--cache DIR]\n"
    "                               [--steps K] [--guide-steps K] (--print-commands | --jobs J)\n"
    "       ltldiff experiment collect DIR [--out TABLES.md]\n"
    "\n"
    "Methods (docs/results.md): base (unconditioned policies, RoboFactory's demonstrations),\n"
    "ltldog_r (the same + g_phi guidance), ltldiff (z_phi-conditioned policies, LTLf-guided\n"
    "demonstrations, g_phi), gen (unconditioned, LTLf-guided demonstrations), train\n"
    "(conditioned + g_phi, RoboFactory's demonstrations); beyond the paper: shielded (ltldiff\n"
    "through the shield, 16 candidates), no_dfa_state (ltldiff, g_phi not told the DFA state).\n"
    "  --quick           Lift Barrier (or --task T), 50 demonstrations, Base / LTLDoG-R /\n"
    "                    LTLDiff / Shielded, 20 episodes each: a table, each cell's JSON and\n"
    "                    one episode per method as SVG in DIR (default ltldiff-quick)\n"
    "  cell              one cell: datasets and networks from the cache (built if missing), the\n"
    "                    evaluation episodes (seeds 10^8 + k), every figure as JSON\n"
    "  grid              every cell of tasks x demos x methods: --print-commands prints one\n"
    "                    command line per cell (for GNU parallel or a job array), --jobs J runs\n"
    "                    them here, J at a time\n"
    "  collect DIR       Tables 1 and 2 and the per-cell table from DIR's cells (markdown); with\n"
    "                    --out, also one SVG bar chart per agent count beside it\n"
    "  --cache DIR       datasets and networks (default ltldiff-cache; grid: OUT/cache)\n"
    "  --steps K         optimiser steps per policy network (default 4000)\n"
    "  --guide-steps K   optimiser steps of g_phi (default 3000)\n"
    "Exit status: 0 done, 2 error (bad argument, unknown task or method, a failed cell).\n",
    experiment_command_impl::run};

}  // namespace ltldiff::cli

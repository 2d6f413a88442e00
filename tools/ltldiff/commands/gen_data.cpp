// ltldiff gen-data: a demonstration dataset of one task from the LTLf-guided generator or the
// RoboFactory baseline (docs/demonstrations.md), written atomically as DIR/manifest.json and one
// folder of .npy arrays per episode.
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "../command.hpp"
#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/arm/write_dataset.hpp"

namespace ltldiff::cli {
namespace gen_data_command_impl {
namespace {

namespace arm = ltldiff::arm;

std::string fixed(double v, const char* format) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}
std::string fixed1(double v) {
  return fixed(v, "%.1f");
}
std::string fixed2(double v) {
  return fixed(v, "%.2f");
}

int run(args& a) {
  const bool force = a.flag("--force");
  const bool quiet = a.flag("--quiet");
  const bool plain = a.flag("--no-modulation");
  const auto task_name = a.option("--task");
  const auto demos_text = a.option("--demos");
  const auto seed_text = a.option("--seed");
  const auto generator_text = a.option("--generator");
  const auto out = a.option("--out");
  const auto jobs_text = a.option("--jobs");
  a.positionals(0, 0);
  if (!task_name) throw usage_error::create("--task NAME is required (ltldiff task list)");
  if (!demos_text) throw usage_error::create("--demos N is required");
  if (!out) throw usage_error::create("--out DIR is required");
  const arm::task& t = arm::find_task(*task_name);
  arm::generation_request q;
  q.demos = parse_number<std::size_t>(*demos_text, "--demos");
  if (q.demos == 0) throw usage_error::create("--demos must be at least 1");
  q.seed = seed_text ? parse_number<std::uint64_t>(*seed_text, "--seed") : 0;
  if (generator_text && *generator_text != "ltlf" && *generator_text != "baseline")
    throw usage_error::create("--generator is ltlf or baseline, not '" + *generator_text + "'");
  q.kind = generator_text && *generator_text == "baseline" ? arm::generator::baseline
                                                           : arm::generator::ltlf;
  q.jobs = jobs_text ? parse_number<unsigned>(*jobs_text, "--jobs")
                     : std::max(1u, std::thread::hardware_concurrency());
  if (q.jobs == 0) throw usage_error::create("--jobs must be at least 1");
  q.options.modulate = !plain;

  const auto progress = [&](const arm::generation_progress& p) {
    if (quiet) return;
    std::cerr << "\rgen-data " << t.name << " (" << arm::to_string(q.kind) << "): kept " << p.kept
              << "/" << q.demos << ", " << p.attempts << " attempts, "
              << fixed1(p.seconds > 0 ? double(p.kept) / p.seconds : 0.0) << " demos/s"
              << std::flush;
  };
  const arm::dataset_summary s = arm::write_dataset(t, q, *out, force, progress);
  if (!quiet) std::cerr << '\n';
  const arm::generation_progress& p = s.progress;
  std::cout << "wrote " << *out << ": " << p.kept << " " << t.name << " demonstrations ("
            << arm::to_string(q.kind) << "), " << p.attempts << " attempts over " << p.scenes
            << " scenes, " << fixed2(p.seconds) << " s (" << fixed1(double(p.kept) / p.seconds)
            << " demos/s)\n  mean duration " << fixed2(s.mean_duration)
            << " s, mean peak joint speed " << fixed2(s.mean_peak_speed) << " rad/s\n  satisfied:";
  for (std::size_t k = 0; k < s.satisfying.size(); ++k)
    std::cout << (k ? ", " : " ") << s.satisfying[k].first << " " << s.satisfying[k].second << "/"
              << p.kept;
  std::cout << '\n';
  return 0;
}

}  // namespace
}  // namespace gen_data_command_impl

extern const command gen_data_command{
    "gen-data", helper_summary("gen-data"),
    "usage: ltldiff gen-data --task NAME --demos N --out DIR [--seed S] [--generator "
    "ltlf|baseline]\n"
    "                        [--jobs J] [--force] [--no-modulation] [--quiet]\n"
    "\n"
    "Generates N kept demonstrations of the task on the scenes of seeds 10^9 + 10^6·S + i\n"
    "(i = 0, 1, ...; S defaults to 0) and writes DIR/manifest.json with one folder of .npy arrays\n"
    "per episode (docs/demonstrations.md, \"File format\").\n"
    "  --generator ltlf      (default) phases from the formula's DFA, an online monitor, motion\n"
    "                        parameters modulated by z_phi; demo i uses the task's formula\n"
    "                        i mod (1 + variants) — the paper's and its variants (task show)\n"
    "  --generator baseline  RoboFactory's fixed schedule, every primitive a barrier; a demo is\n"
    "                        kept when the success check passes (the formula is not consulted)\n"
    "  --jobs J              threads (default: the machine's cores); the dataset does not depend\n"
    "                        on J\n"
    "  --force               replace an existing DIR (it is refused otherwise)\n"
    "  --no-modulation       LTLf generator with nominal motion parameters (for comparisons)\n"
    "  --quiet               no progress line on standard error\n"
    "Exit status: 0 written, 2 error (unknown task, DIR exists, too few demos from the scenes\n"
    "tried, a formula no order of the task's segments satisfies).\n",
    gen_data_command_impl::run};

}  // namespace ltldiff::cli

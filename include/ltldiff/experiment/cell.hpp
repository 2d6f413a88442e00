// ltldiff/experiment/cell.hpp — one cell of the paper's experiments (docs/results.md): a task, a
// demonstration count, a method and a seed. It generates (or reuses) its datasets, trains (or
// reuses) its networks, runs its evaluation episodes as one batch and returns every figure.
// Datasets and networks are cached under one folder by what determines them, so cells that share
// them (Base and LTLDoG-R share their policies) build them once.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "ltldiff/arm/demo.hpp"
#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/arm/write_dataset.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/experiment/cell_result.hpp"
#include "ltldiff/policy/chunk_policy.hpp"
#include "ltldiff/policy/guidance.hpp"
#include "ltldiff/policy/rollout.hpp"
#include "ltldiff/policy/training.hpp"

namespace ltldiff::experiment {

// What each method uses (docs/results.md, "Methods"): the generator of its demonstrations,
// whether its policies read z_φ, whether g_φ guides them.
struct method_parts {
  arm::generator demos = arm::generator::baseline;
  bool conditioned = false;
  bool guided = false;
  bool shielded = false;  // the shield picks among candidate chunks (rollout_options)
  bool dfa_state = true;  // g_φ is told the DFA state after the history (if the request says so)
};

[[nodiscard]] inline method_parts parts_of(std::string_view method) {
  if (method == "base") return {arm::generator::baseline, false, false};
  if (method == "ltldog_r") return {arm::generator::baseline, false, true};
  if (method == "ltldiff") return {arm::generator::ltlf, true, true};
  if (method == "gen") return {arm::generator::ltlf, false, false};
  if (method == "train") return {arm::generator::baseline, true, true};
  // Beyond the paper: LTLDiff's networks, executed through the shield.
  if (method == "shielded") return {arm::generator::ltlf, true, true, true};
  // The ablation of g_φ's DFA-state input: LTLDiff's policies, g_φ trained without it.
  if (method == "no_dfa_state") return {arm::generator::ltlf, true, true, false, false};
  throw error::create(detail::unknown_method(method));
}

// Evaluation episodes use the scenes of seeds 10^8 + k: disjoint from every demonstration seed
// (≥ 10^9, arm::demo_seed) and from the development seeds 0 … 999 settings were chosen on.
inline constexpr std::uint64_t evaluation_seed_base = 100'000'000;

struct cell_request {
  std::string task;
  std::string method;
  std::size_t demos = 50;
  std::uint64_t seed = 0;  // demonstrations (arm::demo_seed) and network initialisation
  std::size_t episodes = 100;
  std::filesystem::path cache = "ltldiff-cache";
  // What else decides a cache entry's bytes: the library's code. The ltldiff tool passes the
  // fingerprint of its headers; a program of your own should pass something that changes with
  // the library (its version, a commit), or empty its cache after changing it.
  std::string code = "unversioned";
  unsigned jobs = 1;  // threads generating demonstrations and training the agents' policies
                      // (the results do not depend on it)
  policy::policy_training policy;
  policy::guide_training guide;
  policy::rollout_options rollout;
  bool variants = true;  // conditioned methods: also every formula variant, told by its z_φ
  std::size_t shield_candidates = 16;  // the shielded method's K candidates per decision
};

namespace detail {

// Writes a network file under a name no other process uses, then renames it into place: cells
// run at the same time may build the same cache entry (they write the same bytes).
inline void publish(const std::filesystem::path& file, const nn::safetensors& st) {
  std::filesystem::create_directories(file.parent_path());
  std::filesystem::path unique = file;
  unique += "." + std::to_string(std::random_device{}()) + ".part";
  nn::write_safetensors(unique, st);
  std::error_code ec;
  std::filesystem::rename(unique, file, ec);
  if (ec) {
    std::filesystem::remove(unique, ec);
    throw error::create("cannot write '" + file.string() + "': " + ec.message());
  }
}

// FNV-1a of the settings that determine a network, for its cache file's name.
[[nodiscard]] inline std::string fingerprint(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

[[nodiscard]] inline std::string policy_settings(const policy::policy_training& p) {
  std::ostringstream s;
  s << "h" << p.chunk.horizon << "o" << p.chunk.observation_steps << "e" << p.chunk.execute << "r"
    << p.chunk.relative_joints << "T" << p.schedule_steps << "t" << p.time_size << "s"
    << p.train.steps << "b" << p.train.batch << "lr" << p.train.learning_rate << "wd"
    << p.train.weight_decay << "c" << p.train.clip_norm << "ema" << p.train.ema_decay << "f"
    << p.observation_floor << "," << p.action_floor;
  for (const std::size_t w : p.hidden) s << "w" << w;
  return s.str();
}

[[nodiscard]] inline std::string guide_settings(const policy::guide_training& g) {
  std::ostringstream s;
  s << "tau" << g.guidance.temperature << "bot" << g.guidance.bottom << "dfa"
    << int(g.guidance.dfa_state) << "d" << g.draws << "t" << g.time_size << "s" << g.train.steps
    << "b" << g.train.batch << "lr" << g.train.learning_rate << "ema" << g.train.ema_decay << "n"
    << g.loss.norm << "bce" << g.loss.bce;
  for (const std::size_t w : g.hidden) s << "w" << w;
  return s.str();
}

// The instruction set the code was compiled for: the products (nn/detail/gemm.hpp, Eigen's) and
// the compiler's multiply-add contractions give other bits on another one.
[[nodiscard]] constexpr const char* instruction_set() noexcept {
#if defined(__AVX512F__)
  return "avx512";
#elif defined(__AVX2__) && defined(__FMA__)
  return "avx2";
#elif defined(__AVX__)
  return "avx";
#elif defined(__x86_64__) || defined(_M_X64)
  return "x86-64";
#else
  return "generic";
#endif
}

}  // namespace detail

// The cache folder of a request: q.cache / "<code>-<instruction set>", so entries made by other
// code, or by a build for another instruction set, are never reused.
// A code that is not one folder name (empty, a path, "." or "..") is an error.
[[nodiscard]] inline std::filesystem::path cache_root(const cell_request& q) {
  if (q.code.empty() || q.code == "." || q.code == ".." ||
      q.code.find_first_of("/\\") != std::string::npos)
    throw error::create(
        std::string("cell: the code '").append(q.code).append("' is not a folder name"));
  return q.cache / std::string(q.code).append("-").append(detail::instruction_set());
}

// The settings g_φ is trained with for a method.
[[nodiscard]] inline policy::guide_training guide_settings_of(const cell_request& q,
                                                              const method_parts& m) {
  policy::guide_training g = q.guide;
  g.guidance.dfa_state = g.guidance.dfa_state && m.dfa_state;
  return g;
}

// The cache's paths for a request's parts (docs/results.md, "Cache").
struct cell_paths {
  std::filesystem::path dataset, policies, guide;

  cell_paths(const cell_request& q, const method_parts& m) {
    const std::string data = q.task + "-" + std::string(arm::to_string(m.demos)) + "-" +
                             std::to_string(q.demos) + "-s" + std::to_string(q.seed);
    const std::filesystem::path root = cache_root(q);
    dataset = root / "datasets" / data;
    const std::string pol = data + (m.conditioned ? "-conditioned-" : "-unconditioned-") +
                            detail::fingerprint(detail::policy_settings(q.policy));
    policies = root / "networks" / (pol + ".safetensors");
    guide = root / "networks" /
            (pol + "-guide-" +
             detail::fingerprint(detail::guide_settings(guide_settings_of(q, m))) + ".safetensors");
  }
};

// Runs the cell. `log`, if given, gets progress lines. `command` is recorded in the result.
// `episodes`, if given, gets the evaluation episodes of the paper's formula (in seed order).
[[nodiscard]] inline cell_result run_cell(const cell_request& q, std::ostream* log = nullptr,
                                          const std::string& command = "",
                                          std::vector<policy::episode_result>* episodes = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  const arm::task& t = arm::find_task(q.task);
  const method_parts m = parts_of(q.method);
  if (q.demos == 0) throw error::create("a cell needs at least one demonstration");
  if (q.episodes == 0) throw error::create("a cell needs at least one evaluation episode");
  const cell_paths paths(q, m);
  const auto say = [&](const std::string& line) {
    if (log != nullptr)
      *log << q.task << " " << q.method << " " << q.demos << ": " << line << '\n' << std::flush;
  };
  cell_result r;
  r.task = t.name;
  r.title = t.title;
  r.agents = t.agents;
  r.method = q.method;
  r.demos = q.demos;
  r.seed = q.seed;
  r.command = command;
  r.training_steps = q.policy.train.steps;

  // The dataset: reused when a complete one is in the cache (another cell may have written it).
  if (!std::filesystem::exists(paths.dataset / "manifest.json")) {
    say("generating " + std::to_string(q.demos) + " " + std::string(arm::to_string(m.demos)) +
        " demonstrations");
    arm::generation_request g;
    g.kind = m.demos;
    g.demos = q.demos;
    g.seed = q.seed;
    g.jobs = q.jobs;
    try {
      (void)arm::write_dataset(t, g, paths.dataset, false, [](const auto&) {});
    } catch (const error&) {
      if (!std::filesystem::exists(paths.dataset / "manifest.json")) throw;
    }
  }
  // The networks, trained once per cache entry (written atomically: a cell running at the same
  // time writes the same bytes).
  policy::policy_set policies;
  if (std::filesystem::exists(paths.policies)) {
    policies = policy::load_policy_set(paths.policies);
  } else {
    say("training the policies");
    policy::policy_training o = q.policy;
    o.conditioned = m.conditioned;
    policies = policy::train_policies(paths.dataset, o, q.seed, log, q.jobs);
    detail::publish(paths.policies, policy::to_safetensors(policies));
    r.networks_trained += t.agents;
  }
  std::optional<policy::chunk_guide> guide;
  if (m.guided) {
    if (std::filesystem::exists(paths.guide)) {
      guide = policy::guide_from_safetensors(nn::read_safetensors(paths.guide));
    } else {
      say("training g_phi");
      guide = policy::train_guide(t, policies, paths.dataset, guide_settings_of(q, m), q.seed, log);
      detail::publish(paths.guide, policy::to_safetensors(*guide));
      ++r.networks_trained;
    }
  }

  // The evaluation: the paper's formula, then (conditioned methods) each variant told.
  const policy::task_formulas fs(t);
  std::vector<std::uint64_t> seeds;
  for (std::size_t k = 0; k < q.episodes; ++k) seeds.push_back(evaluation_seed_base + k);
  r.evaluation_seeds_first = evaluation_seed_base;
  r.evaluation_seeds_count = q.episodes;
  const auto evaluate = [&](std::size_t formula) {
    const std::vector<std::size_t> which{formula};
    say("evaluating " + std::to_string(q.episodes) + " episodes (" + fs.formulas[formula].variant +
        ")");
    policy::rollout_options o = q.rollout;
    o.shield_candidates = m.shielded ? q.shield_candidates : 0;
    return policy::run_episodes(t, policies, guide ? &*guide : nullptr, fs, which, seeds, o,
                                [](auto...) {});
  };
  std::vector<policy::episode_result> paper = evaluate(0);
  r.episodes = paper.size();
  std::vector<std::size_t> never(t.propositions.size(), 0);
  double steps = 0;
  for (const policy::episode_result& e : paper) {
    r.successes += e.success;
    r.satisfied += e.satisfied;
    r.collision_episodes += e.collision_steps > 0;
    steps += double(e.steps);
    for (std::size_t k = 0; k < never.size(); ++k) {
      bool held = false;
      for (const bool v : e.episode.trace[k]) held = held || v;
      never[k] += !held;
    }
  }
  r.mean_steps = steps / double(r.episodes);
  for (std::size_t k = 0; k < never.size(); ++k)
    r.proposition_failures.emplace_back(t.propositions[k].name, never[k]);
  r.variants.push_back({"paper", r.episodes, r.successes, r.satisfied});
  if (m.conditioned && q.variants)
    for (std::size_t f = 1; f < fs.formulas.size(); ++f) {
      variant_result v{fs.formulas[f].variant, q.episodes, 0, 0};
      for (const policy::episode_result& e : evaluate(f)) {
        v.successes += e.success;
        v.satisfied += e.satisfied;
      }
      r.variants.push_back(v);
    }
  if (r.variants.size() == 1) r.variants.clear();
  set_rates(r);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  say("success " + std::to_string(r.successes) + "/" + std::to_string(r.episodes) + ", satisfied " +
      std::to_string(r.satisfied) + ", " + std::to_string(r.wall_s) + " s");
  if (episodes != nullptr) *episodes = std::move(paper);
  return r;
}

}  // namespace ltldiff::experiment

// Small demonstration datasets for tests, standing in for the generator: each episode is a run of
// the task's scripted solution (run_script) replayed through a demo_recorder. The world is
// deterministic, so the replay is the run, state for state.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "ltldiff/arm/dataset.hpp"
#include "ltldiff/arm/task.hpp"
#include "ltldiff/ltlf/embedding.hpp"
#include "ltldiff/ltlf/print.hpp"

namespace ltldiff::arm::test {

struct recorded_run {
  episode run;
  demo_arrays arrays;
};

// The scripted run of `seed`, and its arrays recorded from a replay of its actions on the scene
// of that seed (made as the first use of the seed's engine, as run_script makes it).
inline recorded_run record_script(const task& t, std::uint64_t seed) {
  episode e = run_script(t, seed);
  std::mt19937_64 engine(seed);
  world w(t.make_scene(engine));
  demo_recorder rec(t);
  rec.record(w);
  for (const std::vector<double>& a : e.actions) {
    w.step(a);
    rec.record(w, a);
  }
  return {std::move(e), rec.take()};
}

// Phases as a baseline generator might name them: one at the start, then one at every state whose
// propositions differ from the previous state's, named by the propositions then holding.
inline std::vector<demo_phase> letter_phases(const task& t, const demo_arrays& a) {
  std::vector<demo_phase> phases{{"start", 0}};
  const std::size_t p = a.propositions;
  for (std::size_t s = 1; s <= a.steps; ++s) {
    bool changed = false;
    std::string name;
    for (std::size_t k = 0; k < p; ++k) {
      changed = changed || a.props[s * p + k] != a.props[(s - 1) * p + k];
      if (a.props[s * p + k]) name += (name.empty() ? "" : "&") + t.propositions[k].name;
    }
    if (changed) phases.push_back({name.empty() ? "none" : name, long(s)});
  }
  return phases;
}

// A dataset of task `t` in `dir`: one episode per seed, alternating the variants "paper" and
// "paper-again" (the same formula), attempts 1, 2, 3, ...
inline dataset_manifest write_sample_dataset(const std::filesystem::path& dir, const task& t,
                                             const std::vector<std::uint64_t>& seeds,
                                             bool force = false) {
  std::mt19937_64 engine(seeds.empty() ? 0 : seeds.front());
  const world start(t.make_scene(engine));
  dataset_manifest m = describe_dataset(t, start, "baseline", 17);
  m.variants.push_back({"paper-again", m.formula});
  ltlf::formula_store store;
  const std::vector<float> z = ltlf::embed(store, task_formula(store, t), t.proposition_names());
  dataset_writer writer(dir, force);
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    recorded_run r = record_script(t, seeds[k]);
    demo_entry e;
    e.steps = r.run.steps;
    e.seed = seeds[k];
    e.variant = m.variants[k % 2].name;
    e.formula = m.variants[k % 2].formula;
    e.embedding.assign(z.begin(), z.end());
    e.success = r.run.success;
    e.satisfied = r.run.satisfied;
    e.attempts = long(k) + 1;
    e.phases = letter_phases(t, r.arrays);
    writer.add(std::move(e), r.arrays);
  }
  writer.commit(m);
  return read_manifest(dir);
}

}  // namespace ltldiff::arm::test

// ltldiff/arm/write_dataset.hpp — a task's demonstration dataset generated and written to a
// folder in one call (what `ltldiff gen-data` and the experiment cells run): generate_demos
// into a dataset_writer, committed only when every demonstration is kept, with what the kept
// demonstrations look like.
#pragma once

#include <cstddef>
#include <filesystem>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "ltldiff/arm/dataset.hpp"
#include "ltldiff/arm/demo.hpp"
#include "ltldiff/ltlf/evaluate.hpp"

namespace ltldiff::arm {

struct dataset_summary {
  generation_progress progress;
  double mean_duration = 0;    // s
  double mean_peak_speed = 0;  // rad/s, the fastest joint of each demonstration
  // Per formula of the task (the paper's, then each variant, whatever the generator used): how
  // many kept demonstrations satisfy it.
  std::vector<std::pair<std::string, std::size_t>> satisfying;
};

// Generates q.demos demonstrations of `t` and writes them to `dir` atomically (the folder
// appears complete or not at all). An existing `dir` is refused unless `force` (and then only if
// it is a dataset; see dataset_writer). progress(const generation_progress&) as generate_demos.
template <class Progress>
dataset_summary write_dataset(const task& t, const generation_request& q,
                              const std::filesystem::path& dir, bool force, Progress&& progress) {
  (void)demo_seed(q.seed, q.demos);   // the seed range, checked before any work
  dataset_writer writer(dir, force);  // refuses an existing folder before any work
  std::mt19937_64 scene_engine(demo_seed(q.seed, 0));
  const world start(t.make_scene(scene_engine));
  dataset_manifest m =
      describe_dataset(t, start, to_string(q.kind), q.seed, dataset_variants(t, q.kind));
  std::vector<compiled_formula> all;
  for (const task_variant& v : t.formulas()) all.emplace_back(t, v);
  dataset_summary s;
  std::vector<std::size_t> satisfying(all.size(), 0);
  const auto keep = [&](demo&& d, const compiled_formula& f) {
    const demo_arrays arrays = std::move(d.arrays);
    const ltlf::trace props = detail::props_trace(t, arrays);
    for (std::size_t k = 0; k < all.size(); ++k)
      satisfying[k] += ltlf::holds(all[k].store, all[k].phi, props);
    s.mean_duration += double(arrays.steps) * m.dt;
    s.mean_peak_speed += peak_joint_speed(arrays, m.dt);
    writer.add(entry_of(std::move(d), f), arrays);
  };
  s.progress = generate_demos(t, q, keep, progress);
  writer.commit(std::move(m));
  const double n = double(s.progress.kept);
  s.mean_duration /= n;
  s.mean_peak_speed /= n;
  for (std::size_t k = 0; k < all.size(); ++k)
    s.satisfying.emplace_back(all[k].variant, satisfying[k]);
  return s;
}

}  // namespace ltldiff::arm

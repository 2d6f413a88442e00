// ltldiff/arm/dataset_manifest.hpp — what a demonstration dataset's manifest.json holds
// (docs/demonstrations.md, "File format"): the task-level fields, one entry per episode, and
// describe_dataset, which fills the task-level fields from a task and a world of its scene.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/shape.hpp"
#include "ltldiff/arm/task.hpp"
#include "ltldiff/arm/world.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/print.hpp"

namespace ltldiff::arm {

inline constexpr std::string_view dataset_format = "ltldiff-demos/1";

struct demo_phase {
  std::string name;
  long step = 0;  // the step at which it began (its first state row)

  bool operator==(const demo_phase&) const = default;
};

// An episode's manifest entry.
struct demo_entry {
  std::string dir;  // "episode_000003": set by dataset_writer::add
  long steps = 0;
  std::uint64_t seed = 0;  // the scene is task.make_scene(std::mt19937_64(seed))
  std::string variant = "paper";
  std::string formula;            // the formula the episode was generated for (ltldiff syntax)
  std::vector<double> embedding;  // its z_φ, ltlf::paper_embedding_dim numbers
  bool success = false;           // the task's check on the final state
  bool satisfied = false;         // `formula` on the episode's proposition trace
  long attempts = 1;              // tries the generator made for it
  std::vector<demo_phase> phases;

  bool operator==(const demo_entry&) const = default;
};

struct dataset_object {
  std::string name;
  std::array<double, 3> size{};  // m: the proxies' axis-aligned extent in the object's frame
  bool fixed = false;
  int holders_needed = 1;

  bool operator==(const dataset_object&) const = default;
};
struct dataset_goal {
  std::string name;
  double x = 0, y = 0, radius = 0;

  bool operator==(const dataset_goal&) const = default;
};
struct dataset_base {
  double x = 0, y = 0, yaw = 0;

  bool operator==(const dataset_base&) const = default;
};
struct dataset_variant {
  std::string name;
  std::string formula;

  bool operator==(const dataset_variant&) const = default;
};

struct dataset_manifest {
  std::string task;
  std::size_t agents = 0;
  std::string generator;  // "ltlf" or "baseline"
  std::uint64_t seed = 0;
  double dt = 0.05;
  std::string formula;        // the paper's formula as enforced (X read as WX), ltldiff syntax
  std::string paper_formula;  // as the paper writes it
  std::vector<std::string> propositions;  // p1..pn
  std::vector<dataset_object> objects;
  std::vector<dataset_goal> goals;
  std::vector<dataset_base> bases;
  std::vector<std::string> observation;   // world::observation_names()
  std::vector<dataset_variant> variants;  // "paper" first
  std::vector<demo_entry> episodes;

  bool operator==(const dataset_manifest&) const = default;
};

// "episode_000003": the folder of the episode at `index`.
[[nodiscard]] inline std::string episode_dir(std::size_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "episode_%06zu", index);
  return buffer;
}

// The task-level fields of a dataset of task `t` (no episodes), from the world of a scene of
// the task: its objects, goals and bases. `variants` empty means {"paper", the enforced formula}.
[[nodiscard]] inline dataset_manifest describe_dataset(const task& t, const world& start,
                                                       std::string generator, std::uint64_t seed,
                                                       std::vector<dataset_variant> variants = {}) {
  dataset_manifest m;
  m.task = t.name;
  m.agents = start.arms();
  m.generator = std::move(generator);
  m.seed = seed;
  m.dt = start.options().dt;
  ltlf::formula_store store;
  m.formula = ltlf::to_string(store, task_formula(store, t));
  m.paper_formula = t.formula;
  m.propositions = t.proposition_names();
  for (std::size_t j = 0; j < start.objects(); ++j) {
    const object_spec& o = start.object_spec_of(j);
    dataset_object d{o.name, {}, o.fixed, o.holders_needed};
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d u = Eigen::Vector3d::Unit(axis);
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const shape& s : o.shapes) {
        const double c = s.pose.translation[axis], h = half_extent(s, s.pose, u);
        lo = std::min(lo, c - h), hi = std::max(hi, c + h);
      }
      d.size[std::size_t(axis)] = hi - lo;
    }
    m.objects.push_back(std::move(d));
  }
  for (const goal_disc& g : start.goals())
    m.goals.push_back({g.name, g.centre.x(), g.centre.y(), g.radius});
  for (const arm_base& b : start.scene_spec().arms) m.bases.push_back({b.x, b.y, b.yaw});
  m.observation = start.observation_names();
  m.variants =
      variants.empty() ? std::vector<dataset_variant>{{"paper", m.formula}} : std::move(variants);
  return m;
}

}  // namespace ltldiff::arm

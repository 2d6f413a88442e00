// ltldiff render: one state of a recorded demonstration as an SVG picture — the task's scene of
// the episode's seed with the arms and objects where the episode's arrays have them, every
// agent's TCP path, and a mark where each phase began.
#include <cstddef>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "../command.hpp"
#include "ltldiff/arm/dataset.hpp"
#include "ltldiff/arm/svg.hpp"
#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/detail/write_file.hpp"

namespace ltldiff::cli {
namespace render_command_impl {
namespace {

namespace arm = ltldiff::arm;
namespace fs = std::filesystem;

Eigen::Vector3d row_point(const std::vector<double>& tcp, std::size_t agents, std::size_t state,
                          std::size_t agent) {
  const double* p = &tcp[(state * agents + agent) * 7];
  return {p[0], p[1], p[2]};
}

// The scene rebuilt from the task and the seed must be the one the manifest describes.
void check_scene(const arm::world& w, const arm::dataset_manifest& m, const fs::path& dir,
                 const arm::demo_entry& e) {
  std::string theirs, ours;
  for (std::size_t j = 0; j < w.objects(); ++j) ours += (j ? ", " : "") + w.object_spec_of(j).name;
  for (std::size_t j = 0; j < m.objects.size(); ++j) theirs += (j ? ", " : "") + m.objects[j].name;
  if (w.arms() != m.agents || ours != theirs)
    throw error::create((dir / "manifest.json").string() + ": " + e.dir + ": the scene of task " +
                        m.task + ", seed " + std::to_string(e.seed) + " has " +
                        std::to_string(w.arms()) + " arm(s) and objects [" + ours +
                        "]; the manifest has " + std::to_string(m.agents) + " and [" + theirs +
                        "]");
}

int run(args& a) {
  const auto episode = a.option("--episode");
  const auto svg = a.option("--svg");
  const auto step_text = a.option("--step");
  (void)a.positionals(0, 0);
  if (!episode) throw usage_error::create("missing --episode DIR/episode_NNNNNN");
  if (!svg) throw usage_error::create("missing --svg FILE");
  fs::path folder = *episode;
  if (!folder.has_filename()) folder = folder.parent_path();  // "DIR/episode_000003/"
  const fs::path dir = folder.has_parent_path() ? folder.parent_path() : fs::path(".");
  const arm::dataset_manifest m = arm::read_manifest(dir);
  const std::size_t index = arm::episode_index(m, folder.filename().string(), dir);
  const arm::demo_entry& e = m.episodes[index];
  const arm::demo_arrays d = arm::read_episode(dir, m, index);
  const long step = step_text ? parse_number<long>(*step_text, "--step", 0, e.steps) : e.steps;
  const auto row = std::size_t(step);

  // The generator makes the scene as the first use of the seed's engine.
  const arm::task& t = arm::find_task(m.task);
  std::mt19937_64 engine(e.seed);
  arm::world_options options;
  options.dt = m.dt;
  arm::world w(t.make_scene(engine), options);
  check_scene(w, m, dir, e);
  for (std::size_t i = 0; i < d.agents; ++i)
    w.place_arm(i, Eigen::Map<const arm::joint_vector>(&d.qpos[(row * d.agents + i) * 8]));
  // Objects after the arms: place_arm settles free objects, place_object keeps them as recorded.
  for (std::size_t j = 0; j < d.objects; ++j) {
    if (w.object_spec_of(j).fixed) continue;
    const double* p = &d.object_poses[(row * d.objects + j) * 7];
    arm::frame<> pose;
    pose.translation = {p[0], p[1], p[2]};
    pose.rotation = arm::from_wxyz(p[3], p[4], p[5], p[6]);
    w.place_object(j, pose);
  }

  std::vector<std::vector<Eigen::Vector3d>> paths(d.agents);
  for (std::size_t i = 0; i < d.agents; ++i)
    for (std::size_t s = 0; s <= d.steps; ++s) paths[i].push_back(row_point(d.tcp, d.agents, s, i));
  // One mark per agent and phase, at the TCP where the phase began.
  std::vector<arm::svg_mark> marks;
  for (std::size_t k = 0; k < e.phases.size(); ++k)
    for (std::size_t i = 0; i < d.agents; ++i)
      marks.push_back({row_point(d.tcp, d.agents, std::size_t(e.phases[k].step), i),
                       std::to_string(k + 1) + " " + e.phases[k].name, i});
  ltldiff::detail::write_file(*svg, arm::render_svg(w, paths, {}, marks), "SVG file");
  std::cerr << "wrote " << *svg << ": " << m.task << " " << e.dir << " (seed " << e.seed
            << "), step " << step << " of " << e.steps << '\n';
  return 0;
}

}  // namespace
}  // namespace render_command_impl

extern const command render_command{
    "render", helper_summary("render"),
    "usage: ltldiff render --episode DIR/episode_NNNNNN --svg out.svg [--step T]\n"
    "\n"
    "Rebuilds the episode's scene from its task and seed (DIR/manifest.json), puts the arms and\n"
    "the free objects where the episode's arrays have them after T steps (default: the final\n"
    "state), and draws the top and side views with every agent's TCP path over the episode and\n"
    "a mark where each phase began (numbered and named; an agent's marks on the same spot of a\n"
    "view share one). The grippers are drawn open.\n"
    "  --step T   the state to draw, from 0 (the start) to the episode's steps\n"
    "Exit status: 0 written, 2 error (a missing episode or manifest, a bad step, an unwritable\n"
    "file).\n",
    render_command_impl::run};

}  // namespace ltldiff::cli

// The kinematic arm world: one step of a 4-arm scene, its collision query through FCL's
// dynamic AABB tree against every pair tested directly (the same FCL narrow phase, no broad
// phase), and each task's whole scripted episode (planning, steps, propositions, collisions).
// Prints brute/tree for the query and steps per second per task.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include <fcl/narrowphase/collision.h>

#include "ltldiff/arm/demo.hpp"
#include "ltldiff/arm/tasks.hpp"
#include "ratio_reporter.hpp"

namespace {

namespace arm = ltldiff::arm;

// Long Pipeline Delivery's seed-0 scene: four arms at rest in a row 0.6 m apart and the shoe.
arm::world four_arms() {
  std::mt19937_64 e(0);
  arm::world w(arm::find_task("long_pipeline_delivery").make_scene(e));
  return w;
}

void BM_world_step(benchmark::State& state) {
  arm::world w = four_arms();
  std::vector<double> act;
  for (std::size_t i = 0; i < w.arms(); ++i) {
    for (int k = 0; k < 7; ++k) act.push_back(w.arm(i).q[k]);
    act.push_back(1);
  }
  std::size_t n = 0;
  for (auto _ : state) {
    // Keep the joints moving: one arm's first joint a milliradian back or forth each step.
    act[(n % w.arms()) * 8] += (n & 1) ? 1e-3 : -1e-3;
    ++n;
    w.step(act);
    benchmark::DoNotOptimize(w.arm(0).tcp);
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_world_collisions(benchmark::State& state) {
  arm::world w = four_arms();
  for (auto _ : state) {
    w.place_arm(0, w.arm(0).q);  // poses change: the tree is refitted every query
    benchmark::DoNotOptimize(w.collisions());
  }
}

// Every part against every part of the other bodies, FCL's narrow phase alone.
void BM_world_collisions_brute(benchmark::State& state) {
  const arm::world w = four_arms();
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<int> owner;
  const auto add = [&](const arm::shape& s, const arm::frame<>& pose, int who) {
    std::shared_ptr<fcl::CollisionGeometryd> g;
    if (s.kind == arm::shape_kind::box)
      g = std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    else if (s.kind == arm::shape_kind::capsule)
      g = std::make_shared<fcl::Capsuled>(s.radius, s.length);
    else
      g = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    objects.push_back(std::make_unique<fcl::CollisionObjectd>(g, pose.rotation, pose.translation));
    owner.push_back(who);
  };
  for (std::size_t i = 0; i < w.arms(); ++i) {
    const std::vector<arm::frame<>> poses = w.part_poses(i);
    for (std::size_t k = 0; k < poses.size(); ++k)
      add(w.model().parts[k].geometry, poses[k], int(i));
  }
  for (std::size_t j = 0; j < w.objects(); ++j)
    for (const arm::shape& s : w.object_spec_of(j).shapes)
      add(s, w.object(j).pose * s.pose, 100 + int(j));
  add(w.scene_spec().table, w.scene_spec().table.pose, 1000);
  for (auto _ : state) {
    int hits = 0;
    for (std::size_t a = 0; a < objects.size(); ++a)
      for (std::size_t b = a + 1; b < objects.size(); ++b) {
        if (owner[a] == owner[b]) continue;
        fcl::CollisionRequestd request;
        fcl::CollisionResultd result;
        hits += int(fcl::collide(objects[a].get(), objects[b].get(), request, result));
      }
    benchmark::DoNotOptimize(hits);
  }
}

void BM_task_episode(benchmark::State& state, const arm::task* t) {
  long steps = 0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const arm::episode e = arm::run_script(*t, seed++ % 10);
    steps += e.steps;
    benchmark::DoNotOptimize(e.success);
  }
  state.counters["steps_per_s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
}

// One demonstration of the task's paper formula from a generator (recording every array), on
// scenes 0..9 of dataset seed 0; its baseline is the plain scripted run above.
void BM_demo(benchmark::State& state, const arm::task* t, arm::generator g) {
  const arm::compiled_formula f(*t, t->formulas().front());
  long steps = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const arm::demo d = arm::generate_demo(*t, f, g, arm::demo_seed(0, i++ % 10));
    steps += d.steps;
    benchmark::DoNotOptimize(d.kept);
  }
  state.counters["steps_per_s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
}

void print_ratios(const ltldiff::bench::ratio_reporter& r) {
  const auto* tree = r.find("BM_world_collisions");
  const auto* brute = r.find("BM_world_collisions_brute");
  if (tree && brute)
    std::printf("\ncollision query, 4 arms: tree %.1f us, every pair %.1f us, brute/tree %.2fx\n",
                tree->seconds_per_iteration * 1e6, brute->seconds_per_iteration * 1e6,
                brute->seconds_per_iteration / tree->seconds_per_iteration);
  std::printf(
      "\nper demonstration (ms): task  scripted run  baseline demo  LTLf demo  (LTLf/baseline)\n");
  for (const arm::task& t : arm::all_tasks()) {
    const auto* run = r.find("BM_task_episode/" + t.name);
    const auto* base = r.find("BM_demo_baseline/" + t.name);
    const auto* ltlf = r.find("BM_demo_ltlf/" + t.name);
    if (run && base && ltlf)
      std::printf("  %-24s %8.2f %8.2f %8.2f  (%.2fx)\n", t.name.c_str(),
                  run->seconds_per_iteration * 1e3, base->seconds_per_iteration * 1e3,
                  ltlf->seconds_per_iteration * 1e3,
                  ltlf->seconds_per_iteration / base->seconds_per_iteration);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("BM_world_step", BM_world_step);
  benchmark::RegisterBenchmark("BM_world_collisions", BM_world_collisions);
  benchmark::RegisterBenchmark("BM_world_collisions_brute", BM_world_collisions_brute);
  for (const arm::task& t : arm::all_tasks())
    benchmark::RegisterBenchmark(("BM_task_episode/" + t.name).c_str(), BM_task_episode, &t)
        ->Unit(benchmark::kMillisecond);
  for (const arm::task& t : arm::all_tasks()) {
    benchmark::RegisterBenchmark(("BM_demo_baseline/" + t.name).c_str(), BM_demo, &t,
                                 arm::generator::baseline)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_demo_ltlf/" + t.name).c_str(), BM_demo, &t,
                                 arm::generator::ltlf)
        ->Unit(benchmark::kMillisecond);
  }
  return ltldiff::bench::run_with_ratios(argc, argv, print_ratios);
}

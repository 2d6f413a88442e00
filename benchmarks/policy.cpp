// Closed-loop decisions of chunk policies in the arm world: 20 Lift Barrier episodes run as one
// batch for 10 decisions (60 steps), the policies of the default shape (MLP 256-256-256, 3
// observed states, 8 × 8 actions; untrained — the cost does not depend on the weights), DDIM 10
// steps. BM_rollout/0 is the plain receding horizon; BM_rollout/K the shield with K candidates
// per decision. Prints the cost per episode and decision and each shield's ratio to plain.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/policy/rollout.hpp"
#include "ratio_reporter.hpp"
#include "untrained_policies.hpp"

namespace {

namespace arm = ltldiff::arm;
namespace policy = ltldiff::policy;

constexpr std::size_t episodes = 20;
constexpr long steps = 60;  // 10 decisions of 6 executed actions

policy::policy_set default_policies(const arm::task& t) {
  ltldiff::diffusion::denoiser_config c;
  c.hidden = {256, 256, 256};
  c.time_size = 64;
  return ltldiff::support::untrained_policies(
      t, {}, 100, c, 7, [](policy::agent_policy& a, Eigen::Index seen) {
        a.observation.offset = Eigen::VectorXf::Zero(seen);
        a.observation.scale = Eigen::VectorXf::Constant(seen, 3.0f);
        a.action.offset = Eigen::VectorXf::Zero(8);
        a.action.offset.head<7>() = arm::panda_rest_pose().cast<float>();
        a.action.scale = Eigen::VectorXf::Constant(8, 0.3f);
      });
}

void BM_rollout(benchmark::State& state) {
  const arm::task& t = arm::find_task("lift_barrier");
  const policy::policy_set p = default_policies(t);
  const policy::task_formulas fs(t);
  const std::vector<std::size_t> paper{0};
  std::vector<std::uint64_t> seeds;
  for (std::size_t k = 0; k < episodes; ++k) seeds.push_back(k);
  policy::rollout_options o;
  o.max_steps = steps;
  o.shield_candidates = std::size_t(state.range(0));
  long decisions = 0;
  for (auto _ : state) {
    const auto r = policy::run_episodes(t, p, nullptr, fs, paper, seeds, o, [](auto...) {});
    for (const policy::episode_result& e : r) decisions += e.decisions;
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["episode_decisions_per_s"] =
      benchmark::Counter(double(decisions), benchmark::Counter::kIsRate);
}

void print_ratios(const ltldiff::bench::ratio_reporter& r) {
  const auto* plain = r.find("BM_rollout/0");
  if (plain == nullptr) return;
  const double base = 1e3 / plain->counters.at("episode_decisions_per_s");
  std::printf("\nper episode and decision: plain %.3f ms\n", base);
  for (const int k : {8, 32})
    if (const auto* s = r.find("BM_rollout/" + std::to_string(k)))
      std::printf("shield K = %d: %.3f ms (%.1fx plain)\n", k,
                  1e3 / s->counters.at("episode_decisions_per_s"),
                  1e3 / s->counters.at("episode_decisions_per_s") / base);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("BM_rollout", BM_rollout)
      ->Arg(0)
      ->Arg(8)
      ->Arg(32)
      ->Unit(benchmark::kMillisecond);
  return ltldiff::bench::run_with_ratios(argc, argv, print_ratios);
}

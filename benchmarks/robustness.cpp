// Robustness: the forward pass vs forward + gradient, on the paper's 11 formulas (smooth,
// temperature 0.1, bottom -10, double), T = 10^3 and 10^4. Prints gradient/forward time in the
// same run; the target is ≤ 3.
#include <benchmark/benchmark.h>

#include <random>

#include "ltldiff/ltlf.hpp"
#include "paper_formulas.hpp"
#include "ratio_reporter.hpp"

namespace {

namespace lf = ltldiff::ltlf;

const std::vector<std::string> props{"p1", "p2", "p3", "p4", "p5"};
constexpr lf::robustness_options<double> options{.temperature = 0.1, .bottom = -10};

struct fixture {
  lf::formula_store store;
  std::vector<lf::robustness_evaluator<double>> evaluators;
  std::size_t nodes = 0;
  fixture() {
    for (const auto& t :
         ltldiff::support::read_paper_formulas(LTLDIFF_DATA_DIR "/paper_formulas.txt")) {
      evaluators.emplace_back(store, lf::parse(store, t.formula));
      nodes += evaluators.back().code().size();
    }
  }
};

fixture& paper() {
  static fixture f;
  return f;
}

std::vector<double> signals(std::size_t T) {
  std::mt19937_64 rng(T);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v(T * props.size());
  for (double& x : v) x = u(rng);
  return v;
}

void BM_robustness_forward(benchmark::State& state) {
  const std::size_t T = static_cast<std::size_t>(state.range(0));
  const std::vector<double> v = signals(T);
  const auto view = lf::signal_view<double>::row_major(v.data(), T, props);
  for (auto _ : state)
    for (auto& r : paper().evaluators) benchmark::DoNotOptimize(r.value(view, options));
  state.counters["node_steps_per_s"] = benchmark::Counter(
      static_cast<double>(paper().nodes * T * state.iterations()), benchmark::Counter::kIsRate);
}

void BM_robustness_gradient(benchmark::State& state) {
  const std::size_t T = static_cast<std::size_t>(state.range(0));
  const std::vector<double> v = signals(T);
  std::vector<double> grad(v.size());
  const auto view = lf::signal_view<double>::row_major(v.data(), T, props);
  for (auto _ : state)
    for (auto& r : paper().evaluators) {
      benchmark::DoNotOptimize(r.gradient(view, grad.data(), options));
      benchmark::ClobberMemory();
    }
  state.counters["node_steps_per_s"] = benchmark::Counter(
      static_cast<double>(paper().nodes * T * state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_robustness_forward)
    ->Arg(1000)
    ->Arg(10000)
    ->ArgName("T")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_robustness_gradient)
    ->Arg(1000)
    ->Arg(10000)
    ->ArgName("T")
    ->Unit(benchmark::kMicrosecond);

void print_ratios(const ltldiff::bench::ratio_reporter& r) {
  std::printf("\n%8s %14s %14s %16s\n", "T", "forward us", "gradient us", "gradient/forward");
  for (const char* T : {"1000", "10000"}) {
    const auto* f = r.find(std::string("BM_robustness_forward/T:") + T);
    const auto* g = r.find(std::string("BM_robustness_gradient/T:") + T);
    if (!f || !g) continue;
    std::printf("%8s %14.1f %14.1f %15.2fx\n", T, f->seconds_per_iteration * 1e6,
                g->seconds_per_iteration * 1e6,
                g->seconds_per_iteration / f->seconds_per_iteration);
  }
}

}  // namespace

int main(int argc, char** argv) {
  return ltldiff::bench::run_with_ratios(argc, argv, print_ratios);
}

// Robustness on the paper's 11 formulas, float and double, T = 10^3 and 10^4: the exact
// (min/max) semantics as the baseline, the smooth semantics (temperature 0.1, bottom -10)
// forward, and forward + gradient, all in the same run. Prints smooth/exact and
// gradient/forward; the targets are ≥ 5.7·10^8 node-steps/s for the smooth forward pass in
// float at T = 10^4 and gradient/forward ≤ 2.
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "data_dir.hpp"
#include "ltldiff/ltlf.hpp"
#include "paper_formulas.hpp"
#include "ratio_reporter.hpp"

namespace {

namespace lf = ltldiff::ltlf;

const std::vector<std::string> props{"p1", "p2", "p3", "p4", "p5"};

template <class Scalar>
constexpr lf::robustness_options<Scalar> smooth{.temperature = Scalar(0.1), .bottom = -10};
template <class Scalar>
constexpr lf::robustness_options<Scalar> exact{.temperature = 0, .bottom = -10};

template <class Scalar>
struct fixture {
  lf::formula_store store;
  std::vector<lf::robustness_evaluator<Scalar>> evaluators;
  std::size_t nodes = 0;
  fixture() {
    for (const auto& t :
         ltldiff::support::read_paper_formulas(ltldiff::support::data_path("paper_formulas.txt"))) {
      evaluators.emplace_back(store, lf::parse(store, t.formula));
      nodes += evaluators.back().code().size();
    }
  }
};

template <class Scalar>
fixture<Scalar>& paper() {
  static fixture<Scalar> f;
  return f;
}

template <class Scalar>
std::vector<Scalar> signals(std::size_t T) {
  std::mt19937_64 rng(T);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Scalar> v(T * props.size());
  for (Scalar& x : v) x = static_cast<Scalar>(u(rng));
  return v;
}

void set_rate(benchmark::State& state, std::size_t nodes, std::size_t T) {
  state.counters["node_steps_per_s"] = benchmark::Counter(
      static_cast<double>(nodes * T * state.iterations()), benchmark::Counter::kIsRate);
}

template <class Scalar, bool Smooth>
void BM_robustness_forward(benchmark::State& state) {
  const std::size_t T = static_cast<std::size_t>(state.range(0));
  const std::vector<Scalar> v = signals<Scalar>(T);
  const auto view = lf::signal_view<Scalar>::row_major(v.data(), T, props);
  const lf::robustness_options<Scalar> o = Smooth ? smooth<Scalar> : exact<Scalar>;
  for (auto _ : state)
    for (auto& r : paper<Scalar>().evaluators) benchmark::DoNotOptimize(r.value(view, o));
  set_rate(state, paper<Scalar>().nodes, T);
}

template <class Scalar>
void BM_robustness_gradient(benchmark::State& state) {
  const std::size_t T = static_cast<std::size_t>(state.range(0));
  const std::vector<Scalar> v = signals<Scalar>(T);
  std::vector<Scalar> grad(v.size());
  const auto view = lf::signal_view<Scalar>::row_major(v.data(), T, props);
  for (auto _ : state)
    for (auto& r : paper<Scalar>().evaluators) {
      benchmark::DoNotOptimize(r.gradient(view, grad.data(), smooth<Scalar>));
      benchmark::ClobberMemory();
    }
  set_rate(state, paper<Scalar>().nodes, T);
}

void sizes(benchmark::internal::Benchmark* b) {
  b->Arg(1000)->Arg(10000)->ArgName("T")->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_robustness_forward<float, false>)->Name("BM_robustness_exact/float")->Apply(sizes);
BENCHMARK(BM_robustness_forward<float, true>)->Name("BM_robustness_forward/float")->Apply(sizes);
BENCHMARK(BM_robustness_gradient<float>)->Name("BM_robustness_gradient/float")->Apply(sizes);
BENCHMARK(BM_robustness_forward<double, false>)->Name("BM_robustness_exact/double")->Apply(sizes);
BENCHMARK(BM_robustness_forward<double, true>)->Name("BM_robustness_forward/double")->Apply(sizes);
BENCHMARK(BM_robustness_gradient<double>)->Name("BM_robustness_gradient/double")->Apply(sizes);

void print_ratios(const ltldiff::bench::ratio_reporter& r) {
  std::printf("\n%-7s %6s %10s %11s %12s %13s %13s %18s\n", "scalar", "T", "exact us", "forward us",
              "gradient us", "forward/exact", "gradient/fwd", "fwd node-steps/s");
  for (const char* scalar : {"float", "double"})
    for (const char* T : {"1000", "10000"}) {
      const std::string tail = std::string("/") + scalar + "/T:" + T;
      const auto* e = r.find("BM_robustness_exact" + tail);
      const auto* f = r.find("BM_robustness_forward" + tail);
      const auto* g = r.find("BM_robustness_gradient" + tail);
      if (!e || !f || !g) continue;
      std::printf(
          "%-7s %6s %10.1f %11.1f %12.1f %12.2fx %12.2fx %18.3g\n", scalar, T,
          e->seconds_per_iteration * 1e6, f->seconds_per_iteration * 1e6,
          g->seconds_per_iteration * 1e6, f->seconds_per_iteration / e->seconds_per_iteration,
          g->seconds_per_iteration / f->seconds_per_iteration, f->counters.at("node_steps_per_s"));
    }
}

}  // namespace

int main(int argc, char** argv) {
  return ltldiff::bench::run_with_ratios(argc, argv, print_ratios);
}

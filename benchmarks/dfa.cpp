// Minimal DFAs for the paper's 11 formulas: parse, progression, Hopcroft — all 11 per
// iteration, each in a fresh store. Target: < 10 ms in total.
#include <benchmark/benchmark.h>

#include "ltldiff/ltlf.hpp"
#include "paper_formulas.hpp"
#include "ratio_reporter.hpp"

namespace {

namespace lf = ltldiff::ltlf;

const std::vector<ltldiff::support::paper_task>& tasks() {
  static const auto t =
      ltldiff::support::read_paper_formulas(LTLDIFF_DATA_DIR "/paper_formulas.txt");
  return t;
}

void BM_dfa_paper(benchmark::State& state) {
  std::size_t states = 0;
  for (auto _ : state) {
    states = 0;
    for (const auto& t : tasks()) {
      lf::formula_store store;
      const lf::dfa d = lf::to_dfa(store, lf::parse(store, t.formula));
      states += d.size();
      benchmark::DoNotOptimize(d.size());
    }
  }
  state.counters["states"] = static_cast<double>(states);
}

// Equivalence of each paper formula with its X-as-WX reading (two DFAs and a product search).
void BM_dfa_equivalence_paper(benchmark::State& state) {
  for (auto _ : state)
    for (const auto& t : tasks()) {
      std::string weak = t.formula;
      for (std::size_t at; (at = weak.find(" X(")) != std::string::npos;)
        weak.replace(at, 3, " WX(");
      lf::formula_store store;
      benchmark::DoNotOptimize(
          lf::check_equivalence(store, lf::parse(store, t.formula), lf::parse(store, weak))
              .equivalent);
    }
}

BENCHMARK(BM_dfa_paper)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_dfa_equivalence_paper)->Unit(benchmark::kMillisecond);

void summary(const ltldiff::bench::ratio_reporter& r) {
  if (const auto* d = r.find("BM_dfa_paper"))
    std::printf(
        "\nminimal DFAs of the 11 paper formulas: %.2f ms in total (target < 10 ms), %g states\n",
        d->seconds_per_iteration * 1e3, d->counters.at("states"));
}

}  // namespace

int main(int argc, char** argv) {
  return ltldiff::bench::run_with_ratios(argc, argv, summary);
}

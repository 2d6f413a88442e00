// Evaluation throughput: naive (baseline) vs bit-parallel vs batched, on the paper's 11
// formulas and on 11 random depth-6 formulas, T = 10^3, 10^4, 10^6. A node-step is one unique
// DAG node at one trace step (of one trace, for the batch). After the runs, prints the ratio of
// each evaluator to the naive baseline measured in the same run.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "data_dir.hpp"
#include "ltldiff/ltlf.hpp"
#include "paper_formulas.hpp"
#include "random_formula.hpp"
#include "ratio_reporter.hpp"

namespace {

namespace lf = ltldiff::ltlf;

const std::vector<std::string> props{"p1", "p2", "p3", "p4", "p5"};

struct formula_set {
  const char* name = "";
  lf::formula_store store;
  std::vector<lf::formula> formulas;
  std::size_t nodes = 0;  // unique nodes summed over the formulas
};

formula_set& get_set(int which) {
  static formula_set sets[2];
  formula_set& s = sets[which];
  s.name = which == 0 ? "paper" : "random";
  if (!s.formulas.empty()) return s;
  if (which == 0) {
    for (const auto& t :
         ltldiff::support::read_paper_formulas(ltldiff::support::data_path("paper_formulas.txt")))
      s.formulas.push_back(lf::parse(s.store, t.formula));
  } else {
    std::mt19937_64 rng(2026);
    while (s.formulas.size() < 11) {
      const lf::formula f = ltldiff::support::random_formula(s.store, rng, 6, props);
      if (f.depth() == 6) s.formulas.push_back(f);  // exactly depth 6
    }
  }
  for (lf::formula f : s.formulas) s.nodes += lf::program(s.store, f).size();
  return s;
}

const lf::trace& get_trace(std::size_t T) {
  static std::map<std::size_t, lf::trace> cache;
  auto it = cache.find(T);
  if (it == cache.end()) {
    std::mt19937_64 rng(T);
    it = cache.emplace(T, ltldiff::support::random_trace(rng, props, T, 0.5)).first;
  }
  return it->second;
}

void set_counters(benchmark::State& state, double node_steps_per_iteration) {
  state.counters["node_steps_per_s"] =
      benchmark::Counter(node_steps_per_iteration * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}

void BM_eval_naive(benchmark::State& state) {
  formula_set& set = get_set(static_cast<int>(state.range(0)));
  const lf::trace& tr = get_trace(static_cast<std::size_t>(state.range(1)));
  for (auto _ : state)
    for (lf::formula f : set.formulas) benchmark::DoNotOptimize(lf::naive_holds(set.store, f, tr));
  set_counters(state, static_cast<double>(set.nodes * tr.length()));
  state.SetLabel(set.name);
}

void BM_eval_bitparallel(benchmark::State& state) {
  formula_set& set = get_set(static_cast<int>(state.range(0)));
  const lf::trace& tr = get_trace(static_cast<std::size_t>(state.range(1)));
  std::vector<lf::evaluator> evs;
  for (lf::formula f : set.formulas) evs.emplace_back(set.store, f);
  for (auto _ : state)
    for (auto& ev : evs) benchmark::DoNotOptimize(ev.holds(tr));
  set_counters(state, static_cast<double>(set.nodes * tr.length()));
  state.SetLabel(set.name);
}

void BM_eval_batch(benchmark::State& state) {
  formula_set& set = get_set(static_cast<int>(state.range(0)));
  const std::size_t T = static_cast<std::size_t>(state.range(1));
  // 64 traces of length T (one full group of lanes).
  std::mt19937_64 rng(T + 1);
  lf::trace_batch batch(props, std::vector<std::size_t>(64, T));
  std::bernoulli_distribution bit(0.5);
  for (std::size_t lane = 0; lane < 64; ++lane)
    for (std::size_t p = 0; p < props.size(); ++p)
      for (std::size_t t = 0; t < T; ++t)
        if (bit(rng)) batch.set(lane, p, t);
  std::vector<lf::evaluator> evs;
  for (lf::formula f : set.formulas) evs.emplace_back(set.store, f);
  for (auto _ : state)
    for (auto& ev : evs) benchmark::DoNotOptimize(ev.holds(batch));
  set_counters(state, static_cast<double>(set.nodes * T * 64));
  state.SetLabel(set.name);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int set : {0, 1})
    for (long T : {1000L, 10000L, 1000000L}) b->Args({set, T});
  b->ArgNames({"set", "T"})->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_eval_naive)->Apply(sizes);
BENCHMARK(BM_eval_bitparallel)->Apply(sizes);
BENCHMARK(BM_eval_batch)->Apply(sizes);

void print_ratios(const ltldiff::bench::ratio_reporter& r) {
  const auto rate = [&](const std::string& name) {
    const auto* x = r.find(name);
    return x ? x->counters.at("node_steps_per_s") : 0.0;
  };
  std::printf("\n%-8s %9s %14s %14s %14s %10s %10s\n", "set", "T", "naive n-s/s", "bitpar n-s/s",
              "batch n-s/s", "bitpar/nv", "batch/nv");
  for (const char* set : {"0", "1"})
    for (const char* T : {"1000", "10000", "1000000"}) {
      const std::string args = std::string("/set:") + set + "/T:" + T;
      const double nv = rate("BM_eval_naive" + args), bp = rate("BM_eval_bitparallel" + args),
                   ba = rate("BM_eval_batch" + args);
      if (nv == 0 && bp == 0 && ba == 0) continue;
      const auto ratio = [nv](double x) {
        return nv && x ? std::to_string(static_cast<long>(x / nv + 0.5)) + "x" : std::string("-");
      };
      std::printf("%-8s %9s %14.3g %14.3g %14.3g %10s %10s\n", set[0] == '0' ? "paper" : "random",
                  T, nv, bp, ba, ratio(bp).c_str(), ratio(ba).c_str());
    }
}

}  // namespace

int main(int argc, char** argv) {
  return ltldiff::bench::run_with_ratios(argc, argv, print_ratios);
}

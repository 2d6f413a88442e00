// Minimal DFAs: the paper's 11 formulas (target < 10 ms in total) and scalable families —
// robot-task patterns, the LTLf synthesis benchmarks' counters, Until chains and random Declare
// conjunctions, Rozier and Vardi's patterns — each built by to_dfa and, where it finishes in
// seconds, by the first construction (detail::build_dfa_progression: whole-formula
// progression, Hopcroft over guard minterms) as the baseline; the summary prints their ratios,
// measured in the same run.
//
// Two more modes serve benchmarks/mona/compare.sh: `bench_dfa --formulas` prints every family
// member as "name/n<TAB>formula", `bench_dfa --measure FORMULA` prints "states edges seconds"
// for to_dfa on it (the best of 3 runs when one takes under a second).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "data_dir.hpp"
#include "formula_families.hpp"
#include "ltldiff/ltlf.hpp"
#include "paper_formulas.hpp"
#include "ratio_reporter.hpp"

namespace {

namespace lf = ltldiff::ltlf;
namespace su = ltldiff::support;

const std::vector<su::paper_task>& tasks() {
  static const auto t = su::read_paper_formulas(ltldiff::support::data_path("paper_formulas.txt"));
  return t;
}

// The first construction, over the formula's atoms sorted (as to_dfa's default alphabet).
lf::dfa progression_dfa(lf::formula_store& store, lf::formula f) {
  const std::vector<std::string> used = lf::program(store, f).atoms();
  std::vector<std::string> atoms = used;
  std::sort(atoms.begin(), atoms.end());
  return lf::detail::build_dfa_progression(store, f, lf::alphabet(atoms), used);
}

void paper(benchmark::State& state, bool baseline) {
  std::size_t states = 0;
  for (auto _ : state) {
    states = 0;
    for (const auto& t : tasks()) {
      lf::formula_store store;
      const lf::formula f = lf::parse(store, t.formula);
      const lf::dfa d = baseline ? progression_dfa(store, f) : lf::to_dfa(store, f);
      states += d.size();
      benchmark::DoNotOptimize(d.size());
    }
  }
  state.counters["states"] = static_cast<double>(states);
}
void BM_dfa_paper(benchmark::State& state) {
  paper(state, false);
}
void BM_dfa_paper_progression(benchmark::State& state) {
  paper(state, true);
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
BENCHMARK(BM_dfa_paper_progression)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_dfa_equivalence_paper)->Unit(benchmark::kMillisecond);

struct family {
  const char* name;
  std::function<std::string(int)> formula;
  std::vector<int> sizes;     // for to_dfa
  std::vector<int> baseline;  // for the first construction: where it ends within seconds
};

const std::vector<family>& families() {
  static const std::vector<family> f{
      {"sequence", su::sequence_family, {4, 6, 8, 10, 12, 14}, {4, 6, 8}},
      {"ordered_visits", su::ordered_visits_family, {4, 6, 8, 10, 12}, {4, 6, 8, 10}},
      {"response", su::response_family, {2, 4, 6, 8, 10}, {2, 4}},
      {"bounded_response", su::bounded_response_family, {2, 4, 8, 12, 16}, {2, 4, 8, 12, 16}},
      {"counter", su::counter_family, {2, 4, 6, 8, 10}, {2, 4, 6}},
      {"until_chain", su::until_chain_family, {4, 8, 12, 16, 20}, {4, 8}},
      {"left_until_chain", su::left_until_chain_family, {4, 6, 8, 10, 12}, {4, 6, 8}},
      {"eventually_conjunction", su::eventually_conjunction_family, {4, 6, 8, 10, 12}, {4, 6}},
      {"last_step_disjunction", su::last_step_disjunction_family, {4, 8, 16, 27}, {4, 8}},
      {"recurrence", su::recurrence_family, {4, 8, 16, 27}, {4}},
      {"persistence", su::persistence_family, {4, 6, 8, 10}, {4, 6}},
      {"declare", su::declare_family, {6, 8, 10, 12, 14, 16, 18, 20, 22, 24}, {6, 8, 10, 12}},
  };
  return f;
}

void family_run(benchmark::State& state, const family* fam, bool baseline) {
  const std::string text = fam->formula(static_cast<int>(state.range(0)));
  lf::dfa d = [&] {
    lf::formula_store store;
    return lf::to_dfa(store, lf::parse(store, text));
  }();
  for (auto _ : state) {
    lf::formula_store store;  // fresh: no memo carries over between iterations
    const lf::formula f = lf::parse(store, text);
    d = baseline ? progression_dfa(store, f) : lf::to_dfa(store, f);
    benchmark::DoNotOptimize(d.size());
  }
  state.counters["states"] = static_cast<double>(d.size());
  state.counters["edges"] = static_cast<double>(d.edge_count());
  state.counters["props"] = static_cast<double>(d.atoms().size());
}

void register_families() {
  for (const family& fam : families()) {
    for (const bool baseline : {false, true}) {
      const std::string name = std::string("BM_dfa_") + fam.name + (baseline ? "_progression" : "");
      auto* b = benchmark::RegisterBenchmark(name.c_str(), family_run, &fam, baseline);
      for (int n : baseline ? fam.baseline : fam.sizes) b->Arg(n);
      b->Unit(benchmark::kMillisecond);
    }
  }
}

void summary(const ltldiff::bench::ratio_reporter& r) {
  if (const auto* d = r.find("BM_dfa_paper")) {
    std::printf(
        "\nminimal DFAs of the 11 paper formulas: %.2f ms in total (target < 10 ms), %g states",
        d->seconds_per_iteration * 1e3, d->counters.at("states"));
    if (const auto* o = r.find("BM_dfa_paper_progression"))
      std::printf("; first construction %.2f ms (%.1fx)", o->seconds_per_iteration * 1e3,
                  o->seconds_per_iteration / d->seconds_per_iteration);
    std::printf("\n");
  }
  std::printf("\n%-24s %4s %9s %10s %12s %14s %8s\n", "family", "n", "states", "edges", "to_dfa ms",
              "first constr.", "ratio");
  for (const family& fam : families())
    for (int n : fam.sizes) {
      std::string suffix = std::to_string(n);
      suffix.insert(suffix.begin(), '/');
      const auto* d = r.find(std::string("BM_dfa_") + fam.name + suffix);
      if (!d) continue;
      const auto* o = r.find(std::string("BM_dfa_") + fam.name + "_progression" + suffix);
      std::printf("%-24s %4d %9g %10g %12.3f", fam.name, n, d->counters.at("states"),
                  d->counters.at("edges"), d->seconds_per_iteration * 1e3);
      if (o)
        std::printf(" %11.3f ms %7.0fx", o->seconds_per_iteration * 1e3,
                    o->seconds_per_iteration / d->seconds_per_iteration);
      std::printf("\n");
    }
}

int list_formulas() {
  for (const family& fam : families())
    for (int n : fam.sizes) std::printf("%s/%d\t%s\n", fam.name, n, fam.formula(n).c_str());
  return 0;
}

int measure(const char* text) {
  double best = 1e300;
  std::size_t states = 0, edges = 0;
  for (int run = 0; run < 3; ++run) {
    lf::formula_store store;
    const lf::formula f = lf::parse(store, text);
    const auto start = std::chrono::steady_clock::now();
    const lf::dfa d = lf::to_dfa(store, f);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::min(best, s), states = d.size(), edges = d.edge_count();
    if (s > 1.0) break;
  }
  std::printf("%zu %zu %.6f\n", states, edges, best);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string_view(argv[1]) == "--formulas") return list_formulas();
  if (argc == 3 && std::string_view(argv[1]) == "--measure") {
    try {
      return measure(argv[2]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_dfa: %s\n", e.what());
      return 2;
    }
  }
  register_families();
  return ltldiff::bench::run_with_ratios(argc, argv, summary);
}

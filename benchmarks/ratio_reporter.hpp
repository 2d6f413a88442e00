// benchmarks/ratio_reporter.hpp — console output as usual, plus each run's time and counters,
// so a benchmark program can print ratios between runs measured in the same process.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

namespace ltldiff::bench {

class ratio_reporter : public benchmark::ConsoleReporter {
 public:
  struct result {
    double seconds_per_iteration = 0;
    std::map<std::string, double> counters;
  };

  explicit ratio_reporter(bool color) : ConsoleReporter(color ? OO_ColorTabular : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      result& out = results_[r.benchmark_name()];
      out.seconds_per_iteration =
          r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
      for (const auto& [name, c] : r.counters) out.counters[name] = c.value;
    }
  }

  // The run named `name`, if it ran.
  [[nodiscard]] const result* find(const std::string& name) const {
    const auto it = results_.find(name);
    return it == results_.end() ? nullptr : &it->second;
  }

 private:
  std::map<std::string, result> results_;
};

// Runs the registered benchmarks with a ratio_reporter; colour only on a terminal and never
// with --benchmark_color=false.
template <class Summary>
int run_with_ratios(int argc, char** argv, Summary summary) {
  bool color = isatty(fileno(stdout)) != 0;
  for (int i = 1; i < argc; ++i)
    if (std::string_view(argv[i]) == "--benchmark_color=false") color = false;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  ratio_reporter reporter(color);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  summary(reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace ltldiff::bench

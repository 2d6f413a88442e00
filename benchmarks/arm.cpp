// Arm kinematics: the Panda's fused FK + Jacobian (every link frame, flange, TCP and the 6×7
// flange Jacobian in one pass) against the textbook way, a product of 4×4 DH matrices per joint
// and then a separate Jacobian pass, in the same run. Prints naive/fused per scalar; the target
// is ≤ 150 ns per fused call in double.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "../tests/arm/naive_kinematics.hpp"
#include "../tests/arm/random_configuration.hpp"
#include "ltldiff/arm.hpp"
#include "ratio_reporter.hpp"

namespace {

namespace arm = ltldiff::arm;

// 1024 configurations within the limits, cycled, so no call sees a constant input.
template <class Scalar>
std::vector<Eigen::Matrix<Scalar, 7, 1>> configurations() {
  const arm::panda_chain<double> c = arm::panda();
  std::mt19937_64 rng(42);
  std::vector<Eigen::Matrix<Scalar, 7, 1>> qs(1024);
  for (auto& q : qs) q = arm::test::random_configuration(c, rng).template cast<Scalar>();
  return qs;
}

template <class Scalar>
void BM_panda_fk_jacobian(benchmark::State& state) {
  const arm::panda_chain<Scalar> c = arm::panda<Scalar>();
  const auto qs = configurations<Scalar>();
  arm::chain_frames<Scalar, 7> f;
  Eigen::Matrix<Scalar, 6, 7> j;
  std::size_t k = 0;
  for (auto _ : state) {
    arm::forward_kinematics(c, qs[k++ & 1023], f, j);
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(j);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["calls_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

template <class Scalar>
void BM_panda_fk_jacobian_naive(benchmark::State& state) {
  const arm::panda_chain<Scalar> c = arm::panda<Scalar>();
  const auto qs = configurations<Scalar>();
  std::size_t k = 0;
  for (auto _ : state) {
    auto r = arm::test::naive_kinematics(c, qs[k++ & 1023]);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["calls_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_panda_fk_jacobian<double>)->Name("BM_panda_fk_jacobian<double>");
BENCHMARK(BM_panda_fk_jacobian<float>)->Name("BM_panda_fk_jacobian<float>");
BENCHMARK(BM_panda_fk_jacobian_naive<double>)->Name("BM_panda_fk_jacobian_naive<double>");
BENCHMARK(BM_panda_fk_jacobian_naive<float>)->Name("BM_panda_fk_jacobian_naive<float>");

void print_ratios(const ltldiff::bench::ratio_reporter& r) {
  std::printf("\n%8s %12s %12s %14s\n", "scalar", "fused ns", "naive ns", "naive/fused");
  for (const char* s : {"double", "float"}) {
    const auto* f = r.find(std::string("BM_panda_fk_jacobian<") + s + ">");
    const auto* n = r.find(std::string("BM_panda_fk_jacobian_naive<") + s + ">");
    if (!f || !n) continue;
    std::printf("%8s %12.1f %12.1f %13.2fx\n", s, f->seconds_per_iteration * 1e9,
                n->seconds_per_iteration * 1e9,
                n->seconds_per_iteration / f->seconds_per_iteration);
  }
}

}  // namespace

int main(int argc, char** argv) {
  return ltldiff::bench::run_with_ratios(argc, argv, print_ratios);
}

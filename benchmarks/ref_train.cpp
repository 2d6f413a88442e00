// benchmarks/ref_train.cpp — the reference training benchmark, fixed shapes so results compare
// over time: one AdamW step (batch draw, noise, forward, loss, backward, clipping, AdamW, EMA)
// of bench_ref_ddpm's denoiser 352 → 256 → 256 → 256 → 128 (Mish; τ 128 ‖ z_φ 128 ‖ obs 32 ‖
// e(t) 64) at batch 64 and 256, and of its regressor 704 → 256 → 256 → 512 (Mish; τ_all 512 ‖
// z_φ 128 ‖ e(t) 64; targets from the smooth robustness of a four-agent formula) at batch 256;
// float, one thread. Each step is the trainers' own step(), the function train() loops over.
// The floor is the same forward and backward matrix products (W·in with the networks' weight
// product, nn/detail/gemm.hpp; dW += dA·inᵀ and dIn = Wᵀ·dA with Eigen's; the calls the
// trainers make, on the same shapes) with nothing else.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "ltldiff/diffusion.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ratio_reporter.hpp"

namespace {

using namespace ltldiff::diffusion;
using matrix = Eigen::MatrixXf;
using traj = Eigen::Matrix<float, 16, 8>;
constexpr std::size_t agents = 4;

const denoiser_config reference_denoiser{
    128, 128, 32, 64, {256, 256, 256}, ltldiff::nn::activation::mish};
const regressor_config reference_regressor{512,  128, 64, {256, 256}, ltldiff::nn::activation::mish,
                                           false};

matrix normal(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  matrix m(rows, cols);
  ltldiff::nn::normal_generator<float>().fill(rng, m);
  return m;
}

train_options options(std::size_t batch) {
  train_options o;
  o.batch = batch;
  o.learning_rate = 1e-3;
  o.weight_decay = 1e-2;
  o.clip_norm = 1.0;
  o.ema_decay = 0.999;
  return o;
}

// Floating-point operations of one training step's matrix products: forward W·in, backward
// dW += dA·inᵀ, and dIn = Wᵀ·dA for every layer but the first.
double step_flops(const ltldiff::nn::mlp<float>& net, Eigen::Index batch) {
  double f = 0;
  for (std::size_t l = 0; l < net.layers(); ++l) {
    const auto w = net.weight(l);
    f += 2.0 * double(w.rows()) * double(w.cols()) * double(batch) * (l == 0 ? 2 : 3);
  }
  return f;
}

// steps_per_s and GFLOP/s for a run of one step per iteration.
void report_rates(benchmark::State& state, double flops) {
  state.SetItemsProcessed(state.iterations());
  state.counters["steps_per_s"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

template <class Trainer>
void run_steps(benchmark::State& state, Trainer& trainer, double flops) {
  std::mt19937_64 rng(1);
  (void)trainer.step(rng);  // the first step sizes every buffer
  for (auto _ : state) {
    const double loss = trainer.step(rng);
    benchmark::DoNotOptimize(loss);
    if (!std::isfinite(loss)) {
      state.SkipWithError("the loss is not finite");
      break;
    }
  }
  report_rates(state, flops);
}

void train_denoiser(benchmark::State& state, std::size_t batch) {
  std::mt19937_64 rng(42);
  denoiser<float> d(reference_denoiser, rng);
  const noise_schedule s = noise_schedule::squared_cosine(100);
  const denoiser_dataset<float> data{normal(128, 4096, rng), normal(160, 4096, rng)};
  denoiser_trainer<float> trainer(d, s, data, options(batch));
  run_steps(state, trainer, step_flops(d.network().mlp(), Eigen::Index(batch)));
}

// Four agents, each with a goal ball in its first two coordinates; agent 0 before agent 1 and
// agent 2 before agent 3, everyone eventually.
struct regressor_task {
  ltldiff::ltlf::formula_store store;
  ltldiff::ltlf::formula f = ltldiff::ltlf::parse(store, "(!p1 U p0) & (!p3 U p2) & F p1 & F p3");
  ltldiff::trajectory::joint_layout layout = ltldiff::trajectory::joint_layout::of<traj>(agents);
  satisfaction<float> sat{store, f, predicates(layout), layout};
  noise_schedule schedule = noise_schedule::squared_cosine(100);

  static std::vector<ltldiff::trajectory::predicate<float>> predicates(
      const ltldiff::trajectory::joint_layout& l) {
    const char* names[agents] = {"p0", "p1", "p2", "p3"};
    std::vector<ltldiff::trajectory::predicate<float>> p;
    for (std::size_t a = 0; a < agents; ++a)
      p.push_back(
          ltldiff::trajectory::ball<float>(names[a], l, a, {a % 2 ? -1.0f : 1.0f, 1.0f}, 0.5f));
    return p;
  }
};

void train_regressor(benchmark::State& state, std::size_t batch) {
  std::mt19937_64 rng(43);
  regressor_task task;
  regressor<float> g(reference_regressor, rng);
  regressor_data<float> data(0.5f * normal(512, 4096, rng), matrix::Constant(128, 1, 0.1f),
                             task.sat, task.schedule);
  regressor_trainer<float> trainer(g, data, options(batch));
  run_steps(state, trainer, step_flops(g.network().mlp(), Eigen::Index(batch)));
}

// The floor: per layer W·in forward, then dW += dA·inᵀ and (past the first layer) dIn = Wᵀ·dA
// backward, into the network's own weights and a gradient laid out like them — nothing else.
void floor_products(benchmark::State& state, const ltldiff::nn::mlp<float>& net,
                    Eigen::Index batch) {
  const std::size_t L = net.layers();
  std::vector<matrix> a(L + 1), d(L);
  Eigen::VectorXf grad = Eigen::VectorXf::Zero(net.parameters().size());
  a[0] = matrix::Constant(Eigen::Index(net.input_size()), batch, 0.01f);
  for (std::size_t l = 0; l < L; ++l) {
    a[l + 1] = matrix::Zero(net.weight(l).rows(), batch);
    d[l] = matrix::Constant(net.weight(l).rows(), batch, 0.01f);
  }
  for (auto _ : state) {
    for (std::size_t l = 0; l < L; ++l) {
      const auto w = net.weight(l);
      ltldiff::nn::detail::weight_product(w.data(), w.rows(), w.rows(), w.cols(), a[l].data(),
                                          a[l].rows(), batch, a[l + 1].data(), a[l + 1].rows(),
                                          nullptr);
    }
    for (std::size_t l = L; l-- > 0;) {
      net.weight_of(grad, l).noalias() += d[l] * a[l].transpose();
      if (l > 0) d[l - 1].noalias() = net.weight(l).transpose() * d[l];
    }
    benchmark::DoNotOptimize(grad.data());
    benchmark::DoNotOptimize(d[0].data());
  }
  report_rates(state, step_flops(net, batch));
}

void floor_denoiser(benchmark::State& state, Eigen::Index batch) {
  std::mt19937_64 rng(42);
  const denoiser<float> d(reference_denoiser, rng);
  floor_products(state, d.network().mlp(), batch);
}

void BM_ref_train_floor_b64(benchmark::State& s) {
  floor_denoiser(s, 64);
}
void BM_ref_train_denoiser_b64(benchmark::State& s) {
  train_denoiser(s, 64);
}
void BM_ref_train_floor_b256(benchmark::State& s) {
  floor_denoiser(s, 256);
}
void BM_ref_train_denoiser_b256(benchmark::State& s) {
  train_denoiser(s, 256);
}
void BM_ref_train_floor_regressor_b256(benchmark::State& s) {
  std::mt19937_64 rng(43);
  const regressor<float> g(reference_regressor, rng);
  floor_products(s, g.network().mlp(), 256);
}
void BM_ref_train_regressor_b256(benchmark::State& s) {
  train_regressor(s, 256);
}

}  // namespace

BENCHMARK(BM_ref_train_floor_b64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_train_denoiser_b64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_train_floor_b256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_train_denoiser_b256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_train_floor_regressor_b256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_train_regressor_b256)->Unit(benchmark::kMillisecond);

namespace {

void print_ratios(const ltldiff::bench::ratio_reporter& r) {
  auto ms = [&](const char* name) {
    const auto* x = r.find(name);
    return x ? x->seconds_per_iteration * 1e3 : 0.0;
  };
  auto gflops = [&](const char* name) {
    const auto* x = r.find(name);
    if (x == nullptr) return 0.0;
    const auto it = x->counters.find("GFLOP/s");
    return it == x->counters.end() ? 0.0 : it->second;
  };
  std::printf("\nreference training step (AdamW, float, one thread)\n");
  const char* rows[][3] = {
      {"denoiser, batch 64", "BM_ref_train_denoiser_b64", "BM_ref_train_floor_b64"},
      {"denoiser, batch 256", "BM_ref_train_denoiser_b256", "BM_ref_train_floor_b256"},
      {"regressor, batch 256", "BM_ref_train_regressor_b256", "BM_ref_train_floor_regressor_b256"}};
  for (const auto& row : rows) {
    const double t = ms(row[1]), f = ms(row[2]);
    if (t == 0 || f == 0) continue;
    std::printf(
        "  %-21s %7.3f ms/step  %6.1f steps/s  %5.1f GFLOP/s   %.2fx the floor (%.3f ms, %.1f "
        "GFLOP/s)\n",
        row[0], t, 1e3 / t, gflops(row[1]), t / f, f, gflops(row[2]));
  }
  if (const double t = ms("BM_ref_train_denoiser_b256"), f = ms("BM_ref_train_floor_b256");
      t > 0 && f > 0)
    std::printf(
        "  denoiser at batch 256: %.3f ms/step (target <= 6), %.2fx the floor (target "
        "<= 1.3)\n",
        t, t / f);
}

}  // namespace

int main(int argc, char** argv) {
  return ltldiff::bench::run_with_ratios(argc, argv, print_ratios);
}

// benchmarks/ref_ddpm.cpp — the reference LTLMAG sampling benchmark, fixed shapes so results
// compare over time: 4 agents, H = 16, D = 8 (128 numbers per agent), float, one thread;
// denoiser MLP 352 → 256 → 256 → 256 → 128 (Mish; input τ 128 ‖ z_φ 128 ‖ obs 32 ‖ e(t) 64);
// regressor 704 → 256 → 256 → 512 (Mish; τ_all 512 ‖ z_φ 128 ‖ e(t) 64); 100 squared-cosine
// steps. The floor is the same sequence of plain Eigen matrix products with no sampler logic.
//
// Weights: He initialisation with the output layers scaled by 0.1, and denormals flushed to
// zero (FTZ/DAZ) for the whole process — floor and sampler alike — because untrained weights
// cannot cancel the DDPM growth of the sample and their tiny Mish tails would otherwise be
// subnormal. Each run checks that its samples stay finite.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <random>
#include <vector>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "ltldiff/diffusion.hpp"
#include "ratio_reporter.hpp"

namespace {

using namespace ltldiff::diffusion;
using traj = Eigen::Matrix<float, 16, 8>;
using matrix = Eigen::MatrixXf;
constexpr std::size_t agents = 4;

struct reference_models {
  std::mt19937_64 rng{42};
  std::vector<denoiser<float>> pi;
  regressor<float> g;
  noise_schedule schedule = noise_schedule::squared_cosine(100);
  matrix z = matrix::Constant(128, 1, 0.1f), obs = matrix::Constant(32, agents, 0.5f);

  reference_models()
      : g(regressor_config{512, 128, 64, {256, 256}, ltldiff::nn::activation::mish, false}, rng) {
    for (std::size_t n = 0; n < agents; ++n)
      pi.emplace_back(
          denoiser_config{128, 128, 32, 64, {256, 256, 256}, ltldiff::nn::activation::mish}, rng);
    scale_output(g.network().mlp());
    for (auto& p : pi) scale_output(p.network().mlp());
  }
  static void scale_output(ltldiff::nn::mlp<float>& m) { m.weight(m.layers() - 1) *= 0.1f; }
  [[nodiscard]] std::array<const denoiser<float>*, agents> policies() const {
    return {&pi[0], &pi[1], &pi[2], &pi[3]};
  }
};

reference_models& models() {
  static reference_models m;
  return m;
}
// The same networks with bfloat16 weights for the products (docs/nn.md, "Half-width weights").
reference_models& half_models() {
  static reference_models m = [] {
    reference_models h = models();
    for (auto& p : h.pi) p.set_half_weights(true);
    h.g.set_half_weights(true);
    return h;
  }();
  return m;
}

void sample(benchmark::State& state, const reverse_plan& plan, Eigen::Index batch,
            bool half = false) {
  reference_models& m = half ? half_models() : models();
  const ltlmag_sampler<traj, agents> sampler(m.policies(), &m.g, plan);
  std::mt19937_64 rng(1);
  for (auto _ : state) {
    const matrix& x = sampler.sample(rng, batch, m.z, m.obs);
    benchmark::DoNotOptimize(x.data());
    if (!x.allFinite()) state.SkipWithError("samples are not finite");
  }
  state.SetItemsProcessed(state.iterations() * batch);
  state.counters["samples_per_s"] =
      benchmark::Counter(double(batch), benchmark::Counter::kIsIterationInvariantRate);
}

// The floor: per step, per agent the denoiser's four products, then the regressor's three,
// on buffers of the right shapes — nothing else, with Eigen's product. `factored` uses the
// first-layer shapes the sampler actually multiplies each step (W_x only: 256 × 128 and
// 256 × 512); `kernel` multiplies those with the networks' own weight product
// (nn/detail/gemm.hpp), the floor of what the sampler does now.
void floor_products(benchmark::State& state, std::size_t steps, bool factored, Eigen::Index batch,
                    bool kernel = false) {
  reference_models& m = models();
  struct product {
    Eigen::Map<const matrix> w;
    matrix in, out;
  };
  std::vector<product> chain;
  auto add = [&](const ltldiff::nn::mlp<float>& net, Eigen::Index first_cols) {
    for (std::size_t l = 0; l < net.layers(); ++l) {
      const auto w = net.weight(l);
      const Eigen::Index cols = l == 0 && factored ? first_cols : w.cols();
      chain.push_back({Eigen::Map<const matrix>(w.data(), w.rows(), cols),
                       matrix::Constant(cols, batch, 0.01f), matrix(w.rows(), batch)});
    }
  };
  for (const auto& p : m.pi) add(p.network().mlp(), 128);
  add(m.g.network().mlp(), 512);
  for (auto _ : state) {
    for (std::size_t s = 0; s < steps; ++s)
      for (product& p : chain)
        if (kernel)
          ltldiff::nn::detail::weight_product(p.w.data(), p.w.rows(), p.w.rows(), p.w.cols(),
                                              p.in.data(), p.in.rows(), batch, p.out.data(),
                                              p.out.rows(), nullptr);
        else
          p.out.noalias() = p.w * p.in;
    benchmark::DoNotOptimize(chain.back().out.data());
  }
  state.SetItemsProcessed(state.iterations() * batch);
  state.counters["samples_per_s"] =
      benchmark::Counter(double(batch), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ref_ddpm_b1(benchmark::State& s) {
  sample(s, ddpm_plan(models().schedule), 1);
}
void BM_ref_ddpm_b64(benchmark::State& s) {
  sample(s, ddpm_plan(models().schedule), 64);
}
void BM_ref_ddim10_b1(benchmark::State& s) {
  sample(s, ddim_plan(models().schedule, 10), 1);
}
void BM_ref_ddpm_b1_bf16(benchmark::State& s) {
  sample(s, ddpm_plan(models().schedule), 1, true);
}
void BM_ref_ddim10_b1_bf16(benchmark::State& s) {
  sample(s, ddim_plan(models().schedule, 10), 1, true);
}
void BM_ref_floor_b1(benchmark::State& s) {
  floor_products(s, 100, false, 1);
}
void BM_ref_floor_b64(benchmark::State& s) {
  floor_products(s, 100, false, 64);
}
void BM_ref_floor_ddim10_b1(benchmark::State& s) {
  floor_products(s, 10, false, 1);
}
void BM_ref_floor_factored_b1(benchmark::State& s) {
  floor_products(s, 100, true, 1);
}
void BM_ref_floor_factored_b64(benchmark::State& s) {
  floor_products(s, 100, true, 64);
}
void BM_ref_floor_factored_ddim10_b1(benchmark::State& s) {
  floor_products(s, 10, true, 1);
}
void BM_ref_floor_kernel_b64(benchmark::State& s) {
  floor_products(s, 100, true, 64, true);
}

}  // namespace

BENCHMARK(BM_ref_floor_b1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_floor_factored_b1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_ddpm_b1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_floor_b64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_floor_factored_b64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_floor_kernel_b64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_ddpm_b64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_floor_ddim10_b1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_floor_factored_ddim10_b1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_ddim10_b1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_ddpm_b1_bf16)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ref_ddim10_b1_bf16)->Unit(benchmark::kMillisecond);

namespace {

void print_ratios(const ltldiff::bench::ratio_reporter& r) {
  auto ms = [&](const char* name) {
    const auto* x = r.find(name);
    return x ? x->seconds_per_iteration * 1e3 : 0.0;
  };
  std::printf("\nreference LTLMAG sampling (4 agents, 128 numbers each, float, one thread)\n");
  const char* rows[][3] = {{"DDPM-100, batch 1", "BM_ref_ddpm_b1", "BM_ref_floor_b1"},
                           {"DDPM-100, batch 64", "BM_ref_ddpm_b64", "BM_ref_floor_b64"},
                           {"DDIM-10, batch 1", "BM_ref_ddim10_b1", "BM_ref_floor_ddim10_b1"}};
  const char* factored[] = {"BM_ref_floor_factored_b1", "BM_ref_floor_factored_b64",
                            "BM_ref_floor_factored_ddim10_b1"};
  for (int i = 0; i < 3; ++i) {
    const double t = ms(rows[i][1]), f = ms(rows[i][2]), ff = ms(factored[i]);
    if (t == 0 || f == 0) continue;
    std::printf("  %-20s %8.3f ms   %.2fx the floor (target <= 1.2)   %.2fx the factored floor\n",
                rows[i][0], t, t / f, ff > 0 ? t / ff : 0.0);
  }
  if (const double t = ms("BM_ref_ddpm_b64"); t > 0) {
    std::printf("  batch 64: %.0f joint samples/s (target >= 450)", 64e3 / t);
    if (const double k = ms("BM_ref_floor_kernel_b64"), f = ms("BM_ref_floor_factored_b64"); k > 0)
      std::printf(
          "; %.2fx the weight kernel's factored floor (kernel %s, %.2fx faster than "
          "Eigen's products)",
          t / k, ltldiff::nn::detail::weight_kernel(), f / k);
    std::printf("\n");
  }
  if (const double t = ms("BM_ref_ddim10_b1"); t > 0)
    std::printf("  DDIM-10 at batch 1: %.3f ms (target <= 2)\n", t);
  std::printf("bfloat16 weights (kernel: %s)\n", ltldiff::nn::detail::bf16_kernel());
  if (const double t = ms("BM_ref_ddpm_b1_bf16"), f = ms("BM_ref_ddpm_b1"); t > 0 && f > 0)
    std::printf("  DDPM-100, batch 1     %8.3f ms   %.2fx float (target <= 11 ms)\n", t, t / f);
  if (const double t = ms("BM_ref_ddim10_b1_bf16"), f = ms("BM_ref_ddim10_b1"); t > 0 && f > 0)
    std::printf("  DDIM-10, batch 1      %8.3f ms   %.2fx float\n", t, t / f);
}

}  // namespace

int main(int argc, char** argv) {
#if defined(__SSE__)
  _mm_setcsr(_mm_getcsr() | 0x8040);  // FTZ | DAZ: see the header comment
#endif
  return ltldiff::bench::run_with_ratios(argc, argv, print_ratios);
}

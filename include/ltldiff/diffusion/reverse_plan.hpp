// ltldiff/diffusion/reverse_plan.hpp — the reverse process as a list of affine updates
// x ← c_x · x + c_ε · ε̂(x, t) + σ · z, z ~ N(0, I). DDPM and DDIM (any step count, any η) are
// both of this form, so one sampler loop runs either. Derivations: docs/diffusion.md.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ltldiff/diffusion/schedule.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::diffusion {

struct reverse_step {
  std::size_t t;     // the model is evaluated at this step
  double c_x;        // coefficient of the current sample
  double c_eps;      // coefficient of the predicted noise
  double sigma;      // standard deviation of the fresh noise (0: deterministic)
  double alpha_bar;  // ᾱ_t, for samplers that clip the implied x̂₀
};

enum class ddpm_variance : std::uint8_t {
  beta,       // σ_t² = β_t — the paper's Algorithm 1
  posterior,  // σ_t² = β̃_t = β_t (1 − ᾱ_{t−1}) / (1 − ᾱ_t), the true posterior's
};

// Invariant: steps run from the noisiest (first) to the last, t strictly decreasing; the last
// step produces the clean sample (ᾱ after it is 1) — at t = 0 except for trailing DDIM.
struct reverse_plan {
  std::vector<reverse_step> steps;
  [[nodiscard]] std::size_t size() const noexcept { return steps.size(); }
  [[nodiscard]] std::vector<std::size_t> timesteps() const {
    std::vector<std::size_t> t;
    for (const reverse_step& s : steps) t.push_back(s.t);
    return t;
  }
};

// Ancestral DDPM (Ho et al. 2020, Alg. 2): x_{t−1} = (x_t − β_t / sqrt(1 − ᾱ_t) ε̂) / sqrt(α_t)
// + σ_t z, with no noise added at the last step.
[[nodiscard]] inline reverse_plan ddpm_plan(const noise_schedule& s,
                                            ddpm_variance v = ddpm_variance::beta) {
  reverse_plan p;
  for (std::size_t t = s.steps(); t-- > 0;) {
    const double a = s.alpha(t), ab = s.alpha_bar(t), b = s.beta(t);
    const double var = v == ddpm_variance::beta ? b : b * (1 - s.alpha_bar_before(t)) / (1 - ab);
    p.steps.push_back({t, 1 / std::sqrt(a), -b / (std::sqrt(a) * std::sqrt(1 - ab)),
                       t == 0 ? 0.0 : std::sqrt(var), ab});
  }
  return p;
}

// Which steps a few-step sampler visits.
enum class spacing : std::uint8_t {
  // t_k = ⌊k T / count⌋: t = 0 is always visited (the DDIM paper's choice). The default:
  // under the squared-cosine schedule the last β is clipped to 0.999, so ᾱ_{T−1} is tiny
  // (2.4e-7 at T = 100), and x̂₀ = (x − sqrt(1 − ᾱ) ε̂) / sqrt(ᾱ) at t = T − 1 multiplies the
  // model's error by 1 / sqrt(ᾱ_{T−1}) (about 2000 at T = 100).
  leading,
  // t_k = ⌈(k + 1) T / count⌉ − 1: the noisiest step T − 1 is always visited; for schedules
  // whose ᾱ_{T−1} is not tiny.
  trailing,
};

// DDIM (Song et al. 2021) over `count` steps. η = 0: deterministic; η = 1 with count = T:
// ancestral DDPM with the posterior variance.
[[nodiscard]] inline reverse_plan ddim_plan(const noise_schedule& s, std::size_t count,
                                            double eta = 0.0, spacing at = spacing::leading) {
  const std::size_t T = s.steps();
  if (count == 0 || count > T)
    throw error::create("ddim: " + std::to_string(count) + " steps requested, the schedule has " +
                        std::to_string(T));
  // η > 1 would need sqrt(1 − ᾱ_prev − σ²) of a negative number.
  if (!(eta >= 0 && eta <= 1)) throw error::create("ddim: eta must be in [0, 1]");
  std::vector<std::size_t> ts;
  for (std::size_t k = 0; k < count; ++k)
    ts.push_back(at == spacing::trailing ? ((k + 1) * T + count - 1) / count - 1 : k * T / count);
  reverse_plan p;
  for (std::size_t k = count; k-- > 0;) {
    const std::size_t t = ts[k];
    const double ab = s.alpha_bar(t), prev = k == 0 ? 1.0 : s.alpha_bar(ts[k - 1]);
    const double sigma = eta * std::sqrt((1 - prev) / (1 - ab) * (1 - ab / prev));
    // x_prev = sqrt(ᾱ_prev) x̂_0 + sqrt(1 − ᾱ_prev − σ²) ε̂ + σ z, x̂_0 = (x − sqrt(1 − ᾱ) ε̂) /
    // sqrt(ᾱ)
    const double c_x = std::sqrt(prev / ab);
    const double c_eps = std::sqrt(std::max(0.0, 1 - prev - sigma * sigma)) -
                         std::sqrt(prev) * std::sqrt(1 - ab) / std::sqrt(ab);
    p.steps.push_back({t, c_x, c_eps, sigma, ab});
  }
  return p;
}

}  // namespace ltldiff::diffusion

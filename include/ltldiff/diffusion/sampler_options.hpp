// ltldiff/diffusion/sampler_options.hpp — the settings of an LTLMAG sampling run: the guidance
// schedule ξ_k and the optional clipping of the implied clean trajectory.
#pragma once

#include <cstddef>

namespace ltldiff::diffusion {

// ξ_k: linear from start·ξ at the noisiest step (k = 0) to end·ξ at the last (paper: ξ = 0.1,
// 2ξ down to 0.1ξ).
struct guidance_schedule {
  double xi = 0.1;
  double start = 2.0;
  double end = 0.1;
  [[nodiscard]] double at(std::size_t k, std::size_t count) const noexcept {
    if (count <= 1) return xi * start;
    return xi * (start + (end - start) * double(k) / double(count - 1));
  }
};

struct sampler_options {
  guidance_schedule guidance{};
  // > 0: clip the clean trajectory each step implies, x̂₀ = (x − sqrt(1 − ᾱ) ε̂) / sqrt(ᾱ), to
  // [−c, c] and use the noise consistent with it (diffusers' clip_sample). For data known to
  // lie in a box; it keeps a poor ε̂ at the noisiest steps from throwing samples far out.
  // 0 (the default) or less: no clipping.
  double clip_sample = 0;
};

}  // namespace ltldiff::diffusion

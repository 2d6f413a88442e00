// ltldiff/arm/modulation.hpp — the rule from a formula's embedding z_φ to a segment's motion
// parameters (joint speed scale and time-scaling smoothness), and the per-demonstration jitter
// on top (docs/demonstrations.md, "Modulation").
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <random>
#include <span>

#include "ltldiff/arm/detail/uniform.hpp"
#include "ltldiff/arm/script.hpp"

namespace ltldiff::arm {

struct motion_parameters {
  double speed_scale = 1;         // times script_options' joint_speed (0.9 rad/s)
  double smoothness = 0;          // script_options::smoothness
  double approach_scale = 1;      // script_options::approach_scale
  double placement_fraction = 0;  // script_options::placement_fraction
};

// Weights of the paper's operator one-hots (order F G X U & | -> !) in the caution score:
// obligations that must hold throughout (G), waits (U) and negations count toward care,
// eventualities (F) and next steps (X) toward pace.
inline constexpr std::array<double, 8> caution_weights{-1.0, 1.0, -0.5, 1.5, 0, 0, 0, 0.5};

// The caution score of an embedding: Σ_l 2^−l · ⟨caution_weights, z[8l .. 8l + 8)⟩ over the
// 8-entry blocks of z_φ (block l holds the operator one-hots of the AST's level l, averaged over
// its nodes, mixed with the leaves' proposition one-hots further down).
[[nodiscard]] inline double caution(std::span<const double> z) noexcept {
  double c = 0, level = 1;
  for (std::size_t block = 0; block + 8 <= z.size(); block += 8, level /= 2)
    for (std::size_t k = 0; k < 8; ++k) c += level * caution_weights[k] * z[block + k];
  return c;
}

// A conjunction of invariants G(...) scores 0.5 (the root's & counts 0, its children's G's
// 0.5 · 1); the rule measures a formula's caution from there.
inline constexpr double caution_centre = 0.5, caution_gain = 6;

// The modulation rule for one segment. A segment whose milestones set none of the formula's
// propositions (an approach no proposition sees) keeps the nominal parameters; the others,
// with t = tanh(6 · (caution(z) − 0.5)) ∈ (−1, 1) — the more waits (U), invariants and
// negations beside the eventualities, the larger:
//   speed 1 − 0.25·t times the nominal, smoothness 0.5 + 0.5·t (slower and smoother),
//   approach clearances 1 + 0.15·(1 + t) times the scripted ones (from higher up, never lower),
//   placements 0.125·(1 − t) of their tolerance off-centre toward the placing arm (cautious
//   formulas place at the centre, eventuality-heavy ones up to a quarter of the way out).
[[nodiscard]] inline motion_parameters modulate(std::span<const double> z,
                                                bool touches_formula) noexcept {
  if (!touches_formula) return {};
  const double t = std::tanh(caution_gain * (caution(z) - caution_centre));
  return {1 - 0.25 * t, 0.5 + 0.5 * t, 1 + 0.15 * (1 + t), 0.125 * (1 - t)};
}

// Per-demonstration variability: a speed factor U[0.92, 1.08) and a smoothness offset
// U[−0.1, 0.1), drawn once per attempt and applied to every segment's parameters.
struct jitter {
  double speed_factor = 1, smoothness_offset = 0;
};

[[nodiscard]] inline jitter draw_jitter(std::mt19937_64& engine) {
  jitter j;
  j.speed_factor = 0.92 + 0.16 * detail::unit_draw(engine);
  j.smoothness_offset = -0.1 + 0.2 * detail::unit_draw(engine);
  return j;
}

// The parameters with the jitter applied, kept within [0.7, 1.3] and [0, 1].
[[nodiscard]] inline motion_parameters jittered(motion_parameters p, const jitter& j) {
  p.speed_scale = std::clamp(p.speed_scale * j.speed_factor, 0.7, 1.3);
  p.smoothness = std::clamp(p.smoothness + j.smoothness_offset, 0.0, 1.0);
  return p;
}

// The executor options of a segment with these parameters.
[[nodiscard]] inline script_options with_parameters(script_options o, const motion_parameters& p) {
  o.joint_speed *= p.speed_scale;
  o.smoothness = p.smoothness;
  o.approach_scale = p.approach_scale;
  o.placement_fraction = p.placement_fraction;
  return o;
}

}  // namespace ltldiff::arm

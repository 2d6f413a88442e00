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
  double speed_scale = 1;  // times script_options' joint_speed (0.9 rad/s)
  double smoothness = 0;   // script_options::smoothness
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
// propositions (a retreat, say) keeps the nominal parameters; the others move at 1 − 0.25·t
// times the nominal speed with smoothness 0.5 + 0.5·t, t = tanh(6 · (caution(z) − 0.5)): the
// more waits (U), invariants and negations beside the eventualities, the slower and smoother.
[[nodiscard]] inline motion_parameters modulate(std::span<const double> z,
                                                bool touches_formula) noexcept {
  if (!touches_formula) return {};
  const double t = std::tanh(caution_gain * (caution(z) - caution_centre));
  return {1 - 0.25 * t, 0.5 + 0.5 * t};
}

// Per-demonstration variability drawn from `engine`: speed × U[0.92, 1.08), smoothness
// + U[−0.1, 0.1), kept within [0.7, 1.3] and [0, 1].
[[nodiscard]] inline motion_parameters jittered(motion_parameters p, std::mt19937_64& engine) {
  p.speed_scale *= 0.92 + 0.16 * detail::unit_draw(engine);
  p.smoothness += -0.1 + 0.2 * detail::unit_draw(engine);
  p.speed_scale = std::clamp(p.speed_scale, 0.7, 1.3);
  p.smoothness = std::clamp(p.smoothness, 0.0, 1.0);
  return p;
}

// The executor options of a segment with these parameters.
[[nodiscard]] inline script_options with_parameters(script_options o, const motion_parameters& p) {
  o.joint_speed *= p.speed_scale;
  o.smoothness = p.smoothness;
  return o;
}

}  // namespace ltldiff::arm

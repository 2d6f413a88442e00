// ltldiff/diffusion/satisfaction.hpp — how well a joint trajectory satisfies an LTLf formula
// through differentiable predicates: the smooth robustness, its gradient with respect to the
// whole joint trajectory (the regressor's target g*), and the exact verdict.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/robustness.hpp"
#include "ltldiff/nn/constants.hpp"
#include "ltldiff/trajectory/predicates.hpp"
#include "ltldiff/trajectory/traits.hpp"

namespace ltldiff::diffusion {

template <class Scalar>
struct satisfaction_options {
  Scalar temperature = Scalar(0.05);  // of the smooth robustness (docs/robustness.md)
  Scalar bottom = Scalar(-10);        // a finite value of `false`, so gradients exist
};

// Invariant: one predicate per name, the formula's atoms all among them (checked on first use
// by the robustness evaluator, which names a missing one).
template <class Scalar = float>
class satisfaction {
 public:
  template <class Atom>
  satisfaction(const ltlf::basic_formula_store<Atom>& store, ltlf::formula f,
               std::vector<trajectory::predicate<Scalar>> predicates,
               trajectory::joint_layout layout, satisfaction_options<Scalar> options = {})
      : smooth_(store, f),
        exact_(store, f),
        predicates_(std::move(predicates)),
        layout_(layout),
        options_(options) {
    for (const auto& p : predicates_) {
      if (std::find(names_.begin(), names_.end(), p.name) != names_.end())
        throw error::create("satisfaction: two predicates are named '" + p.name + "'");
      names_.push_back(p.name);
    }
  }

  [[nodiscard]] const trajectory::joint_layout& layout() const noexcept { return layout_; }
  [[nodiscard]] const std::vector<std::string>& names() const noexcept { return names_; }

  // The H × P predicate table of a joint trajectory (row-major).
  [[nodiscard]] const std::vector<Scalar>& signals(std::span<const Scalar> joint) {
    check(joint.size());
    const std::size_t H = layout_.horizon, P = predicates_.size();
    table_.resize(H * P);
    for (std::size_t h = 0; h < H; ++h)
      for (std::size_t p = 0; p < P; ++p)
        table_[h * P + p] = predicates_[p].value(joint, h, 0, nullptr);
    return table_;
  }

  // The exact verdict: robustness > 0 (min/max semantics, false = −∞; the sign trace of the
  // predicates satisfies φ).
  [[nodiscard]] bool satisfied(std::span<const Scalar> joint) {
    (void)signals(joint);
    return exact_.value(view()) > 0;
  }

  // Smooth robustness; ∂ρ/∂joint written to grad (joint.size() entries).
  Scalar gradient(std::span<const Scalar> joint, std::span<Scalar> grad) {
    (void)signals(joint);
    if (grad.size() != joint.size())
      throw dimension_error::create("satisfaction", "gradient entries (the trajectory's)",
                                    joint.size(), grad.size());
    seeds_.resize(table_.size());
    robustness_options<Scalar> o;
    o.temperature = options_.temperature;
    o.bottom = options_.bottom;
    const Scalar rho = smooth_.gradient(view(), seeds_.data(), o);
    std::fill(grad.begin(), grad.end(), Scalar(0));
    const std::size_t P = predicates_.size();
    for (std::size_t h = 0; h < layout_.horizon; ++h)
      for (std::size_t p = 0; p < P; ++p)
        if (const Scalar s = seeds_[h * P + p]; s != 0)
          (void)predicates_[p].value(joint, h, s, grad.data());
    return rho;
  }

  // The regressor's target: ∇ρ / ‖∇ρ‖ (0 where the gradient vanishes). Returns ρ.
  Scalar target(std::span<const Scalar> joint, std::span<Scalar> g) {
    const Scalar rho = gradient(joint, g);
    Scalar sq = 0;
    for (Scalar v : g) sq += v * v;
    const Scalar n = std::sqrt(sq);
    if (n > nn::constants<Scalar>::tiny_norm)
      for (Scalar& v : g) v /= n;
    else
      std::fill(g.begin(), g.end(), Scalar(0));
    return rho;
  }

 private:
  template <class S>
  using robustness_options = ltlf::robustness_options<S>;
  [[nodiscard]] ltlf::signal_view<Scalar> view() const noexcept {
    return ltlf::signal_view<Scalar>::row_major(table_.data(), layout_.horizon, names_);
  }
  void check(std::size_t n) const {
    if (n != layout_.size())
      throw dimension_error::create("satisfaction", "joint trajectory entries (the layout's)",
                                    layout_.size(), n);
  }

  ltlf::robustness_evaluator<Scalar> smooth_, exact_;
  std::vector<trajectory::predicate<Scalar>> predicates_;
  std::vector<std::string> names_;
  trajectory::joint_layout layout_;
  satisfaction_options<Scalar> options_;
  std::vector<Scalar> table_, seeds_;
};

}  // namespace ltldiff::diffusion

// ltldiff/diffusion/ltlmag.hpp — LTLMAG (the paper's Algorithm 1): per reverse step, each agent
// denoises its own trajectory with its own policy π_θ; the per-agent results are concatenated
// and moved by ξ_k · g_φ(τ_all, z_φ, t), the regressor evaluated on the joint trajectory
// before the step. One sampler runs all of the paper's methods (see `method`).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/diffusion/denoiser.hpp"
#include "ltldiff/diffusion/regressor.hpp"
#include "ltldiff/diffusion/reverse_plan.hpp"
#include "ltldiff/diffusion/trajectory.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/nn/random.hpp"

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

enum class method : std::uint8_t {
  base,                // unconditioned π, no guidance
  ltldog_r,            // unconditioned π + g_φ
  ltldiff,             // LTLf-conditioned π + g_φ
  ltldiff_unguided,    // LTLf-conditioned π, no guidance (ablation)
};

[[nodiscard]] constexpr std::string_view to_string(method m) noexcept {
  switch (m) {
    case method::base: return "Base";
    case method::ltldog_r: return "LTLDoG-R";
    case method::ltldiff: return "LTLDiff";
    case method::ltldiff_unguided: return "LTLDiff w/o guidance";
  }
  return "?";
}

// Invariant: every policy denoises trajectories of trajectory_traits<Traj>::size scalars; the
// regressor, if any, reads and writes joint trajectories of agents() of them. The sampler
// holds pointers: the networks must outlive it.
template <trajectory_like Traj, std::size_t N = dynamic>
class ltlmag_sampler {
 public:
  using traits = trajectory_traits<Traj>;
  using scalar = typename traits::scalar;
  using matrix = Eigen::Matrix<scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using policies = std::conditional_t<N == dynamic, std::vector<const denoiser<scalar>*>,
                                      std::array<const denoiser<scalar>*, N == dynamic ? 1 : N>>;
  static constexpr auto size = static_cast<Eigen::Index>(traits::size);

  ltlmag_sampler(policies pi, const regressor<scalar>* g, reverse_plan plan,
                 guidance_schedule xi = {})
      : pi_(std::move(pi)), g_(g), plan_(std::move(plan)), xi_(xi), ws_(pi_.size()) {
    if (pi_.empty()) throw error("ltlmag: no agents");
    if (plan_.size() == 0) throw error("ltlmag: the reverse plan has no steps");
    for (std::size_t n = 0; n < pi_.size(); ++n) {
      if (pi_[n] == nullptr) throw error("ltlmag: agent " + std::to_string(n) + " has no policy");
      if (pi_[n]->config().trajectory_size != traits::size)
        throw dimension_error("ltlmag: agent " + std::to_string(n) + "'s policy denoises " +
                                  std::to_string(pi_[n]->config().trajectory_size) +
                                  " numbers, the trajectory type has " +
                                  std::to_string(traits::size),
                              traits::size, pi_[n]->config().trajectory_size);
      if (pi_[n]->conditioned() != pi_[0]->conditioned() ||
          pi_[n]->config().embedding_size != pi_[0]->config().embedding_size ||
          pi_[n]->config().observation_size != pi_[0]->config().observation_size)
        throw error(std::string("ltlmag: agents 0 and ")
                        .append(std::to_string(n))
                        .append(" disagree on their conditioning (embedding or observation size)"));
    }
    if (g_ != nullptr && g_->config().joint_size != joint_size())
      throw dimension_error("ltlmag: the regressor reads " +
                                std::to_string(g_->config().joint_size) +
                                " numbers, the joint trajectory has " + std::to_string(joint_size()),
                            joint_size(), g_->config().joint_size);
  }

  [[nodiscard]] std::size_t agents() const noexcept { return pi_.size(); }
  [[nodiscard]] std::size_t joint_size() const noexcept { return pi_.size() * traits::size; }
  [[nodiscard]] const reverse_plan& plan() const noexcept { return plan_; }
  [[nodiscard]] guidance_schedule& guidance() noexcept { return xi_; }
  // > 0: clip the clean trajectory each step implies, x̂₀ = (x − sqrt(1 − ᾱ) ε̂) / sqrt(ᾱ), to
  // [−c, c] and use the noise consistent with it (diffusers' clip_sample). For data known to
  // lie in a box; it keeps a poor ε̂ at the noisiest steps from throwing samples far out.
  // 0 (the default): no clipping.
  [[nodiscard]] double& clip_sample() noexcept { return clip_; }
  [[nodiscard]] method kind() const noexcept {
    const bool c = pi_[0]->conditioned();
    if (g_ == nullptr) return c ? method::ltldiff_unguided : method::base;
    return c ? method::ltldiff : method::ltldog_r;
  }

  // `batch` joint samples as the columns of a joint_size × batch matrix (agent n in rows
  // n·size … (n+1)·size − 1). z: the formula embedding (one column; ignored by unconditioned
  // policies when no regressor is used); observations: one column per agent (0 rows if none).
  template <class Engine>
  const matrix& sample(Engine& engine, Eigen::Index batch, const Eigen::Ref<const matrix>& z,
                       const Eigen::Ref<const matrix>& observations) {
    prepare(batch, z, observations);
    const std::size_t K = plan_.size();
    noise_.fill(engine, x_);  // τ^N ~ N(0, I)
    for (std::size_t k = 0; k < K; ++k) {
      const reverse_step& s = plan_.steps[k];
      const matrix* g = g_ != nullptr ? &g_->network().forward_prepared(g_ws_, x_, k) : nullptr;
      for (std::size_t n = 0; n < pi_.size(); ++n) {
        auto xn = x_.middleRows(static_cast<Eigen::Index>(n) * size, size);
        const matrix& raw = pi_[n]->network().forward_prepared(ws_[n], xn, k);
        const matrix& eps = clip_ > 0 ? clipped(s, xn, raw) : raw;
        xn = scalar(s.c_x) * xn + scalar(s.c_eps) * eps;
      }
      if (s.sigma > 0) {
        noise_.fill(engine, z_);
        x_ += scalar(s.sigma) * z_;
      }
      if (g != nullptr) x_ += scalar(xi_.at(k, K)) * g->topRows(x_.rows());
    }
    return x_;
  }

  // The same, unpacked into trajectory objects.
  template <class Engine>
  std::vector<joint_trajectory<Traj, N>> sample_trajectories(Engine& engine, Eigen::Index batch,
                                                             const Eigen::Ref<const matrix>& z,
                                                             const Eigen::Ref<const matrix>& obs) {
    return unpack(sample(engine, batch, z, obs), agents());
  }

  // Columns of a joint matrix as joint trajectories.
  [[nodiscard]] static std::vector<joint_trajectory<Traj, N>> unpack(
      const Eigen::Ref<const matrix>& joint, std::size_t agents) {
    if ((N != dynamic && agents != N) ||
        joint.rows() != static_cast<Eigen::Index>(agents) * size)
      throw dimension_error("ltlmag: cannot unpack " + std::to_string(joint.rows()) +
                                " rows as " + std::to_string(agents) + " agents of " +
                                std::to_string(size) + " numbers",
                            agents * traits::size, static_cast<std::size_t>(joint.rows()));
    std::vector<joint_trajectory<Traj, N>> out(static_cast<std::size_t>(joint.cols()));
    for (Eigen::Index j = 0; j < joint.cols(); ++j) {
      auto& o = out[static_cast<std::size_t>(j)];
      if constexpr (N == dynamic) o.resize(agents);
      for (std::size_t n = 0; n < agents; ++n)
        traits::view(o[n]) = joint.col(j).segment(static_cast<Eigen::Index>(n) * size, size);
    }
    return out;
  }

 private:
  // eps_ ← the noise that makes x̂₀ = clamp((x − sqrt(1 − ᾱ) ε̂) / sqrt(ᾱ), ±clip).
  template <class X>
  const matrix& clipped(const reverse_step& s, const X& x, const matrix& eps) {
    const auto a = scalar(std::sqrt(s.alpha_bar)), b = scalar(std::sqrt(1 - s.alpha_bar));
    const auto c = scalar(clip_);
    eps_ = (x.array() - a * ((x.array() - b * eps.array()) / a).min(c).max(-c)) / b;
    return eps_;
  }

  void prepare(Eigen::Index batch, const Eigen::Ref<const matrix>& z,
               const Eigen::Ref<const matrix>& obs) {
    if (batch <= 0) throw error("ltlmag: the batch must have at least one sample");
    const std::vector<std::size_t> steps = plan_.timesteps();
    const std::size_t obs_size = pi_[0]->config().observation_size;
    if (obs_size > 0 && (static_cast<std::size_t>(obs.rows()) != obs_size ||
                         static_cast<std::size_t>(obs.cols()) != pi_.size()))
      throw dimension_error("ltlmag: observations are " + std::to_string(obs.rows()) + "×" +
                                std::to_string(obs.cols()) + ", expected " +
                                std::to_string(obs_size) + "×" + std::to_string(pi_.size()) +
                                " (one column per agent)",
                            obs_size, static_cast<std::size_t>(obs.rows()));
    const matrix none(0, 1);
    for (std::size_t n = 0; n < pi_.size(); ++n) {
      const denoiser<scalar>& p = *pi_[n];
      const matrix o = obs_size > 0 ? matrix(obs.col(static_cast<Eigen::Index>(n))) : none;
      p.network().prepare(ws_[n], p.condition(p.conditioned() ? matrix(z) : none, o), steps);
    }
    if (g_ != nullptr) g_->network().prepare(g_ws_, z, steps);
    x_.resize(static_cast<Eigen::Index>(joint_size()), batch);
    z_.resize(x_.rows(), batch);
  }

  policies pi_;
  const regressor<scalar>* g_;
  reverse_plan plan_;
  guidance_schedule xi_;
  double clip_ = 0;
  std::vector<typename conditioned_network<scalar>::workspace> ws_;
  typename conditioned_network<scalar>::workspace g_ws_;
  matrix x_, z_, eps_;
  nn::normal_generator<scalar> noise_;
};

}  // namespace ltldiff::diffusion

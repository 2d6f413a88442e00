// ltldiff/diffusion/detail/ltlmag_core.hpp — the LTLMAG sampler with sizes as data: templated
// on the scalar only, so every trajectory type and agent count of one scalar shares one copy of
// the sampling code (ltlmag_sampler<Traj, N> is a typed façade over it).
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/diffusion/denoiser.hpp"
#include "ltldiff/diffusion/ltlmag_state.hpp"
#include "ltldiff/diffusion/regressor.hpp"
#include "ltldiff/diffusion/reverse_plan.hpp"
#include "ltldiff/diffusion/sampler_options.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::diffusion::detail {

// Invariant: every policy denoises trajectories of `size` scalars; the regressor, if any, reads
// and writes joint trajectories of agents() · size. Holds pointers: the networks must outlive it.
template <class Scalar>
class ltlmag_core {
 public:
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using state = ltlmag_state<Scalar>;

  ltlmag_core(std::vector<const denoiser<Scalar>*> pi, const regressor<Scalar>* g,
              reverse_plan plan, sampler_options options, std::size_t size)
      : pi_(std::move(pi)),
        g_(g),
        plan_(std::move(plan)),
        timesteps_(plan_.timesteps()),
        options_(options),
        size_(size) {
    if (pi_.empty()) throw error::create("ltlmag: no agents");
    if (plan_.size() == 0) throw error::create("ltlmag: the reverse plan has no steps");
    for (std::size_t n = 0; n < pi_.size(); ++n) {
      if (pi_[n] == nullptr)
        throw error::create("ltlmag: agent " + std::to_string(n) + " has no policy");
      if (pi_[n]->config().trajectory_size != size_)
        throw dimension_error::create(
            "ltlmag", "agent " + std::to_string(n) + "'s policy's trajectory size (the type's)",
            size_, pi_[n]->config().trajectory_size);
      if (pi_[n]->conditioned() != pi_[0]->conditioned() ||
          pi_[n]->config().embedding_size != pi_[0]->config().embedding_size ||
          pi_[n]->config().observation_size != pi_[0]->config().observation_size)
        throw error::create(
            std::string("ltlmag: agents 0 and ")
                .append(std::to_string(n))
                .append(" disagree on their conditioning (embedding or observation size)"));
    }
    if (g_ != nullptr && g_->config().joint_size != joint_size())
      throw dimension_error::create("ltlmag",
                                    "the regressor's joint size (agents × trajectory size)",
                                    joint_size(), g_->config().joint_size);
  }

  [[nodiscard]] std::size_t agents() const noexcept { return pi_.size(); }
  [[nodiscard]] std::size_t joint_size() const noexcept { return pi_.size() * size_; }
  [[nodiscard]] const reverse_plan& plan() const noexcept { return plan_; }
  [[nodiscard]] const sampler_options& options() const noexcept { return options_; }
  void set_options(const sampler_options& o) noexcept { options_ = o; }
  [[nodiscard]] bool conditioned() const noexcept { return pi_[0]->conditioned(); }
  [[nodiscard]] bool guided() const noexcept { return g_ != nullptr; }

  // The networks prepared for one run; x left uninitialised (the caller draws τ^K into it).
  // Observations (0 rows when the policies take none), with o = observation_size, A = agents:
  //   A·o × batch  one column per sample, agent n's observation in rows n·o … (n+1)·o − 1;
  //   A·o × 1      the same column for every sample;
  //   o × A        one column per agent, shared by the batch (the form before per-sample
  //                observations; for A = 1 it is the previous case).
  // guide: the regressor's condition (its embedding rows × 1 or × batch) where it differs from
  // the policies' z (a regressor that also reads the world state); 0 columns: z.
  [[nodiscard]] state prepare(Eigen::Index batch, const Eigen::Ref<const matrix>& z,
                              const Eigen::Ref<const matrix>& obs,
                              const Eigen::Ref<const matrix>& guide = matrix(0, 0)) const {
    if (batch <= 0) throw error::create("ltlmag: the batch must have at least one sample");
    const std::vector<std::size_t>& steps = timesteps_;
    const auto o = static_cast<Eigen::Index>(pi_[0]->config().observation_size);
    const auto A = static_cast<Eigen::Index>(pi_.size());
    const bool joint_form = obs.rows() == A * o && (obs.cols() == 1 || obs.cols() == batch);
    const bool agent_form = obs.rows() == o && obs.cols() == A;
    if (o > 0 && !joint_form && !agent_form)
      throw dimension_error::create(
          "ltlmag",
          "observations (agents·observation_size × batch, or × 1 for all samples; or "
          "observation_size × agents)",
          {A * o, batch}, {obs.rows(), obs.cols()});
    // z is read by conditioned policies and by the regressor: one column, or one per sample.
    const bool own_guide = guide.cols() > 0;
    if (guided() && own_guide && guide.cols() != 1 && guide.cols() != batch)
      throw dimension_error::create(
          "ltlmag", "regressor condition columns (1 for all samples, or 1 per sample)", batch,
          guide.cols());
    if ((conditioned() || (guided() && !own_guide)) && z.cols() != 1 && z.cols() != batch)
      throw dimension_error::create(
          "ltlmag", "embedding columns (1 for all samples, or 1 per sample)", batch, z.cols());
    state s;
    s.networks_ = networks();
    s.timesteps_ = steps;
    s.options_ = options_;
    s.ws_.resize(pi_.size());
    const matrix none(0, 1);
    for (std::size_t n = 0; n < pi_.size(); ++n) {
      const denoiser<Scalar>& p = *pi_[n];
      const auto at = static_cast<Eigen::Index>(n);
      const matrix on = o == 0       ? none
                        : joint_form ? matrix(obs.middleRows(at * o, o))
                                     : matrix(obs.col(at));
      p.network().prepare(s.ws_[n], p.condition(p.conditioned() ? matrix(z) : none, on), steps);
    }
    if (g_ != nullptr) g_->network().prepare(s.g_ws_, own_guide ? guide : z, steps);
    s.x_.resize(static_cast<Eigen::Index>(joint_size()), batch);
    return s;
  }

  // Reverse step k up to its noise: the regressor's output at the joint samples before the step
  // (kept in the state's workspace), then each agent's update x ← c_x x + c_ε ε̂.
  void denoise(state& s) const {
    check_running(s, "step");
    const reverse_step& r = plan_.steps[s.k_];
    s.g_out_ = g_ != nullptr ? &g_->network().forward_prepared(s.g_ws_, s.x_, s.k_) : nullptr;
    const auto size = static_cast<Eigen::Index>(size_);
    for (std::size_t n = 0; n < pi_.size(); ++n) {
      auto xn = s.x_.middleRows(static_cast<Eigen::Index>(n) * size, size);
      const matrix& raw = pi_[n]->network().forward_prepared(s.ws_[n], xn, s.k_);
      const matrix& eps = s.options_.clip_sample > 0 ? clipped(s, r, xn, raw) : raw;
      xn = Scalar(r.c_x) * xn + Scalar(r.c_eps) * eps;
    }
  }
  // The noise scale of the step under way (after denoise(), which checked the state).
  [[nodiscard]] double sigma(const state& s) const noexcept {
    assert(s.k_ < plan_.size());
    return plan_.steps[s.k_].sigma;
  }
  // The step's noise, already drawn into s.z_, then the guidance; the step is done.
  void add_noise_and_guidance(state& s) const {
    const reverse_step& r = plan_.steps[s.k_];
    if (r.sigma > 0) s.x_ += Scalar(r.sigma) * s.z_;
    if (s.g_out_ != nullptr)
      s.x_ += Scalar(s.options_.guidance.at(s.k_, plan_.size())) * s.g_out_->topRows(s.x_.rows());
    s.g_out_ = nullptr;
    ++s.k_;
  }

  // Noise draws. One engine: the whole joint_size × batch matrix, column by column. One engine
  // per sample: sample j's column from engines[j] alone, so it draws exactly what a batch of
  // one would from that engine.
  template <class Engine>
  static void draw(state& s, matrix& into, Engine& engine) {
    s.noise_.fill(engine, into);
  }
  template <class Engine>
  static void draw(state& s, matrix& into, std::span<Engine> engines) {
    if (static_cast<Eigen::Index>(engines.size()) != into.cols())
      throw dimension_error::create("ltlmag", "engines (one per sample)", into.cols(),
                                    engines.size());
    for (Eigen::Index j = 0; j < into.cols(); ++j)
      s.noise_.fill(engines[static_cast<std::size_t>(j)], into.col(j));
  }
  // The state's samples τ^K, or its noise buffer for this step.
  [[nodiscard]] static matrix& samples(state& s) noexcept { return s.x_; }
  [[nodiscard]] static matrix& step_noise(state& s) {
    s.z_.resize(s.x_.rows(), s.x_.cols());
    return s.z_;
  }

  [[nodiscard]] matrix finish(state&& s) const {
    if (!s.done())
      throw error::create("ltlmag: finish() after " + std::to_string(s.k_) + " of " +
                          std::to_string(s.steps()) + " steps");
    return std::move(s.x_);
  }

 private:
  // The policies, then the regressor (or null): what a state's buffers were prepared for.
  [[nodiscard]] std::vector<const void*> networks() const {
    std::vector<const void*> n(pi_.begin(), pi_.end());
    n.push_back(g_);
    return n;
  }
  // Called every step: compares in place, without building networks() (no allocation).
  [[nodiscard]] bool made_state(const state& s) const noexcept {
    if (s.networks_.size() != pi_.size() + 1 || s.networks_.back() != g_) return false;
    for (std::size_t n = 0; n < pi_.size(); ++n)
      if (s.networks_[n] != pi_[n]) return false;
    return s.timesteps_ == timesteps_;
  }
  void check_running(const state& s, const char* what) const {
    if (!made_state(s))
      throw error::create(std::string("ltlmag: ") + what +
                          "(): the state was not prepared by this sampler");
    if (s.done())
      throw error::create(std::string("ltlmag: ") + what + "(): all " + std::to_string(s.steps()) +
                          " steps are done");
  }
  // eps ← the noise that makes x̂₀ = clamp((x − sqrt(1 − ᾱ) ε̂) / sqrt(ᾱ), ±clip).
  template <class X>
  const matrix& clipped(state& s, const reverse_step& r, const X& x, const matrix& eps) const {
    const auto a = Scalar(std::sqrt(r.alpha_bar)), b = Scalar(std::sqrt(1 - r.alpha_bar));
    const auto c = Scalar(s.options_.clip_sample);
    s.eps_ = (x.array() - a * ((x.array() - b * eps.array()) / a).min(c).max(-c)) / b;
    return s.eps_;
  }

  std::vector<const denoiser<Scalar>*> pi_;
  const regressor<Scalar>* g_;
  reverse_plan plan_;
  std::vector<std::size_t> timesteps_;  // plan_.timesteps(), what states are prepared for
  sampler_options options_;
  std::size_t size_;
};

}  // namespace ltldiff::diffusion::detail

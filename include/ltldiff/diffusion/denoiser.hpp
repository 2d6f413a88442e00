// ltldiff/diffusion/denoiser.hpp — the noise predictor π_θ(τ | z_φ, obs, t) of one agent and its
// trainer (ε-prediction, Ho et al. 2020). With embedding_size 0 it is the unconditioned policy
// of the paper's Base and LTLDoG-R methods.
#pragma once

#include <algorithm>
#include <cstddef>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/diffusion/detail/training_loop.hpp"
#include "ltldiff/diffusion/network.hpp"
#include "ltldiff/diffusion/network_model.hpp"
#include "ltldiff/diffusion/schedule.hpp"
#include "ltldiff/diffusion/train_options.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/nn/random.hpp"

namespace ltldiff::diffusion {

struct denoiser_config {
  std::size_t trajectory_size = 0;
  std::size_t embedding_size = 0;    // z_φ (128 in the paper); 0: not conditioned on the formula
  std::size_t observation_size = 0;  // obs
  std::size_t time_size = 64;
  std::vector<std::size_t> hidden{256, 256, 256};
  nn::activation act = nn::activation::mish;

  [[nodiscard]] network_config network() const {
    return {trajectory_size, embedding_size + observation_size,
            time_size,       trajectory_size,
            hidden,          act};
  }
};

template <class Scalar = float>
class denoiser : public network_model<denoiser_config, Scalar> {
  using base = network_model<denoiser_config, Scalar>;

 public:
  using base::base;
  using base::config;
  using base::network;
  using typename base::matrix;

  [[nodiscard]] bool conditioned() const noexcept { return config().embedding_size > 0; }

  // The conditioning column(s) [z ‖ obs]; either may have one column for all samples.
  [[nodiscard]] matrix condition(const Eigen::Ref<const matrix>& z,
                                 const Eigen::Ref<const matrix>& obs) const {
    const auto ne = static_cast<Eigen::Index>(config().embedding_size);
    const auto no = static_cast<Eigen::Index>(config().observation_size);
    if (z.rows() != ne || obs.rows() != no)
      throw dimension_error::create(
          "denoiser", z.rows() != ne ? "embedding rows" : "observation rows",
          z.rows() != ne ? ne : no, z.rows() != ne ? z.rows() : obs.rows());
    const Eigen::Index cols = std::max<Eigen::Index>({z.cols(), obs.cols(), 1});
    // Each part present has one column for all samples or one per sample.
    auto check_cols = [&](const Eigen::Ref<const matrix>& part, const char* what) {
      if (part.rows() > 0 && part.cols() != 1 && part.cols() != cols)
        throw dimension_error::create(
            "denoiser", std::string(what) + " columns (1 or one per sample)", cols, part.cols());
    };
    check_cols(z, "embedding");
    check_cols(obs, "observation");
    matrix c(ne + no, cols);
    for (Eigen::Index j = 0; j < cols; ++j) {
      if (ne > 0) c.col(j).head(ne) = z.col(z.cols() == 1 ? 0 : j);
      if (no > 0) c.col(j).tail(no) = obs.col(obs.cols() == 1 ? 0 : j);
    }
    return c;
  }

  // ε̂ for noisy samples x_t (trajectory_size × B) at steps t, conditioning c from condition().
  [[nodiscard]] matrix predict_noise(const Eigen::Ref<const matrix>& xt,
                                     const Eigen::Ref<const matrix>& c,
                                     std::span<const std::size_t> t) const {
    return network().forward(xt, c, t);
  }
};

// Demonstrations: clean trajectories (trajectory_size × M) and their conditioning (c × M, or
// c × 1 for all; 0 rows when the denoiser has none).
template <class Scalar>
struct denoiser_dataset {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> trajectories;
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> conditions;
};

// Minimises E‖ε − π_θ(sqrt(ᾱ_t) τ₀ + sqrt(1 − ᾱ_t) ε, c, t)‖² (mean over entries) with t
// uniform, one AdamW step per step() call: draw a batch, noise it, forward, loss, backward,
// clip, AdamW, EMA — what train() runs o.steps times, for callers that want the steps one by
// one. Every buffer is sized on the first step and reused (only Eigen's matrix products still
// take their packing buffers from malloc, as in any Eigen product). Same engine state, same
// weights, bit for bit.
//
// Invariant: the denoiser, schedule and dataset given at construction outlive the trainer (held
// by pointer) and keep their shapes.
template <class Scalar = float>
class denoiser_trainer {
 public:
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  denoiser_trainer(denoiser<Scalar>& d, const noise_schedule& s,
                   const denoiser_dataset<Scalar>& data, const train_options& o)
      : d_(&d),
        schedule_(&s),
        data_(checked(d, data)),
        batch_(static_cast<Eigen::Index>(o.batch)),
        pick_(0, data.trajectories.cols() - 1),
        step_(0, s.steps() - 1),
        optimiser_(d.network().mlp(), o),
        time_(detail::time_table<Scalar>(s.steps(), d.config().time_size)),
        t_(o.batch) {}
  // The schedule and dataset are held by pointer: a temporary would dangle.
  denoiser_trainer(denoiser<Scalar>&, const noise_schedule&&, const denoiser_dataset<Scalar>&,
                   const train_options&) = delete;
  denoiser_trainer(denoiser<Scalar>&, const noise_schedule&, const denoiser_dataset<Scalar>&&,
                   const train_options&) = delete;

  // One optimiser step; returns the batch's loss (before the step).
  template <class Engine>
  double step(Engine& engine) {
    const nn::mlp<Scalar>& net = d_->network().mlp();
    const denoiser_config& cfg = d_->config();
    const auto n = static_cast<Eigen::Index>(cfg.trajectory_size);
    const auto nc = static_cast<Eigen::Index>(cfg.embedding_size + cfg.observation_size);
    const auto nt = static_cast<Eigen::Index>(cfg.time_size);
    const matrix& conditions = data_->conditions;
    // The input [x_t ‖ c ‖ e(t)] (conditioned_network's layout) is assembled in the tape.
    matrix& in = net.record_input(tape_, batch_);
    x0_.resize(n, batch_);
    for (Eigen::Index j = 0; j < batch_; ++j) {
      const Eigen::Index i = pick_(engine);
      x0_.col(j) = data_->trajectories.col(i);
      if (nc > 0) in.col(j).segment(n, nc) = conditions.col(conditions.cols() == 1 ? 0 : i);
      const std::size_t t = step_(engine);
      t_[static_cast<std::size_t>(j)] = t;
      in.col(j).tail(nt) = time_.col(static_cast<Eigen::Index>(t));
    }
    eps_.resize(n, batch_);
    noise_.fill(engine, eps_);
    q_sample<Scalar>(*schedule_, x0_, eps_, t_, xt_);
    in.topRows(n) = xt_;
    const matrix& pred = net.forward_recorded(tape_);
    dy_ = pred - eps_;
    const Scalar loss = dy_.squaredNorm() / Scalar(dy_.size());
    dy_ *= Scalar(2) / Scalar(dy_.size());
    net.backward(tape_, dy_, optimiser_.zeroed_gradient());
    optimiser_.update();
    return double(loss);
  }

  // Ends training: the averaged weights (if train_options::ema_decay > 0) become the network's.
  void finish() { optimiser_.finish(); }

 private:
  [[nodiscard]] static const denoiser_dataset<Scalar>* checked(
      const denoiser<Scalar>& d, const denoiser_dataset<Scalar>& data) {
    const Eigen::Index M = data.trajectories.cols();
    const auto n = static_cast<Eigen::Index>(d.config().trajectory_size);
    const auto nc =
        static_cast<Eigen::Index>(d.config().embedding_size + d.config().observation_size);
    if (M == 0) throw error::create("denoiser training: the dataset is empty");
    if (data.trajectories.rows() != n)
      throw dimension_error::create("denoiser training", "trajectory rows", n,
                                    data.trajectories.rows());
    if (data.conditions.rows() != nc ||
        (data.conditions.cols() != M && data.conditions.cols() != 1 && nc > 0))
      throw dimension_error::create("denoiser training",
                                    "conditions (one column, or one per trajectory)",
                                    {nc, data.conditions.cols() == 1 ? 1 : M},
                                    {data.conditions.rows(), data.conditions.cols()});
    return &data;
  }

  denoiser<Scalar>* d_;
  const noise_schedule* schedule_;
  const denoiser_dataset<Scalar>* data_;
  Eigen::Index batch_;
  std::uniform_int_distribution<Eigen::Index> pick_;
  std::uniform_int_distribution<std::size_t> step_;
  detail::optimiser_state<Scalar> optimiser_;
  matrix time_;  // e(t) for every step of the schedule
  std::vector<std::size_t> t_;
  matrix x0_, eps_, xt_, dy_;
  nn::normal_generator<Scalar> noise_;
  nn::mlp_tape<Scalar> tape_;
};

// o.steps steps of denoiser_trainer; with EMA on, the averaged weights are the result.
template <class Scalar, class Engine>
train_report train(denoiser<Scalar>& d, const noise_schedule& s,
                   const denoiser_dataset<Scalar>& data, const train_options& o, Engine& engine) {
  denoiser_trainer<Scalar> trainer(d, s, data, o);
  return detail::run_training(trainer, o, engine);
}

}  // namespace ltldiff::diffusion

// ltldiff/diffusion/regressor.hpp — the satisfaction regressor g_φ(τ_all, z_φ, t): an MLP on the
// joint trajectory that predicts the (normalised) gradient of φ's smooth robustness and,
// optionally, a satisfaction logit; its loss (the paper's Eq. for L_reg); its training data;
// and its trainer.
#pragma once

#include <cmath>
#include <cstddef>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/diffusion/detail/training_loop.hpp"
#include "ltldiff/diffusion/network.hpp"
#include "ltldiff/diffusion/network_model.hpp"
#include "ltldiff/diffusion/satisfaction.hpp"
#include "ltldiff/diffusion/schedule.hpp"
#include "ltldiff/diffusion/train_options.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/nn/random.hpp"

namespace ltldiff::diffusion {

struct regressor_config {
  std::size_t joint_size = 0;        // N agents × trajectory size
  std::size_t embedding_size = 128;  // z_φ
  std::size_t time_size = 64;
  std::vector<std::size_t> hidden{256, 256};
  nn::activation act = nn::activation::mish;
  // One more output: the logit of "τ_all satisfies φ", trained by the BCE term.
  bool predict_satisfaction = true;

  [[nodiscard]] network_config network() const {
    return {joint_size, embedding_size,
            time_size,  joint_size + (predict_satisfaction ? 1u : 0u),
            hidden,     act};
  }
};

template <class Scalar = float>
class regressor : public network_model<regressor_config, Scalar> {
  using base = network_model<regressor_config, Scalar>;

 public:
  using base::base;
  using base::config;
  using base::network;
  using typename base::matrix;

  // Rows 0 … joint_size − 1: the predicted gradient; the last row (if any): the logit.
  [[nodiscard]] matrix predict(const Eigen::Ref<const matrix>& joint,
                               const Eigen::Ref<const matrix>& z,
                               std::span<const std::size_t> t) const {
    return network().forward(joint, z, t);
  }
};

struct regressor_loss_weights {
  double norm = 0.01;  // on max(0, ‖g‖ − 1)²
  double bce = 0.1;    // on the satisfaction cross-entropy
};

// L = mean_j [ ‖g_j − g*_j‖² + w_n max(0, ‖g_j‖ − 1)² + w_b BCE(σ(ℓ_j), s_j) ] for outputs
// (g; ℓ) of the regressor; writes ∂L/∂output into d (same shape). Without a logit row, the BCE
// term is absent (the paper: "when satisfaction labels are available").
template <class Scalar>
Scalar regressor_loss(const Eigen::Ref<const Eigen::Matrix<Scalar, -1, -1>>& out,
                      const Eigen::Ref<const Eigen::Matrix<Scalar, -1, -1>>& target,
                      std::span<const Scalar> satisfied, Eigen::Matrix<Scalar, -1, -1>& d,
                      regressor_loss_weights w = {}) {
  const Eigen::Index n = target.rows(), B = target.cols();
  if (B == 0) throw error::create("regressor loss: empty batch");
  const bool logit = out.rows() == n + 1;
  if (out.cols() != B || (out.rows() != n && !logit) ||
      (logit && satisfied.size() != static_cast<std::size_t>(B))) {
    if (out.cols() != B || (out.rows() != n && !logit))
      throw dimension_error::create("regressor loss",
                                    "output (the target's shape, or one row more)", {n, B},
                                    {out.rows(), out.cols()});
    throw dimension_error::create("regressor loss", "satisfaction labels (one per sample)", B,
                                  satisfied.size());
  }
  d.resize(out.rows(), B);
  Scalar loss = 0;
  const Scalar inv_b = Scalar(1) / Scalar(B);
  for (Eigen::Index j = 0; j < B; ++j) {
    const auto g = out.col(j).head(n);
    const auto e = g - target.col(j);
    loss += e.squaredNorm();
    d.col(j).head(n) = Scalar(2) * e;
    const Scalar norm = g.norm();
    if (norm > 1) {
      loss += Scalar(w.norm) * (norm - 1) * (norm - 1);
      d.col(j).head(n) += Scalar(2 * w.norm) * (norm - 1) / norm * g;
    }
    if (logit) {
      const Scalar l = out(n, j), s = satisfied[static_cast<std::size_t>(j)];
      // BCE(σ(l), s) = softplus(l) − s·l, computed without overflow; ∂/∂l = σ(l) − s.
      const Scalar softplus = std::max(l, Scalar(0)) + std::log1p(std::exp(-std::abs(l)));
      loss += Scalar(w.bce) * (softplus - s * l);
      d(n, j) = Scalar(w.bce) * (Scalar(1) / (Scalar(1) + std::exp(-l)) - s);
    }
  }
  d *= inv_b;
  return loss * inv_b;
}

// Draws the regressor's training batches: clean joint trajectories from a dataset, noised to a
// uniform step t; the target g* = ∇ρ/‖∇ρ‖ and label (ρ_exact > 0) of the noised trajectory.
template <class Scalar>
class regressor_data {
 public:
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  // joints: joint_size × M clean trajectories; embedding: z_φ (one column).
  regressor_data(matrix joints, matrix embedding, satisfaction<Scalar>& target,
                 const noise_schedule& schedule)
      : joints_(std::move(joints)),
        z_(std::move(embedding)),
        target_(&target),
        schedule_(&schedule) {
    if (joints_.cols() == 0) throw error::create("regressor data: no trajectories");
    if (static_cast<std::size_t>(joints_.rows()) != target.layout().size())
      throw dimension_error::create("regressor data", "trajectory rows (the layout's size)",
                                    target.layout().size(), joints_.rows());
  }

  // The schedule and target are held by pointer: a temporary would dangle.
  regressor_data(matrix, matrix, satisfaction<Scalar>&, const noise_schedule&&) = delete;

  [[nodiscard]] const matrix& embedding() const noexcept { return z_; }
  [[nodiscard]] const noise_schedule& schedule() const noexcept { return *schedule_; }
  [[nodiscard]] Eigen::Index joint_size() const noexcept { return joints_.rows(); }

  // What one training batch holds. `conditions`: each sample's own condition (the regressor's
  // embedding rows × batch) when the data has one per sample; empty: embedding() for all.
  struct batch {
    matrix noisy, target, conditions;
    std::vector<std::size_t> t;
    std::vector<Scalar> satisfied;
  };

  template <class Engine>
  void draw(Engine& engine, Eigen::Index size, batch& b) {
    if (size <= 0) throw error::create("regressor data: a batch needs at least one sample");
    const Eigen::Index n = joints_.rows();
    std::uniform_int_distribution<Eigen::Index> pick(0, joints_.cols() - 1);
    std::uniform_int_distribution<std::size_t> step(0, schedule_->steps() - 1);
    x0_.resize(n, size);
    b.t.resize(static_cast<std::size_t>(size));
    for (Eigen::Index j = 0; j < size; ++j) {
      x0_.col(j) = joints_.col(pick(engine));
      b.t[static_cast<std::size_t>(j)] = step(engine);
    }
    eps_.resize(n, size);
    noise_.fill(engine, eps_);
    q_sample<Scalar>(*schedule_, x0_, eps_, b.t, b.noisy);
    b.target.resize(n, size);
    b.satisfied.resize(static_cast<std::size_t>(size));
    for (Eigen::Index j = 0; j < size; ++j) {
      std::span<const Scalar> x(b.noisy.col(j).data(), static_cast<std::size_t>(n));
      (void)target_->target(x,
                            std::span<Scalar>(b.target.col(j).data(), static_cast<std::size_t>(n)));
      b.satisfied[static_cast<std::size_t>(j)] = target_->satisfied(x) ? Scalar(1) : Scalar(0);
    }
  }

 private:
  matrix joints_, z_;
  satisfaction<Scalar>* target_;
  const noise_schedule* schedule_;
  matrix x0_, eps_;
  nn::normal_generator<Scalar> noise_;
};

// Minimises the regressor loss on batches from `data`, one AdamW step per step() call: draw
// (noise, targets, labels), forward, loss, backward, clip, AdamW, EMA — what train() runs
// o.steps times. Every buffer is sized on the first step and reused (only Eigen's matrix products
// still take their packing buffers from malloc). Data: regressor_data, or any source with its
// draw(engine, size, batch&), embedding(), schedule() and joint_size() (the policy module's pool
// of world-rollout targets, with a condition per sample).
//
// Invariant: the regressor and the data outlive the trainer (held by pointer).
template <class Scalar = float, class Data = regressor_data<Scalar>>
class regressor_trainer {
 public:
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  regressor_trainer(regressor<Scalar>& r, Data& data, const train_options& o,
                    regressor_loss_weights w = {})
      : r_(&r),
        data_(&data),
        batch_(static_cast<Eigen::Index>(o.batch)),
        weights_(w),
        optimiser_(r.network().mlp(), o),
        time_(detail::time_table<Scalar>(data.schedule().steps(), r.config().time_size)) {
    const auto nx = static_cast<Eigen::Index>(r.config().joint_size);
    const auto nz = static_cast<Eigen::Index>(r.config().embedding_size);
    const matrix& z = data.embedding();
    if (data.joint_size() != nx)
      throw dimension_error::create("regressor training", "trajectory rows", nx, data.joint_size());
    if (z.rows() != nz || (nz > 0 && z.cols() != 1 && z.cols() != batch_))
      throw dimension_error::create("regressor training",
                                    "embedding (one column, or one per sample)",
                                    {nz, z.cols() == 1 ? 1 : batch_}, {z.rows(), z.cols()});
  }

  // One optimiser step; returns the batch's loss (before the step).
  template <class Engine>
  double step(Engine& engine) {
    data_->draw(engine, batch_, batch_data_);
    const nn::mlp<Scalar>& net = r_->network().mlp();
    const auto nx = static_cast<Eigen::Index>(r_->config().joint_size);
    const auto nz = static_cast<Eigen::Index>(r_->config().embedding_size);
    const auto nt = static_cast<Eigen::Index>(r_->config().time_size);
    const matrix& z =
        batch_data_.conditions.cols() == batch_ ? batch_data_.conditions : data_->embedding();
    if (z.rows() != nz)
      throw dimension_error::create("regressor training", "condition rows", nz, z.rows());
    // The input [τ_all ‖ z ‖ e(t)] (conditioned_network's layout) is assembled in the tape.
    matrix& in = net.record_input(tape_, batch_);
    in.topRows(nx) = batch_data_.noisy;
    for (Eigen::Index j = 0; j < batch_; ++j) {
      if (nz > 0) in.col(j).segment(nx, nz) = z.col(z.cols() == 1 ? 0 : j);
      const std::size_t t = batch_data_.t[static_cast<std::size_t>(j)];
      in.col(j).tail(nt) = time_.col(static_cast<Eigen::Index>(t));
    }
    const matrix& out = net.forward_recorded(tape_);
    const Scalar loss =
        regressor_loss<Scalar>(out, batch_data_.target, batch_data_.satisfied, d_, weights_);
    net.backward(tape_, d_, optimiser_.zeroed_gradient());
    optimiser_.update();
    return double(loss);
  }

  // Ends training: the averaged weights (if train_options::ema_decay > 0) become the network's.
  void finish() { optimiser_.finish(); }

 private:
  regressor<Scalar>* r_;
  Data* data_;
  Eigen::Index batch_;
  regressor_loss_weights weights_;
  detail::optimiser_state<Scalar> optimiser_;
  matrix time_;  // e(t) for every step of the schedule
  typename Data::batch batch_data_;
  matrix d_;  // ∂L/∂output
  nn::mlp_tape<Scalar> tape_;
};

// o.steps steps of regressor_trainer; with EMA on, the averaged weights are the result.
template <class Scalar, class Data, class Engine>
requires requires(Data& d) {
  d.joint_size();
  d.schedule();
}
train_report train(regressor<Scalar>& r, Data& data, const train_options& o, Engine& engine,
                   regressor_loss_weights w = {}) {
  regressor_trainer<Scalar, Data> trainer(r, data, o, w);
  return detail::run_training(trainer, o, engine);
}

}  // namespace ltldiff::diffusion

// ltldiff/diffusion/detail/training_loop.hpp — what both trainers share: the optimiser state and
// the update that ends a step (clip, AdamW, EMA in one pass), the table of time embeddings, and
// the loop over steps with its progress lines.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/diffusion/train_options.hpp"
#include "ltldiff/nn/mlp.hpp"
#include "ltldiff/nn/optimizer.hpp"
#include "ltldiff/nn/time_embedding.hpp"

namespace ltldiff::diffusion::detail {

// Invariant: grad_, the moments and the average have the size of net_->parameters().
template <class Scalar>
class optimiser_state {
 public:
  using vector = typename nn::mlp<Scalar>::vector;

  optimiser_state(nn::mlp<Scalar>& net, const train_options& o)
      : net_(&net),
        clip_(Scalar(o.clip_norm)),
        learning_rate_(o.learning_rate),
        cosine_(o.learning_rate_schedule == train_options::schedule::cosine),
        steps_(o.steps),
        average_on_(o.ema_decay > 0),
        opt_(net.parameters().size(), options(o)),
        average_(net.parameters(), Scalar(o.ema_decay)),
        grad_(vector::Zero(net.parameters().size())) {}

  // The gradient buffer, zeroed for the next batch to add its ∂L/∂θ to.
  [[nodiscard]] vector& zeroed_gradient() {
    grad_.setZero();
    return grad_;
  }
  // Ends a step: the gradient clipped to norm clip_norm (as a scale inside the update), AdamW,
  // and the moving average, in one pass over the parameters.
  void update() {
    Scalar scale = 1;
    if (clip_ > 0) {
      const Scalar n = grad_.norm();
      if (n > clip_) scale = clip_ / n;
    }
    if (cosine_ && steps_ > 0)
      opt_.options().learning_rate =
          Scalar(learning_rate_ * 0.5 *
                 (1 + std::cos(std::numbers::pi * double(opt_.steps()) / double(steps_))));
    opt_.step(net_->parameters(), grad_, scale, average_on_ ? &average_ : nullptr);
  }
  // The result of training: the averaged weights, if averaging is on.
  void finish() {
    if (average_on_) net_->parameters() = average_.shadow();
  }

 private:
  [[nodiscard]] static nn::adam_options<Scalar> options(const train_options& o) {
    nn::adam_options<Scalar> a;
    a.learning_rate = Scalar(o.learning_rate);
    a.weight_decay = Scalar(o.weight_decay);
    a.decoupled_weight_decay = true;
    return a;
  }

  nn::mlp<Scalar>* net_;
  Scalar clip_;
  double learning_rate_;
  bool cosine_;
  std::size_t steps_;
  bool average_on_;
  nn::adam<Scalar> opt_;
  nn::ema<Scalar> average_;
  vector grad_;
};

// e(t) of every step t < steps, one column each: a network input's time rows are copied from
// here (the values write_sinusoidal_embedding gives), not recomputed per sample.
template <class Scalar>
[[nodiscard]] Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> time_table(std::size_t steps,
                                                                               std::size_t dim) {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> e(static_cast<Eigen::Index>(dim),
                                                          static_cast<Eigen::Index>(steps));
  for (std::size_t t = 0; t < steps; ++t)
    nn::write_sinusoidal_embedding(double(t), e.col(static_cast<Eigen::Index>(t)));
  return e;
}

// o.steps calls of trainer.step(engine) (each returns its batch loss), a progress line every
// o.log_every steps, then trainer.finish().
template <class Trainer, class Engine>
train_report run_training(Trainer& trainer, const train_options& o, Engine& engine) {
  train_report report;
  report.losses.reserve(o.steps);
  const auto start = std::chrono::steady_clock::now();
  auto rate = [&](std::size_t done) {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s > 0 ? double(done) / s : 0.0;
  };
  std::size_t logged = 0;
  for (std::size_t step = 1; step <= o.steps; ++step) {
    report.losses.push_back(trainer.step(engine));
    if (o.log != nullptr && o.log_every > 0 && (step % o.log_every == 0 || step == o.steps)) {
      // Mean loss since the previous line.
      const std::size_t n = step - logged;
      double mean = 0;
      for (std::size_t i = logged; i < step; ++i) mean += report.losses[i];
      logged = step;
      char line[128];
      std::snprintf(line, sizeof line, "step %zu/%zu  loss %.5f  %.1f steps/s\n", step, o.steps,
                    mean / double(n), rate(step));
      *o.log << line << std::flush;
    }
  }
  trainer.finish();
  report.steps_per_second = rate(o.steps);
  return report;
}

}  // namespace ltldiff::diffusion::detail

// ltldiff/diffusion/detail/training_loop.hpp — the loop both trainers share: zero the gradient,
// let the caller draw a batch and back-propagate, clip, step Adam, update the EMA, report.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <ostream>
#include <vector>

#include "ltldiff/diffusion/train_options.hpp"
#include "ltldiff/nn/mlp.hpp"
#include "ltldiff/nn/optimizer.hpp"

namespace ltldiff::diffusion::detail {

// `batch_loss(grad)` adds ∂L/∂θ of one fresh batch to grad and returns L.
template <class Scalar, class BatchLoss>
train_report run_training(nn::mlp<Scalar>& net, const train_options& o, BatchLoss&& batch_loss) {
  using vector = typename nn::mlp<Scalar>::vector;
  nn::adam_options<Scalar> ao;
  ao.learning_rate = Scalar(o.learning_rate);
  ao.weight_decay = Scalar(o.weight_decay);
  ao.decoupled_weight_decay = true;
  nn::adam<Scalar> opt(net.parameters().size(), ao);
  nn::ema<Scalar> avg(net.parameters(), Scalar(o.ema_decay));
  vector grad = vector::Zero(net.parameters().size());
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
    grad.setZero();
    const double loss = double(batch_loss(grad));
    report.losses.push_back(loss);
    if (o.clip_norm > 0) (void)nn::clip_grad_norm(grad, Scalar(o.clip_norm));
    opt.step(net.parameters(), grad);
    if (o.ema_decay > 0) avg.update(net.parameters());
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
  if (o.ema_decay > 0) net.parameters() = avg.shadow();
  report.steps_per_second = rate(o.steps);
  return report;
}

}  // namespace ltldiff::diffusion::detail

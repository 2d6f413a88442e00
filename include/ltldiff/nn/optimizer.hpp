// ltldiff/nn/optimizer.hpp — Adam / AdamW over a flat parameter vector, gradient-norm clipping,
// and an exponential moving average of weights.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "ltldiff/error.hpp"
#include "ltldiff/nn/fwd.hpp"

namespace ltldiff::nn {

template <class Scalar>
struct adam_options {
  Scalar learning_rate = Scalar(1e-3);
  Scalar beta1 = Scalar(0.9);
  Scalar beta2 = Scalar(0.999);
  Scalar epsilon = Scalar(1e-8);
  Scalar weight_decay = 0;
  // true: AdamW (Loshchilov & Hutter) — decay applied to the weights directly, outside the
  // adaptive scaling. false: classic L2 — decay added to the gradient.
  bool decoupled_weight_decay = false;
};

template <class Scalar>
[[nodiscard]] adam_options<Scalar> adamw_options(Scalar learning_rate = Scalar(1e-3),
                                                 Scalar weight_decay = Scalar(1e-2)) {
  adam_options<Scalar> o;
  o.learning_rate = learning_rate;
  o.weight_decay = weight_decay;
  o.decoupled_weight_decay = true;
  return o;
}

// Invariant: m_ and v_ have the size of the parameter vector given at construction; step_
// counts the updates made (bias correction uses it).
template <class Scalar>
class adam {
 public:
  using vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  explicit adam(Eigen::Index size, adam_options<Scalar> options = {})
      : options_(options), m_(vector::Zero(size)), v_(vector::Zero(size)) {}

  [[nodiscard]] adam_options<Scalar>& options() noexcept { return options_; }
  [[nodiscard]] long steps() const noexcept { return step_; }

  void step(Eigen::Ref<vector> params, const Eigen::Ref<const vector>& grad) {
    if (params.size() != m_.size())
      throw dimension_error::create("adam", "parameter entries", m_.size(), params.size());
    if (grad.size() != m_.size())
      throw dimension_error::create("adam", "gradient entries", m_.size(), grad.size());
    const adam_options<Scalar>& o = options_;
    ++step_;
    const Scalar c1 = Scalar(1) - std::pow(o.beta1, Scalar(step_));
    const Scalar c2 = Scalar(1) - std::pow(o.beta2, Scalar(step_));
    if (o.weight_decay != 0 && !o.decoupled_weight_decay) {
      m_ = o.beta1 * m_ + (1 - o.beta1) * (grad + o.weight_decay * params);
      v_.array() =
          o.beta2 * v_.array() + (1 - o.beta2) * (grad + o.weight_decay * params).array().square();
    } else {
      m_ = o.beta1 * m_ + (1 - o.beta1) * grad;
      v_.array() = o.beta2 * v_.array() + (1 - o.beta2) * grad.array().square();
    }
    if (o.weight_decay != 0 && o.decoupled_weight_decay)
      params *= Scalar(1) - o.learning_rate * o.weight_decay;
    params.array() -= o.learning_rate * (m_.array() / c1) / ((v_.array() / c2).sqrt() + o.epsilon);
  }

 private:
  adam_options<Scalar> options_;
  vector m_, v_;
  long step_ = 0;
};

// Scales `grad` so its Euclidean norm is at most max_norm; returns the norm before clipping.
template <class Derived>
typename Derived::Scalar clip_grad_norm(Eigen::MatrixBase<Derived>& grad,
                                        typename Derived::Scalar max_norm) {
  if (!(max_norm > 0)) throw error::create("clip_grad_norm: max_norm must be > 0");
  const auto n = grad.norm();
  if (n > max_norm) grad *= max_norm / n;
  return n;
}

// Exponential moving average of a parameter vector: shadow ← d·shadow + (1 − d)·θ, with the
// warm-up d = min(decay, (1 + k) / (10 + k)) at update k so early weights do not linger.
template <class Scalar>
class ema {
 public:
  using vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  ema(const Eigen::Ref<const vector>& params, Scalar decay = Scalar(0.999), bool warmup = true)
      : shadow_(params), decay_(decay), warmup_(warmup) {}

  void update(const Eigen::Ref<const vector>& params) {
    if (params.size() != shadow_.size())
      throw dimension_error::create("ema", "parameter entries", shadow_.size(), params.size());
    const Scalar k = Scalar(updates_++);
    const Scalar d = warmup_ ? std::min(decay_, (1 + k) / (10 + k)) : decay_;
    shadow_ = d * shadow_ + (1 - d) * params;
  }
  [[nodiscard]] const vector& shadow() const noexcept { return shadow_; }
  [[nodiscard]] long updates() const noexcept { return updates_; }

 private:
  vector shadow_;
  Scalar decay_;
  bool warmup_;
  long updates_ = 0;
};

}  // namespace ltldiff::nn

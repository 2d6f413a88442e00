// ltldiff/nn/optimizer.hpp — Adam / AdamW over a flat parameter vector, gradient-norm clipping,
// and an exponential moving average of weights. A step is one pass over the parameters in
// cache-sized chunks (the moments, the weights and optionally the average updated while each
// chunk is in L1), with the arithmetic of the textbook whole-vector updates.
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
  // The first and second moment estimates (before bias correction).
  [[nodiscard]] const vector& first_moment() const noexcept { return m_; }
  [[nodiscard]] const vector& second_moment() const noexcept { return v_; }

  void step(Eigen::Ref<vector> params, const Eigen::Ref<const vector>& grad) {
    step(params, grad, Scalar(1), nullptr);
  }
  // One update from the gradient grad · grad_scale (so clipping needs no pass of its own);
  // with `average`, also average->update(params) of the new parameters, in the same pass.
  void step(Eigen::Ref<vector> params, const Eigen::Ref<const vector>& grad, Scalar grad_scale,
            ema<Scalar>* average = nullptr);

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
    check(params.size());
    const Scalar d = next_decay();
    shadow_ = d * shadow_ + (1 - d) * params;
  }
  [[nodiscard]] const vector& shadow() const noexcept { return shadow_; }
  [[nodiscard]] long updates() const noexcept { return updates_; }

 private:
  friend class adam<Scalar>;  // its step updates the average chunk by chunk

  void check(Eigen::Index size) const {
    if (size != shadow_.size())
      throw dimension_error::create("ema", "parameter entries", shadow_.size(), size);
  }
  // The decay of the next update; counts it.
  [[nodiscard]] Scalar next_decay() noexcept {
    const Scalar k = Scalar(updates_++);
    return warmup_ ? std::min(decay_, (1 + k) / (10 + k)) : decay_;
  }

  vector shadow_;
  Scalar decay_;
  bool warmup_;
  long updates_ = 0;
};

template <class Scalar>
void adam<Scalar>::step(Eigen::Ref<vector> params, const Eigen::Ref<const vector>& grad,
                        Scalar grad_scale, ema<Scalar>* average) {
  if (params.size() != m_.size())
    throw dimension_error::create("adam", "parameter entries", m_.size(), params.size());
  if (grad.size() != m_.size())
    throw dimension_error::create("adam", "gradient entries", m_.size(), grad.size());
  if (average != nullptr) average->check(params.size());
  const adam_options<Scalar>& o = options_;
  ++step_;
  const Scalar c1 = Scalar(1) - std::pow(o.beta1, Scalar(step_));
  const Scalar c2 = Scalar(1) - std::pow(o.beta2, Scalar(step_));
  const bool l2 = o.weight_decay != 0 && !o.decoupled_weight_decay;
  const bool decoupled = o.weight_decay != 0 && o.decoupled_weight_decay;
  const Scalar shrink = Scalar(1) - o.learning_rate * o.weight_decay;
  const Scalar d = average != nullptr ? average->next_decay() : Scalar(0);
  // 512 entries: the five vectors' chunks (10 KB of float) stay in L1 between the updates; a
  // multiple of every SIMD width, so chunks split no packet.
  constexpr Eigen::Index chunk = 512;
  const Eigen::Index size = m_.size();
  for (Eigen::Index i = 0; i < size; i += chunk) {
    const Eigen::Index n = std::min(chunk, size - i);
    auto m = m_.segment(i, n).array();
    auto v = v_.segment(i, n).array();
    auto p = params.segment(i, n).array();
    const auto g = grad.segment(i, n).array() * grad_scale;
    if (l2) {
      m = o.beta1 * m + (1 - o.beta1) * (g + o.weight_decay * p);
      v = o.beta2 * v + (1 - o.beta2) * (g + o.weight_decay * p).square();
    } else {
      m = o.beta1 * m + (1 - o.beta1) * g;
      v = o.beta2 * v + (1 - o.beta2) * g.square();
    }
    if (decoupled) p *= shrink;
    p -= o.learning_rate * (m / c1) / ((v / c2).sqrt() + o.epsilon);
    if (average != nullptr) {
      auto s = average->shadow_.segment(i, n).array();
      s = d * s + (1 - d) * p;
    }
  }
}

}  // namespace ltldiff::nn

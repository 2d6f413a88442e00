// ltldiff/diffusion/network_model.hpp — what π_θ and g_φ share, the public base of denoiser and
// regressor: a configuration and the conditioned network it describes.
#pragma once

#include <utility>

#include "ltldiff/diffusion/network.hpp"

namespace ltldiff::diffusion {

// Invariant: network() was built from config().network().
template <class Config, class Scalar>
class network_model {
 public:
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  template <class Engine>
  network_model(Config config, Engine& engine)
      : config_(std::move(config)), net_(config_.network(), engine) {}
  explicit network_model(Config config) : config_(std::move(config)), net_(config_.network()) {}

  [[nodiscard]] const Config& config() const noexcept { return config_; }
  [[nodiscard]] conditioned_network<Scalar>& network() noexcept { return net_; }
  [[nodiscard]] const conditioned_network<Scalar>& network() const noexcept { return net_; }
  // bfloat16 weights for sampling at small batches (docs/nn.md, "Half-width weights"); off by
  // default, float networks only, dropped by any later change to the weights.
  void set_half_weights(bool on) { net_.set_half_weights(on); }
  [[nodiscard]] bool half_weights() const noexcept { return net_.half_weights(); }

 private:
  Config config_;
  conditioned_network<Scalar> net_;
};

}  // namespace ltldiff::diffusion

// ltldiff/diffusion/ltlmag_state.hpp — one LTLMAG sampling run in progress: the joint samples
// after the reverse steps taken so far, and the buffers prepared for the rest. A receding-
// horizon controller holds one per plan; the sampler itself is not changed by a run.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/diffusion/network.hpp"
#include "ltldiff/diffusion/sampler_options.hpp"
#include "ltldiff/nn/random.hpp"

namespace ltldiff::diffusion {

namespace detail {
template <class Scalar>
class ltlmag_core;
}  // namespace detail

// Invariant: made by a sampler's prepare(); joint() is joint_size × batch and holds the samples
// after next_step() of the plan's steps (the initial noise τ^K when next_step() is 0). The
// prepared buffers belong to the networks and plan of the sampler that made the state: a
// sampler over other networks or another plan refuses it. The run keeps the sampler_options
// it was prepared with.
template <class Scalar>
class ltlmag_state {
 public:
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  [[nodiscard]] std::size_t next_step() const noexcept { return k_; }
  [[nodiscard]] std::size_t steps() const noexcept { return timesteps_.size(); }
  [[nodiscard]] bool done() const noexcept { return k_ == steps(); }
  [[nodiscard]] Eigen::Index batch() const noexcept { return x_.cols(); }
  [[nodiscard]] const matrix& joint() const noexcept { return x_; }
  // Writable between steps, e.g. to pin the known start of a replanned trajectory
  // (inpainting); its shape must not change.
  [[nodiscard]] Eigen::Block<matrix> joint_block() noexcept {
    return x_.block(0, 0, x_.rows(), x_.cols());
  }

 private:
  friend class detail::ltlmag_core<Scalar>;
  std::size_t k_ = 0;
  // What the prepared buffers were made for: the networks and the plan's timesteps.
  std::vector<const void*> networks_;
  std::vector<std::size_t> timesteps_;
  sampler_options options_;
  matrix x_, z_, eps_;
  std::vector<typename conditioned_network<Scalar>::workspace> ws_;
  typename conditioned_network<Scalar>::workspace g_ws_;
  const matrix* g_out_ = nullptr;  // the regressor's output for the step under way
  nn::normal_generator<Scalar> noise_;
};

}  // namespace ltldiff::diffusion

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
// uniform. Same engine state, same weights, bit for bit.
template <class Scalar, class Engine>
train_report train(denoiser<Scalar>& d, const noise_schedule& s,
                   const denoiser_dataset<Scalar>& data, const train_options& o, Engine& engine) {
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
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
  const auto B = static_cast<Eigen::Index>(o.batch);
  std::uniform_int_distribution<Eigen::Index> pick(0, M - 1);
  std::uniform_int_distribution<std::size_t> step(0, s.steps() - 1);
  nn::normal_generator<Scalar> noise;
  matrix x0(n, B), eps(n, B), xt, c(nc, B);
  std::vector<std::size_t> t(o.batch);
  nn::mlp_tape<Scalar> tape;
  const nn::mlp<Scalar>& net = d.network().mlp();
  return detail::run_training(d.network().mlp(), o, [&](auto& grad) {
    for (Eigen::Index j = 0; j < B; ++j) {
      const Eigen::Index i = pick(engine);
      x0.col(j) = data.trajectories.col(i);
      if (nc > 0) c.col(j) = data.conditions.col(data.conditions.cols() == 1 ? 0 : i);
      t[static_cast<std::size_t>(j)] = step(engine);
    }
    noise.fill(engine, eps);
    q_sample<Scalar>(s, x0, eps, t, xt);
    const matrix& pred = net.forward(tape, d.network().input(xt, c, t));
    const matrix diff = pred - eps;
    net.backward(tape, (Scalar(2) / Scalar(diff.size())) * diff, grad);
    return diff.squaredNorm() / Scalar(diff.size());
  });
}

}  // namespace ltldiff::diffusion

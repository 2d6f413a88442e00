// ltldiff/diffusion/schedule.hpp — noise schedules (β_t, α_t = 1 − β_t, ᾱ_t = Π α_s) and the
// forward process q(x_t | x_0). Steps are t = 0 … T−1; x_0 is noised once at t = 0.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/error.hpp"

namespace ltldiff::diffusion {

// Invariant: every β_t lies in (0, 1) and ᾱ_t is strictly decreasing in t.
class noise_schedule {
 public:
  // β_t from β_start to β_end, linearly (Ho et al. 2020: 1e-4 … 0.02 over 1000 steps).
  [[nodiscard]] static noise_schedule linear(std::size_t steps, double beta_start = 1e-4,
                                             double beta_end = 2e-2) {
    check_steps(steps);
    std::vector<double> b(steps);
    for (std::size_t t = 0; t < steps; ++t)
      b[t] = steps == 1 ? beta_start
                        : beta_start + (beta_end - beta_start) * double(t) / double(steps - 1);
    return from_betas(std::move(b));
  }
  // ᾱ(t) = f(t) / f(0) with f(t) = cos((t/T + s) / (1 + s) · π/2)^power; β_t = 1 − ᾱ_t / ᾱ_{t−1}
  // clipped to max_beta. power 2 is Nichol & Dhariwal's "squared cosine" (improved DDPM);
  // power 1 decays more slowly at first.
  [[nodiscard]] static noise_schedule cosine(std::size_t steps, double s = 0.008,
                                             double max_beta = 0.999) {
    return cosine_power(steps, 1, s, max_beta);
  }
  [[nodiscard]] static noise_schedule squared_cosine(std::size_t steps, double s = 0.008,
                                                     double max_beta = 0.999) {
    return cosine_power(steps, 2, s, max_beta);
  }
  [[nodiscard]] static noise_schedule from_betas(std::vector<double> betas) {
    check_steps(betas.size());
    noise_schedule n;
    double prod = 1;
    for (std::size_t t = 0; t < betas.size(); ++t) {
      if (!(betas[t] > 0 && betas[t] < 1))
        throw error::create("noise schedule: beta_" + std::to_string(t) + " = " +
                            std::to_string(betas[t]) + " is not in (0, 1)");
      prod *= 1 - betas[t];
      // ᾱ must stay a positive number: the samplers divide by sqrt(ᾱ).
      if (!(prod > 1e-300))
        throw error::create("noise schedule: alpha_bar underflows to 0 at step " +
                            std::to_string(t));
      n.alpha_bar_.push_back(prod);
    }
    n.beta_ = std::move(betas);
    return n;
  }

  [[nodiscard]] std::size_t steps() const noexcept { return beta_.size(); }
  [[nodiscard]] double beta(std::size_t t) const noexcept { return beta_[t]; }
  [[nodiscard]] double alpha(std::size_t t) const noexcept { return 1 - beta_[t]; }
  [[nodiscard]] double alpha_bar(std::size_t t) const noexcept { return alpha_bar_[t]; }
  // ᾱ before step t (1 for t = 0).
  [[nodiscard]] double alpha_bar_before(std::size_t t) const noexcept {
    return t == 0 ? 1.0 : alpha_bar_[t - 1];
  }

 private:
  noise_schedule() = default;
  static void check_steps(std::size_t steps) {
    if (steps == 0) throw error::create("noise schedule: needs at least one step");
  }
  [[nodiscard]] static noise_schedule cosine_power(std::size_t steps, int power, double s,
                                                   double max_beta) {
    check_steps(steps);
    auto f = [&](double t) {
      return std::pow(std::cos((t / double(steps) + s) / (1 + s) * std::numbers::pi / 2), power);
    };
    std::vector<double> b(steps);
    for (std::size_t t = 0; t < steps; ++t)
      b[t] = std::min(1 - f(double(t + 1)) / f(double(t)), max_beta);
    return from_betas(std::move(b));
  }

  std::vector<double> beta_, alpha_bar_;
};

// x_t = sqrt(ᾱ_t) x_0 + sqrt(1 − ᾱ_t) ε, column by column with one t per column.
template <class Scalar>
void q_sample(const noise_schedule& s, const Eigen::Ref<const Eigen::Matrix<Scalar, -1, -1>>& x0,
              const Eigen::Ref<const Eigen::Matrix<Scalar, -1, -1>>& eps,
              const std::vector<std::size_t>& t, Eigen::Matrix<Scalar, -1, -1>& xt) {
  if (eps.rows() != x0.rows() || eps.cols() != x0.cols() ||
      t.size() != static_cast<std::size_t>(x0.cols())) {
    if (eps.rows() != x0.rows() || eps.cols() != x0.cols())
      throw dimension_error::create("q_sample", "noise (x0's shape)", {x0.rows(), x0.cols()},
                                    {eps.rows(), eps.cols()});
    throw dimension_error::create("q_sample", "steps (one per column of x0)", x0.cols(), t.size());
  }
  xt.resize(x0.rows(), x0.cols());
  for (Eigen::Index j = 0; j < x0.cols(); ++j) {
    const std::size_t tj = t[static_cast<std::size_t>(j)];
    if (tj >= s.steps())
      throw error::create("q_sample: step " + std::to_string(tj) + " is past the schedule's " +
                          std::to_string(s.steps()) + " steps");
    const double ab = s.alpha_bar(tj);
    xt.col(j) = Scalar(std::sqrt(ab)) * x0.col(j) + Scalar(std::sqrt(1 - ab)) * eps.col(j);
  }
}

}  // namespace ltldiff::diffusion

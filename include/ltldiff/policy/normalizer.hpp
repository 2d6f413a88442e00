// ltldiff/policy/normalizer.hpp — per-entry affine normalisation, x ↦ (x − offset) / scale, of
// the numbers a policy network sees: observations by their mean and standard deviation, actions
// by their range onto [−1, 1] (so a sampler may clip to that box). Fitted on the training data,
// saved with the network.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "ltldiff/error.hpp"

namespace ltldiff::policy {

// Invariant: offset and scale have the same size; every scale is finite and > 0.
struct normalizer {
  Eigen::VectorXf offset, scale;

  [[nodiscard]] Eigen::Index size() const noexcept { return offset.size(); }

  // Mean and standard deviation of each row of `samples` (entries × count); a deviation below
  // `floor` (an entry nearly constant in the data) becomes `floor`, so a value the data never
  // showed is not blown up.
  [[nodiscard]] static normalizer moments(const Eigen::Ref<const Eigen::MatrixXf>& samples,
                                          float floor) {
    check_samples(samples, floor);
    const Eigen::ArrayXd mean = samples.cast<double>().rowwise().mean();
    const Eigen::ArrayXd var =
        (samples.cast<double>().colwise() - mean.matrix()).array().square().rowwise().mean();
    return {mean.cast<float>().matrix(), var.sqrt().max(double(floor)).cast<float>().matrix()};
  }
  // Each row's [min, max] onto [−1, 1]; a range narrower than 2·floor is centred with half-width
  // `floor`.
  [[nodiscard]] static normalizer range(const Eigen::Ref<const Eigen::MatrixXf>& samples,
                                        float floor) {
    check_samples(samples, floor);
    const Eigen::ArrayXf lo = samples.rowwise().minCoeff(), hi = samples.rowwise().maxCoeff();
    return {((hi + lo) / 2).matrix(), ((hi - lo) / 2).max(floor).matrix()};
  }

  // In place, on every column of x; x has size() rows, or a multiple of them (several steps of
  // the same entries stacked, each normalised alike).
  void apply(Eigen::Ref<Eigen::MatrixXf> x) const {
    for_blocks(x, [&](auto block) {
      block = (block.colwise() - offset).array().colwise() / scale.array();
    });
  }
  void invert(Eigen::Ref<Eigen::MatrixXf> x) const {
    for_blocks(x, [&](auto block) {
      block = (block.array().colwise() * scale.array()).matrix().colwise() + offset;
    });
  }

 private:
  static void check_samples(const Eigen::Ref<const Eigen::MatrixXf>& samples, float floor) {
    if (samples.cols() == 0) throw error::create("ltldiff::policy::normalizer: no samples");
    if (!(floor > 0 && std::isfinite(floor)))
      throw error::create("ltldiff::policy::normalizer: the floor must be finite and > 0");
    if (!samples.allFinite())
      throw error::create("ltldiff::policy::normalizer: the samples are not all finite");
  }
  template <class F>
  void for_blocks(Eigen::Ref<Eigen::MatrixXf> x, F&& f) const {
    const Eigen::Index n = size();
    if (n == 0 || x.rows() % n != 0)
      throw dimension_error::create("ltldiff::policy::normalizer",
                                    "rows (a multiple of the entries)", n, x.rows());
    for (Eigen::Index k = 0; k < x.rows(); k += n) f(x.middleRows(k, n));
  }
};

}  // namespace ltldiff::policy

// ltldiff/diffusion/ltlmag.hpp — LTLMAG (the paper's Algorithm 1): per reverse step, each agent
// denoises its own trajectory with its own policy π_θ; the per-agent results are concatenated
// and moved by ξ_k · g_φ(τ_all, z_φ, t), the regressor evaluated on the joint trajectory
// before the step. One sampler runs all of the paper's methods (see `method`), in one call
// (sample) or step by step (prepare, step, finish) for a receding-horizon controller.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/diffusion/denoiser.hpp"
#include "ltldiff/diffusion/detail/ltlmag_core.hpp"
#include "ltldiff/diffusion/ltlmag_state.hpp"
#include "ltldiff/diffusion/regressor.hpp"
#include "ltldiff/diffusion/reverse_plan.hpp"
#include "ltldiff/diffusion/sampler_options.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/trajectory/traits.hpp"

namespace ltldiff::diffusion {

enum class method : std::uint8_t {
  base,              // unconditioned π, no guidance
  ltldog_r,          // unconditioned π + g_φ
  ltldiff,           // LTLf-conditioned π + g_φ
  ltldiff_unguided,  // LTLf-conditioned π, no guidance (ablation)
};

[[nodiscard]] constexpr std::string_view to_string(method m) noexcept {
  switch (m) {
    case method::base:
      return "Base";
    case method::ltldog_r:
      return "LTLDoG-R";
    case method::ltldiff:
      return "LTLDiff";
    case method::ltldiff_unguided:
      return "LTLDiff w/o guidance";
  }
  return "?";
}

// Invariant: every policy denoises trajectories of trajectory_size scalars; the regressor, if
// any, reads and writes joint trajectories of agents() of them. The sampler holds pointers: the
// networks must outlive it. Sampling does not change the sampler (all buffers live in the run's
// ltlmag_state), so several runs may be in progress at once.
//
// Noise draw order (what makes runs reproducible): with one engine, prepare() draws τ^K as one
// joint_size × batch matrix and every step with σ > 0 draws one more, column by column (see
// nn::normal_generator). With one engine per sample, sample j's numbers come from engines[j]
// alone, in the order a batch of one draws them — so sample j's noise is that of a one-sample
// run seeded like engines[j], whatever the other samples are.
//
// basic_ltlmag_sampler takes the trajectory size at run time (a policy whose chunk length is a
// setting); ltlmag_sampler below is the same sampler typed by a trajectory type and agent count.
template <class Scalar>
class basic_ltlmag_sampler {
 public:
  using scalar = Scalar;
  using matrix = Eigen::Matrix<scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using state = ltlmag_state<scalar>;

  basic_ltlmag_sampler(std::vector<const denoiser<scalar>*> pi, const regressor<scalar>* g,
                       reverse_plan plan, sampler_options options, std::size_t trajectory_size)
      : core_(std::move(pi), g, std::move(plan), options, trajectory_size) {}

  [[nodiscard]] std::size_t agents() const noexcept { return core_.agents(); }
  [[nodiscard]] std::size_t joint_size() const noexcept { return core_.joint_size(); }
  [[nodiscard]] const reverse_plan& plan() const noexcept { return core_.plan(); }
  [[nodiscard]] const sampler_options& options() const noexcept { return core_.options(); }
  // For the runs prepared after it; a run in progress keeps the options it was prepared with.
  void set_options(const sampler_options& o) noexcept { core_.set_options(o); }
  [[nodiscard]] method kind() const noexcept {
    const bool c = core_.conditioned();
    if (!core_.guided()) return c ? method::ltldiff_unguided : method::base;
    return c ? method::ltldiff : method::ltldog_r;
  }

  // ---- step by step ----
  // A run of `batch` joint samples, τ^K ~ N(0, I) drawn. z: the formula embedding (one column;
  // ignored by unconditioned policies when no regressor is used). observations: per sample
  // (agents·observation_size × batch, agent n in rows n·o … (n+1)·o − 1, like the joint
  // trajectory), one such column for all samples, or observation_size × agents (one column per
  // agent, shared); 0 rows if the policies take none.
  template <class Engine>
  [[nodiscard]] state prepare(Engine& engine, Eigen::Index batch, const Eigen::Ref<const matrix>& z,
                              const Eigen::Ref<const matrix>& observations) const {
    state s = core_.prepare(batch, z, observations);
    core_.draw(s, core_.samples(s), engine);
    return s;
  }
  // The same with one engine per sample (batch = engines.size()). guide: the regressor's own
  // condition (its embedding rows × 1 or × batch) when it reads more than z (the policy
  // module's regressor also reads the world state); 0 columns: z.
  template <class Engine>
  [[nodiscard]] state prepare(std::span<Engine> engines, const Eigen::Ref<const matrix>& z,
                              const Eigen::Ref<const matrix>& observations,
                              const Eigen::Ref<const matrix>& guide = matrix(0, 0)) const {
    state s = core_.prepare(static_cast<Eigen::Index>(engines.size()), z, observations, guide);
    core_.draw(s, core_.samples(s), engines);
    return s;
  }
  // Reverse step s.next_step(); Engine: one engine or std::span of one per sample.
  template <class Engines>
  void step(state& s, Engines&& engines) const {
    if constexpr (requires { std::size(engines); })  // one engine per sample
      if (static_cast<Eigen::Index>(std::size(engines)) != s.batch())
        throw dimension_error::create("ltlmag: step", "engines (one per sample)", s.batch(),
                                      std::size(engines));
    core_.denoise(s);
    if (core_.sigma(s) > 0) core_.draw(s, core_.step_noise(s), as_engines(engines));
    core_.add_noise_and_guidance(s);
  }
  // The samples of a finished run: joint_size × batch, agent n in rows n·size … (n+1)·size − 1.
  [[nodiscard]] matrix finish(state&& s) const { return core_.finish(std::move(s)); }

  // ---- in one call: prepare, every step, finish ----
  template <class Engine>
  [[nodiscard]] matrix sample(Engine& engine, Eigen::Index batch, const Eigen::Ref<const matrix>& z,
                              const Eigen::Ref<const matrix>& observations) const {
    state s = prepare(engine, batch, z, observations);
    while (!s.done()) step(s, engine);
    return finish(std::move(s));
  }
  template <class Engine>
  [[nodiscard]] matrix sample(std::span<Engine> engines, const Eigen::Ref<const matrix>& z,
                              const Eigen::Ref<const matrix>& observations,
                              const Eigen::Ref<const matrix>& guide = matrix(0, 0)) const {
    state s = prepare(engines, z, observations, guide);
    while (!s.done()) step(s, engines);
    return finish(std::move(s));
  }

 private:
  // A container of engines (std::span, std::vector, std::array) as a dynamic-extent span, which
  // the draws take; a single engine as itself.
  template <class E>
  [[nodiscard]] static decltype(auto) as_engines(E& e) noexcept {
    if constexpr (requires {
                    std::data(e);
                    std::size(e);
                  })
      return std::span<std::remove_reference_t<decltype(*std::data(e))>>(std::data(e),
                                                                         std::size(e));
    else
      return (e);
  }

  detail::ltlmag_core<scalar> core_;
};

template <trajectory::trajectory_like Traj, std::size_t N = trajectory::dynamic>
class ltlmag_sampler
    : public basic_ltlmag_sampler<typename trajectory::trajectory_traits<Traj>::scalar> {
 public:
  using traits = trajectory::trajectory_traits<Traj>;
  using scalar = typename traits::scalar;
  using base = basic_ltlmag_sampler<scalar>;
  using typename base::matrix;
  using policies =
      std::conditional_t<N == trajectory::dynamic, std::vector<const denoiser<scalar>*>,
                         std::array<const denoiser<scalar>*, N == trajectory::dynamic ? 1 : N>>;
  static constexpr auto size = static_cast<Eigen::Index>(traits::size);

  ltlmag_sampler(const policies& pi, const regressor<scalar>* g, reverse_plan plan,
                 sampler_options options = {})
      : base(std::vector<const denoiser<scalar>*>(pi.begin(), pi.end()), g, std::move(plan),
             options, traits::size) {}

  using base::agents;
  using base::sample;

  // The same, unpacked into trajectory objects.
  template <class Engine>
  [[nodiscard]] std::vector<trajectory::joint_trajectory<Traj, N>> sample_trajectories(
      Engine& engine, Eigen::Index batch, const Eigen::Ref<const matrix>& z,
      const Eigen::Ref<const matrix>& observations) const {
    return unpack(sample(engine, batch, z, observations), agents());
  }

  // Columns of a joint matrix as joint trajectories.
  [[nodiscard]] static std::vector<trajectory::joint_trajectory<Traj, N>> unpack(
      const Eigen::Ref<const matrix>& joint, std::size_t agents) {
    if (N != trajectory::dynamic && agents != N)
      throw dimension_error::create("ltlmag: cannot unpack", "agents (the sampler's count)", N,
                                    agents);
    if (joint.rows() != static_cast<Eigen::Index>(agents) * size)
      throw dimension_error::create("ltlmag: cannot unpack",
                                    "joint rows (agents × trajectory size)", agents * traits::size,
                                    joint.rows());
    std::vector<trajectory::joint_trajectory<Traj, N>> out(static_cast<std::size_t>(joint.cols()));
    for (Eigen::Index j = 0; j < joint.cols(); ++j) {
      auto& o = out[static_cast<std::size_t>(j)];
      if constexpr (N == trajectory::dynamic) o.resize(agents);
      for (std::size_t n = 0; n < agents; ++n)
        traits::view(o[n]) = joint.col(j).segment(static_cast<Eigen::Index>(n) * size, size);
    }
    return out;
  }
};

}  // namespace ltldiff::diffusion

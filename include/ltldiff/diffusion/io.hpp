// ltldiff/diffusion/io.hpp — denoisers and regressors in safetensors files: the MLP's tensors
// (docs/nn.md) plus the sizes that split its input into [x ‖ c ‖ e(t)], so a model is rebuilt
// from the file alone. Several models share a file under prefixes ("pi0.", "g.").
#pragma once

#include <cstddef>
#include <initializer_list>
#include <string>
#include <utility>

#include "ltldiff/diffusion/denoiser.hpp"
#include "ltldiff/diffusion/regressor.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/nn/metadata.hpp"
#include "ltldiff/nn/mlp_io.hpp"
#include "ltldiff/nn/safetensors.hpp"

namespace ltldiff::diffusion {

namespace detail {

inline void put_sizes(nn::safetensors& st, const std::string& prefix, const char* kind,
                      std::initializer_list<std::pair<const char*, std::size_t>> sizes) {
  st.metadata()[prefix + "kind"] = kind;
  for (const auto& [key, value] : sizes) st.metadata()[prefix + key] = std::to_string(value);
}

[[nodiscard]] inline std::size_t size_of(const nn::safetensors& st, const std::string& key) {
  return nn::metadata_count(st, key, nn::metadata_field(st, key, "model"));
}

// The MLP's architecture, after checking the file holds a model of this kind.
[[nodiscard]] inline nn::mlp_config read_network(const nn::safetensors& st,
                                                 const std::string& prefix, const char* kind) {
  const std::string& k = nn::metadata_field(st, prefix + "kind", "model");
  if (k != kind)
    throw format_error::create(st.source(), "",
                               "'" + prefix + "' holds a " + k + ", not a " + kind);
  nn::mlp_config m = nn::read_mlp_config(st, prefix);
  if (m.widths.size() < 2 || m.film_dim != 0)
    throw format_error::create(
        st.source(), "", std::string("the ") + kind + " '" + prefix + "' has an unsupported MLP");
  return m;
}

inline void check_widths(const nn::safetensors& st, const std::string& prefix, const char* kind,
                         const network_config& built, const nn::mlp_config& stored) {
  if (built.mlp().widths != stored.widths)
    throw format_error::create(st.source(), "",
                               std::string("the ") + kind + " '" + prefix +
                                   "' sizes do not add up to its MLP's input and output widths");
}

// Builds the model only after the file is known to hold all of its tensors.
template <class Model, class Scalar>
[[nodiscard]] Model load(const nn::safetensors& st, const std::string& prefix, const char* kind,
                         const auto& config, const nn::mlp_config& m) {
  check_widths(st, prefix, kind, config.network(), m);
  nn::check_tensors<Scalar>(st, m, prefix);
  Model model(config);
  nn::get(st, model.network().mlp(), prefix);
  return model;
}

}  // namespace detail

template <class Scalar>
void put(nn::safetensors& st, const denoiser<Scalar>& d, const std::string& prefix = "") {
  const denoiser_config& c = d.config();
  detail::put_sizes(st, prefix, "denoiser",
                    {{"trajectory_size", c.trajectory_size},
                     {"embedding_size", c.embedding_size},
                     {"observation_size", c.observation_size},
                     {"time_size", c.time_size}});
  nn::put(st, d.network().mlp(), prefix);
}

template <class Scalar>
void put(nn::safetensors& st, const regressor<Scalar>& r, const std::string& prefix = "") {
  const regressor_config& c = r.config();
  detail::put_sizes(st, prefix, "regressor",
                    {{"joint_size", c.joint_size},
                     {"embedding_size", c.embedding_size},
                     {"time_size", c.time_size},
                     {"predict_satisfaction", c.predict_satisfaction ? 1u : 0u}});
  nn::put(st, r.network().mlp(), prefix);
}

template <class Scalar = float>
[[nodiscard]] denoiser<Scalar> get_denoiser(const nn::safetensors& st,
                                            const std::string& prefix = "") {
  const nn::mlp_config m = detail::read_network(st, prefix, "denoiser");
  denoiser_config c;
  c.trajectory_size = detail::size_of(st, prefix + "trajectory_size");
  c.embedding_size = detail::size_of(st, prefix + "embedding_size");
  c.observation_size = detail::size_of(st, prefix + "observation_size");
  c.time_size = detail::size_of(st, prefix + "time_size");
  c.hidden.assign(m.widths.begin() + 1, m.widths.end() - 1);
  c.act = m.hidden;
  return detail::load<denoiser<Scalar>, Scalar>(st, prefix, "denoiser", c, m);
}

template <class Scalar = float>
[[nodiscard]] regressor<Scalar> get_regressor(const nn::safetensors& st,
                                              const std::string& prefix = "") {
  const nn::mlp_config m = detail::read_network(st, prefix, "regressor");
  regressor_config c;
  c.joint_size = detail::size_of(st, prefix + "joint_size");
  c.embedding_size = detail::size_of(st, prefix + "embedding_size");
  c.time_size = detail::size_of(st, prefix + "time_size");
  c.predict_satisfaction = detail::size_of(st, prefix + "predict_satisfaction") != 0;
  c.hidden.assign(m.widths.begin() + 1, m.widths.end() - 1);
  c.act = m.hidden;
  return detail::load<regressor<Scalar>, Scalar>(st, prefix, "regressor", c, m);
}

}  // namespace ltldiff::diffusion

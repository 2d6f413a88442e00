// ltldiff/nn/mlp_io.hpp — an MLP's weights in safetensors, under PyTorch nn.Linear names so
// weights move both ways (docs/nn.md lists them): PREFIX + "layers.L.weight" [out, in],
// "layers.L.bias" [out], and with FiLM "layers.L.film.weight" [2·out, film_dim],
// "layers.L.film.bias" [2·out]. The architecture goes in the metadata.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <string_view>

#include "ltldiff/error.hpp"
#include "ltldiff/nn/activation.hpp"
#include "ltldiff/nn/metadata.hpp"
#include "ltldiff/nn/mlp.hpp"
#include "ltldiff/nn/safetensors.hpp"

namespace ltldiff::nn {

// Adds the network's tensors (and its architecture, as PREFIX + "widths", "activation",
// "film_dim" metadata) to `st`.
template <class Scalar>
void put(safetensors& st, const mlp<Scalar>& net, const std::string& prefix = "") {
  std::string widths;
  for (std::size_t w : net.config().widths) {
    if (!widths.empty()) widths.push_back(',');
    widths.append(std::to_string(w));
  }
  st.metadata()[prefix + "widths"] = widths;
  st.metadata()[prefix + "activation"] = std::string(to_string(net.config().hidden));
  st.metadata()[prefix + "film_dim"] = std::to_string(net.config().film_dim);
  for (std::size_t l = 0; l < net.layers(); ++l) {
    const std::string at = prefix + "layers." + std::to_string(l) + ".";
    st.put_matrix(at + "weight", net.weight(l));
    st.put_vector(at + "bias", net.bias(l));
    if (net.film(l)) {
      st.put_matrix(at + "film.weight", net.film_weight(l));
      st.put_vector(at + "film.bias", net.film_bias(l));
    }
  }
}

// Reads the architecture from the metadata under `prefix`.
[[nodiscard]] inline mlp_config read_mlp_config(const safetensors& st,
                                                const std::string& prefix = "") {
  mlp_config c;
  const std::string_view widths = metadata_field(st, prefix + "widths", "MLP");
  for (std::size_t at = 0;;) {
    const std::size_t comma = std::min(widths.find(',', at), widths.size());
    c.widths.push_back(metadata_count(st, prefix + "widths", widths.substr(at, comma - at)));
    if (comma == widths.size()) break;
    at = comma + 1;
  }
  // An unknown name is the file's fault here, not the caller's: say which file and key.
  const std::string& act = metadata_field(st, prefix + "activation", "MLP");
  try {
    c.hidden = parse_activation(act);
  } catch (const error& e) {
    throw format_error::create(st.source(), "",
                               "metadata '" + prefix + "activation': " + std::string(e.what()));
  }
  c.film_dim =
      metadata_count(st, prefix + "film_dim", metadata_field(st, prefix + "film_dim", "MLP"));
  return c;
}

// Checks that `st` holds every tensor an MLP of this architecture needs, with its dtype and
// shape — before a network is allocated, so a file cannot make a loader allocate more than the
// tensors it holds.
template <class Scalar>
void check_tensors(const safetensors& st, const mlp_config& c, const std::string& prefix = "") {
  const std::size_t L = c.widths.size() - 1;
  for (std::size_t l = 0; l < L; ++l) {
    const std::string at = prefix + "layers." + std::to_string(l) + ".";
    const auto in = std::int64_t(c.widths[l]), out = std::int64_t(c.widths[l + 1]);
    const std::int64_t w[] = {out, in}, b[] = {out};
    (void)st.require(at + "weight", detail::dtype_of<Scalar>, w);
    (void)st.require(at + "bias", detail::dtype_of<Scalar>, b);
    if (c.film_dim > 0 && l + 1 < L) {
      const std::int64_t f[] = {2 * out, std::int64_t(c.film_dim)}, fb[] = {2 * out};
      (void)st.require(at + "film.weight", detail::dtype_of<Scalar>, f);
      (void)st.require(at + "film.bias", detail::dtype_of<Scalar>, fb);
    }
  }
}

// Overwrites the network's parameters from `st`; every tensor's presence, dtype and shape is
// checked against the network (a mismatch names the tensor), and so is the architecture in
// the metadata where the file has one (an MLP saved with another activation is refused).
template <class Scalar>
void get(const safetensors& st, mlp<Scalar>& net, const std::string& prefix = "") {
  if (st.metadata().contains(prefix + "widths")) {
    const mlp_config stored = read_mlp_config(st, prefix);
    const mlp_config& c = net.config();
    if (stored.widths != c.widths || stored.hidden != c.hidden || stored.film_dim != c.film_dim)
      throw format_error::create(
          st.source(), "",
          "the MLP '" + prefix +
              "' in the file has another architecture (widths, activation or film_dim)");
  }
  check_tensors<Scalar>(st, net.config(), prefix);
  for (std::size_t l = 0; l < net.layers(); ++l) {
    const std::string at = prefix + "layers." + std::to_string(l) + ".";
    net.weight(l) =
        st.get_matrix<Scalar>(at + "weight", net.weight(l).rows(), net.weight(l).cols());
    net.bias(l) = st.get_vector<Scalar>(at + "bias", net.bias(l).size());
    if (net.film(l)) {
      net.film_weight(l) = st.get_matrix<Scalar>(at + "film.weight", net.film_weight(l).rows(),
                                                 net.film_weight(l).cols());
      net.film_bias(l) = st.get_vector<Scalar>(at + "film.bias", net.film_bias(l).size());
    }
  }
}

template <class Scalar>
void save(const mlp<Scalar>& net, const std::filesystem::path& file) {
  safetensors st(file.string());
  put(st, net);
  write_safetensors(file, st);
}

template <class Scalar = float>
[[nodiscard]] mlp<Scalar> load_mlp(const std::filesystem::path& file) {
  const safetensors st = read_safetensors(file);
  const mlp_config c = read_mlp_config(st);
  if (c.widths.size() < 2)
    throw format_error::create(st.source(), "", "an MLP needs at least two widths");
  check_tensors<Scalar>(st, c);
  mlp<Scalar> net(c);
  get(st, net);
  return net;
}

}  // namespace ltldiff::nn

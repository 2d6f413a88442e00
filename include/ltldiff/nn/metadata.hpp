// ltldiff/nn/metadata.hpp — reading a model's architecture from safetensors metadata: the
// string entries the writers (nn::put, diffusion::put) store beside the tensors. Missing or
// malformed entries are format_errors naming the file and the key.
#pragma once

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <system_error>

#include "ltldiff/error.hpp"
#include "ltldiff/nn/safetensors.hpp"

namespace ltldiff::nn {

// The metadata entry `key`; `what` names the kind of model expected ("MLP", "model"), for
// "file: no metadata 'widths' (not an ltldiff MLP?)".
[[nodiscard]] inline const std::string& metadata_field(const safetensors& st,
                                                       const std::string& key,
                                                       std::string_view what) {
  const auto it = st.metadata().find(key);
  if (it == st.metadata().end())
    throw format_error::create(
        st.source(), "", "no metadata '" + key + "' (not an ltldiff " + std::string(what) + "?)");
  return it->second;
}

// `text` (the entry `key`) as a count: decimal digits only, below 2^31, so a size that could
// overflow later arithmetic is refused.
[[nodiscard]] inline std::size_t metadata_count(const safetensors& st, const std::string& key,
                                                std::string_view text) {
  std::size_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v >= (1u << 31))
    throw format_error::create(
        st.source(), "", "metadata '" + key + "' has a bad entry '" + std::string(text) + "'");
  return v;
}

}  // namespace ltldiff::nn

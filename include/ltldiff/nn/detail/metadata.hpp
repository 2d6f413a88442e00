// ltldiff/nn/detail/metadata.hpp — reading model architecture from safetensors metadata.
#pragma once

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <system_error>

#include "ltldiff/error.hpp"
#include "ltldiff/nn/safetensors.hpp"

namespace ltldiff::nn::detail {

[[nodiscard]] inline const std::string& metadata_field(const safetensors& st, const std::string& key,
                                                       std::string_view what) {
  const auto it = st.metadata().find(key);
  if (it == st.metadata().end())
    throw error(st.source() + ": no metadata '" + key + "' (not an ltldiff " + std::string(what) + "?)");
  return it->second;
}

// Decimal digits only, below 2^31: a size that could overflow later arithmetic is refused.
[[nodiscard]] inline std::size_t metadata_count(const safetensors& st, const std::string& key,
                                                std::string_view text) {
  std::size_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v >= (1u << 31))
    throw error(st.source() + ": metadata '" + key + "' has a bad entry '" + std::string(text) + "'");
  return v;
}

}  // namespace ltldiff::nn::detail

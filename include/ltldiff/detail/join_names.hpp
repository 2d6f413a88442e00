// ltldiff/detail/join_names.hpp — "[a, b, c]": how every error message lists names.
#pragma once

#include <span>
#include <string>

namespace ltldiff::detail {

[[nodiscard]] inline std::string join_names(std::span<const std::string> names) {
  std::string s = "[";
  for (std::size_t i = 0; i < names.size(); ++i) s.append(i ? ", " : "").append(names[i]);
  return s + "]";
}

}  // namespace ltldiff::detail

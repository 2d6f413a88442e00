// tools/ltldiff/model_commands.cpp — `ltldiff tensors`: what a safetensors weight file holds.
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "ltldiff/nn/safetensors.hpp"

namespace ltldiff::cli {

int run_tensors(args& a) {
  const std::vector<std::string> pos = a.positionals(1, 1);
  const nn::safetensors st = nn::read_safetensors(pos[0]);
  std::string out;
  for (const auto& [key, value] : st.metadata()) out.append("metadata ").append(key).append(" = ").append(value).append("\n");
  std::size_t bytes = 0;
  for (const auto& [name, t] : st.tensors()) {
    out.append(name).append(" ").append(nn::to_string(t.type)).append(" [");
    for (std::size_t i = 0; i < t.shape.size(); ++i) {
      if (i) out.append(", ");
      out.append(std::to_string(t.shape[i]));
    }
    out.append("]\n");
    bytes += t.bytes.size();
  }
  out.append(std::to_string(st.tensors().size())).append(" tensors, ").append(std::to_string(bytes)).append(" bytes of data\n");
  std::cout << out;
  return 0;
}

}  // namespace ltldiff::cli

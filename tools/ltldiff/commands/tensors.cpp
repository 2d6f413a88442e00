// ltldiff tensors: what a safetensors weight file holds.
#include <iostream>
#include <string>

#include "../command.hpp"
#include "ltldiff/nn/safetensors.hpp"

namespace ltldiff::cli {
namespace tensors_command_impl {
namespace {

int run(args& a) {
  const std::vector<std::string> pos = a.positionals(1, 1);
  const nn::safetensors st = nn::read_safetensors(pos[0]);
  std::string out;
  for (const auto& [key, value] : st.metadata())
    out.append("metadata ").append(key).append(" = ").append(value).append("\n");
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
  out.append(std::to_string(st.tensors().size()))
      .append(" tensors, ")
      .append(std::to_string(bytes))
      .append(" bytes of data\n");
  std::cout << out;
  return 0;
}

}  // namespace
}  // namespace tensors_command_impl

extern const command tensors_command{
    "tensors", "list the tensors and metadata of a safetensors weight file",
    "usage: ltldiff tensors FILE.safetensors\n"
    "\n"
    "Prints each metadata entry ('metadata KEY = VALUE'), then each tensor as\n"
    "'NAME DTYPE [SHAPE]' in name order, then the totals. The whole file is checked\n"
    "(docs/safetensors.md); a malformed one is reported with the byte and tensor.\n"
    "Exit status: 0 listed, 2 error.\n",
    tensors_command_impl::run};

}  // namespace ltldiff::cli

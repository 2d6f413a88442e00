// ltldiff/nn/fwd.hpp — declarations of the neural-network module's main types and defaults.
#pragma once

#include <cstdint>

namespace ltldiff::nn {

enum class activation : std::uint8_t;
enum class init_scheme : std::uint8_t;
struct mlp_config;
template <class Scalar = float> class mlp;
template <class Scalar = float> class mlp_workspace;
template <class Scalar = float> class mlp_tape;
template <class Scalar = float> class adam;
template <class Scalar = float> class ema;
class safetensors;

}  // namespace ltldiff::nn

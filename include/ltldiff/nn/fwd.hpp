// ltldiff/nn/fwd.hpp — declarations of the neural-network module's main types, and the one
// place their default template arguments are given (the defining headers include this file).
#pragma once

#include <cstdint>

namespace ltldiff::nn {

enum class activation : std::uint8_t;
enum class init_scheme : std::uint8_t;
enum class dtype : std::uint8_t;
struct mlp_config;
template <class Scalar = float>
class mlp;
template <class Scalar = float>
class mlp_workspace;
template <class Scalar = float>
class mlp_tape;
template <class Scalar = float>
class adam;
template <class Scalar = float>
class ema;
template <class Scalar = float>
class normal_generator;
class safetensors;

}  // namespace ltldiff::nn

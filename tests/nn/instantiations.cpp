// Explicit instantiations: every member of the module's class templates compiles, once.
#include "ltldiff/nn.hpp"

#include <type_traits>

template class ltldiff::nn::mlp<float>;
template class ltldiff::nn::mlp<double>;
template class ltldiff::nn::adam<float>;
template class ltldiff::nn::ema<double>;
template class ltldiff::nn::normal_generator<float>;
template class ltldiff::nn::normal_generator<double>;

// The defaults of nn/fwd.hpp reach every defining header.
static_assert(std::is_same_v<ltldiff::nn::mlp<>, ltldiff::nn::mlp<float>>);
static_assert(std::is_same_v<ltldiff::nn::adam<>, ltldiff::nn::adam<float>>);
static_assert(
    std::is_same_v<ltldiff::nn::normal_generator<>, ltldiff::nn::normal_generator<float>>);
static_assert(ltldiff::nn::constants<float>::exp_clamp == 20.0f);

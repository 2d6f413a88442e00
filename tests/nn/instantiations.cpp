// Explicit instantiations: every member of the module's class templates compiles, once.
#include "ltldiff/nn.hpp"

template class ltldiff::nn::mlp<float>;
template class ltldiff::nn::mlp<double>;
template class ltldiff::nn::adam<float>;
template class ltldiff::nn::ema<double>;
template class ltldiff::nn::normal_generator<float>;
template class ltldiff::nn::normal_generator<double>;

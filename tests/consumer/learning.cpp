// Uses the learning components from outside: an MLP from nn and a noise schedule from
// diffusion, without the LTLf specification front end.
#include <ltldiff/diffusion.hpp>
#include <ltldiff/nn.hpp>

#include <iostream>
#include <random>

int main() {
  std::mt19937_64 engine(7);
  const ltldiff::nn::mlp<float> net({.widths = {3, 8, 2}}, engine);
  const Eigen::MatrixXf y = net.forward(Eigen::MatrixXf::Ones(3, 4));
  const auto schedule = ltldiff::diffusion::noise_schedule::linear(100);
  const bool ok = y.rows() == 2 && y.cols() == 4 && y.allFinite() && schedule.steps() == 100;
  std::cout << (ok ? "consumer ok" : "consumer FAILED") << '\n';
  return ok ? 0 : 1;
}

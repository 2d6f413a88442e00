// ltldiff/diffusion/network.hpp — conditioned_network: an MLP on [x ‖ c ‖ e(t)] (a sample, its
// conditioning, the sinusoidal embedding of the diffusion step). Both π_θ and g_φ are one.
// For sampling, the first layer is factored: W₀ = [W_x | W_c | W_t], and W_c c + W_t e(t) + b₀
// is computed once per sampling run (c is fixed, the steps are known), so each reverse step
// reads only W_x of the first layer.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/error.hpp"
#include "ltldiff/nn/mlp.hpp"
#include "ltldiff/nn/time_embedding.hpp"

namespace ltldiff::diffusion {

struct network_config {
  std::size_t input_size = 0;      // x
  std::size_t condition_size = 0;  // c; 0 for none
  std::size_t time_size = 64;      // e(t); even
  std::size_t output_size = 0;
  std::vector<std::size_t> hidden{256, 256};
  nn::activation act = nn::activation::mish;

  [[nodiscard]] nn::mlp_config mlp() const {
    nn::mlp_config m;
    m.widths.push_back(input_size + condition_size + time_size);
    m.widths.insert(m.widths.end(), hidden.begin(), hidden.end());
    m.widths.push_back(output_size);
    m.hidden = act;
    return m;
  }
};

template <class Scalar>
class conditioned_network {
 public:
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  // Buffers of the factored sampling path.
  struct workspace {
    nn::mlp_workspace<Scalar> net;
    matrix condition;  // W_c c (h₁ × 1 or h₁ × B)
    matrix time;       // W_t e(t_k) + b₀, one column per prepared step
  };

  template <class Engine>
  conditioned_network(network_config config, Engine& engine, Scalar output_scale = 1)
      : config_(checked(std::move(config))),
        net_(config_.mlp(), engine, nn::init_scheme::automatic, output_scale) {}
  explicit conditioned_network(network_config config)
      : config_(checked(std::move(config))), net_(config_.mlp()) {}

  [[nodiscard]] const network_config& config() const noexcept { return config_; }
  [[nodiscard]] nn::mlp<Scalar>& mlp() noexcept { return net_; }
  // bfloat16 weights for small batches (nn::mlp::set_half_weights): every layer, and of the first
  // the sample's columns W_x, the only ones a prepared step multiplies. Float networks only.
  void set_half_weights(bool on) { net_.set_half_weights(on, config_.input_size); }
  [[nodiscard]] bool half_weights() const noexcept { return net_.half_weights(); }
  [[nodiscard]] const nn::mlp<Scalar>& mlp() const noexcept { return net_; }

  // [x ‖ c ‖ e(t_j)] column by column; c has one column per sample or one for all.
  [[nodiscard]] matrix input(const Eigen::Ref<const matrix>& x, const Eigen::Ref<const matrix>& c,
                             std::span<const std::size_t> t) const {
    const Eigen::Index B = x.cols();
    check(x, c, t.size());
    const auto nx = static_cast<Eigen::Index>(config_.input_size);
    const auto nc = static_cast<Eigen::Index>(config_.condition_size);
    matrix in(nx + nc + static_cast<Eigen::Index>(config_.time_size), B);
    in.topRows(nx) = x;
    for (Eigen::Index j = 0; j < B; ++j) {
      if (nc > 0) in.col(j).segment(nx, nc) = c.col(c.cols() == 1 ? 0 : j);
      nn::write_sinusoidal_embedding(double(t[static_cast<std::size_t>(j)]),
                                     in.col(j).tail(static_cast<Eigen::Index>(config_.time_size)));
    }
    return in;
  }

  // The network's output for samples x at steps t (the plain, unfactored path).
  [[nodiscard]] matrix forward(const Eigen::Ref<const matrix>& x, const Eigen::Ref<const matrix>& c,
                               std::span<const std::size_t> t) const {
    return net_.forward(input(x, c, t));
  }

  // Factored path: prepare() once per sampling run with the conditioning and the steps that
  // will be visited, then forward_prepared(ws, x, k) at the k-th of those steps.
  void prepare(workspace& ws, const Eigen::Ref<const matrix>& c,
               std::span<const std::size_t> steps) const {
    const auto nx = static_cast<Eigen::Index>(config_.input_size);
    const auto nc = static_cast<Eigen::Index>(config_.condition_size);
    const auto nt = static_cast<Eigen::Index>(config_.time_size);
    if (c.rows() != nc || c.cols() == 0)
      throw dimension_error::create("conditioned network", "conditioning (at least one column)",
                                    {nc, std::max<Eigen::Index>(c.cols(), 1)},
                                    {c.rows(), c.cols()});
    const auto w = net_.weight(0);
    if (nc > 0)
      ws.condition.noalias() = w.middleCols(nx, nc) * c;
    else
      ws.condition = matrix::Zero(w.rows(), 1);
    matrix e(nt, static_cast<Eigen::Index>(steps.size()));
    for (std::size_t k = 0; k < steps.size(); ++k)
      nn::write_sinusoidal_embedding(double(steps[k]), e.col(static_cast<Eigen::Index>(k)));
    ws.time.noalias() = w.rightCols(nt) * e;
    ws.time.colwise() += net_.bias(0);
  }
  const matrix& forward_prepared(workspace& ws, const Eigen::Ref<const matrix>& x,
                                 std::size_t k) const {
    const Eigen::Index B = x.cols();
    check_input(x.rows());
    if (ws.time.rows() != net_.weight(0).rows() || ws.condition.rows() != net_.weight(0).rows())
      throw error::create("conditioned network: the workspace was not prepared by this network");
    if (static_cast<Eigen::Index>(k) >= ws.time.cols())
      throw error::create("conditioned network: step " + std::to_string(k) + " of " +
                          std::to_string(ws.time.cols()) + " prepared");
    if (ws.condition.cols() != 1 && ws.condition.cols() != B)
      throw dimension_error::create("conditioned network", "samples (as prepared)",
                                    ws.condition.cols(), B);
    const auto k_index = static_cast<Eigen::Index>(k);
    matrix& a = net_.first_preactivation(ws.net, B);
    net_.first_columns_product(x, a);
    if (ws.condition.cols() == 1) {
      a.colwise() += ws.condition.col(0) + ws.time.col(k_index);
    } else {
      a += ws.condition;
      a.colwise() += ws.time.col(k_index);
    }
    return net_.forward_preactivated(ws.net);
  }

 private:
  [[nodiscard]] static network_config checked(network_config c) {
    if (c.input_size == 0 || c.output_size == 0)
      throw error::create("conditioned network: input and output sizes must be positive");
    if (c.time_size == 0 || c.time_size % 2 != 0)
      throw error::create("conditioned network: time embedding size " +
                          std::to_string(c.time_size) + " is not even and positive");
    return c;
  }
  void check_input(Eigen::Index rows) const {
    if (rows != static_cast<Eigen::Index>(config_.input_size))
      throw dimension_error::create("conditioned network", "input rows", config_.input_size, rows);
  }
  void check(const Eigen::Ref<const matrix>& x, const Eigen::Ref<const matrix>& c,
             std::size_t steps) const {
    const Eigen::Index B = x.cols();
    check_input(x.rows());
    if (c.rows() != static_cast<Eigen::Index>(config_.condition_size) ||
        (config_.condition_size > 0 && c.cols() != 1 && c.cols() != B))
      throw dimension_error::create(
          "conditioned network", "conditioning (one column, or one per sample)",
          {config_.condition_size, c.cols() == 1 ? 1 : B}, {c.rows(), c.cols()});
    if (steps != static_cast<std::size_t>(B))
      throw dimension_error::create("conditioned network", "steps (one per sample)", B, steps);
  }

  network_config config_;
  nn::mlp<Scalar> net_;
};

}  // namespace ltldiff::diffusion

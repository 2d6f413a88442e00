// ltldiff/nn/mlp.hpp — a multilayer perceptron over batches (one column per sample): forward as
// one matrix product per layer, a hand-written backward pass, optional FiLM conditioning, and
// all parameters in one flat vector (so optimisers, EMA, clipping and I/O see one buffer). The
// training passes keep every buffer in the tape, reused from step to step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/error.hpp"
#include "ltldiff/nn/activation.hpp"
#include "ltldiff/nn/detail/bf16.hpp"
#include "ltldiff/nn/detail/gemm.hpp"
#include "ltldiff/nn/fwd.hpp"

namespace ltldiff::nn {

enum class init_scheme : std::uint8_t {
  automatic,  // He for relu / silu / mish, Xavier for tanh / identity
  he,         // normal, std = sqrt(2 / fan_in)
  xavier,     // uniform on ±sqrt(6 / (fan_in + fan_out))
};

struct mlp_config {
  // input, hidden..., output; at least two entries, all > 0.
  std::vector<std::size_t> widths;
  // After every hidden layer; the output layer is linear.
  activation hidden = activation::relu;
  // > 0: FiLM — every hidden layer's activated output h becomes (1 + γ) ⊙ h + β, with
  // [γ; β] = F c + f an affine map of a conditioning vector c of this size.
  std::size_t film_dim = 0;
};

// Intermediate buffers of inference; reused between calls so the hot path does not allocate.
template <class Scalar>
class mlp_workspace {
 public:
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  // Layer l's output (pre-activation until the layer has run, then activated and modulated).
  std::vector<matrix> out;
  matrix film;  // [γ; β] of the current layer
};

// What backward needs from a training forward pass, and backward's own buffers: reused between
// steps of the same shapes, so after the first step only Eigen's products allocate (their
// packing buffers).
template <class Scalar>
class mlp_tape {
 public:
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  matrix input, cond;
  std::vector<matrix> pre;   // pre-activation of each layer (the last is the output)
  std::vector<matrix> act;   // activated hidden output before FiLM (FiLM only)
  std::vector<matrix> film;  // [γ; β] of each hidden layer (FiLM only)
  std::vector<matrix> next;  // input of layer l + 1 (activated, modulated)
  // Written by backward: ∂L/∂(pre-activation) and ∂L/∂[γ; β] (FiLM only) of each hidden layer.
  std::vector<matrix> delta;
  std::vector<matrix> dfilm;
};

// Invariant: parameters() holds, for each layer l in order, W_l (out × in, column-major), b_l,
// and with FiLM F_l (2·out × film_dim, column-major), f_l; each block starts at a multiple of
// 16 scalars from the start of the vector, so with Eigen's own alignment of the vector (64 bytes
// under AVX-512, EIGEN_MAX_ALIGN_BYTES) every float weight matrix starts on a cache line.
// film_weight(l) and film_bias(l) are empty for a layer without FiLM.
template <class Scalar>
class mlp {
 public:
  using scalar = Scalar;
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using matrix_map = Eigen::Map<matrix>;
  using const_matrix_map = Eigen::Map<const matrix>;
  using vector_map = Eigen::Map<vector>;
  using const_vector_map = Eigen::Map<const vector>;

  // Weights initialised from `engine`, biases and FiLM maps zero (FiLM starts as identity).
  // `output_scale` multiplies the last layer's initial weights.
  template <class Engine>
  mlp(mlp_config config, Engine& engine, init_scheme init = init_scheme::automatic,
      Scalar output_scale = 1)
      : mlp(std::move(config)) {
    initialise(engine, init, output_scale);
  }
  // All parameters zero; for loading weights.
  explicit mlp(mlp_config config) : config_(std::move(config)) {
    if (config_.widths.size() < 2)
      throw error::create("mlp: needs at least input and output widths");
    for (std::size_t i = 0; i < config_.widths.size(); ++i)
      if (config_.widths[i] == 0)
        throw dimension_error::create("mlp: width " + std::to_string(i) + " is 0", 1, 0);
    // Sizes are multiplied in double first: a layout past 2^40 scalars (4 TB of float) is an
    // error, never a wrapped size_t.
    std::size_t at = 0;
    auto reserve = [&](std::size_t rows, std::size_t cols) {
      if (double(at) + double(rows) * double(cols) > double(std::size_t(1) << 40))
        throw dimension_error::create("mlp: more than 2^40 parameters", std::size_t(1) << 40, at);
      const std::size_t start = at;
      at = align(at + rows * cols);
      return start;
    };
    for (std::size_t l = 0; l + 1 < config_.widths.size(); ++l) {
      block b;
      b.in = config_.widths[l];
      b.out = config_.widths[l + 1];
      b.w = reserve(b.out, b.in);
      b.b = reserve(b.out, 1);
      if (film(l)) {
        b.f = reserve(2 * b.out, config_.film_dim);
        b.fb = reserve(2 * b.out, 1);
      }
      blocks_.push_back(b);
    }
    params_ = vector::Zero(static_cast<Eigen::Index>(at));
  }

  [[nodiscard]] const mlp_config& config() const noexcept { return config_; }
  [[nodiscard]] std::size_t layers() const noexcept { return blocks_.size(); }
  [[nodiscard]] std::size_t input_size() const noexcept { return config_.widths.front(); }
  [[nodiscard]] std::size_t output_size() const noexcept { return config_.widths.back(); }
  [[nodiscard]] std::size_t film_dim() const noexcept { return config_.film_dim; }
  // Layer l is followed by FiLM (hidden layers only).
  [[nodiscard]] bool film(std::size_t l) const noexcept {
    return config_.film_dim > 0 && l + 2 < config_.widths.size();
  }

  // The flat parameter vector and views of its blocks. Gradients use the same layout.
  // The mutable views drop the bfloat16 copy (set_half_weights): the weights may change.
  [[nodiscard]] vector& parameters() noexcept {
    half_.clear();
    return params_;
  }
  [[nodiscard]] const vector& parameters() const noexcept { return params_; }
  [[nodiscard]] matrix_map weight(std::size_t l) { return mat(parameters().data(), l, &block::w); }
  [[nodiscard]] const_matrix_map weight(std::size_t l) const {
    return mat(params_.data(), l, &block::w);
  }
  [[nodiscard]] vector_map bias(std::size_t l) { return vec(parameters().data(), l, &block::b); }
  [[nodiscard]] const_vector_map bias(std::size_t l) const {
    return vec(params_.data(), l, &block::b);
  }
  [[nodiscard]] matrix_map film_weight(std::size_t l) {
    return mat(parameters().data(), l, &block::f);
  }
  [[nodiscard]] const_matrix_map film_weight(std::size_t l) const {
    return mat(params_.data(), l, &block::f);
  }
  [[nodiscard]] vector_map film_bias(std::size_t l) {
    return vec(parameters().data(), l, &block::fb);
  }
  [[nodiscard]] const_vector_map film_bias(std::size_t l) const {
    return vec(params_.data(), l, &block::fb);
  }
  // The same views into a gradient (or any vector laid out like parameters()).
  [[nodiscard]] matrix_map weight_of(vector& g, std::size_t l) const {
    return mat(g.data(), l, &block::w);
  }
  [[nodiscard]] vector_map bias_of(vector& g, std::size_t l) const {
    return vec(g.data(), l, &block::b);
  }
  [[nodiscard]] matrix_map film_weight_of(vector& g, std::size_t l) const {
    return mat(g.data(), l, &block::f);
  }
  [[nodiscard]] vector_map film_bias_of(vector& g, std::size_t l) const {
    return vec(g.data(), l, &block::fb);
  }

  // ---- half-width weights (float networks) ----

  // On: keep a bfloat16 copy of every weight matrix — of the first layer, its leftmost
  // `first_columns` columns (all by default; a caller that computes the other columns' part once,
  // like diffusion::conditioned_network, passes its own count) — and use it for the inference
  // products at batches of at most half_batch_max samples, whose cost is reading the weights.
  // Accumulation stays in float (nn/detail/bf16.hpp; docs/nn.md). Off, or any mutable access to
  // the parameters, drops the copy: switch it on once the weights are final.
  static constexpr Eigen::Index half_batch_max = 8;
  void set_half_weights(bool on, std::size_t first_columns = SIZE_MAX) {
    half_.clear();
    if (!on) return;
    if constexpr (!std::is_same_v<Scalar, float>) {
      throw error::create("mlp: bfloat16 weights are for float networks");
    } else {
      const auto first = static_cast<Eigen::Index>(std::min(first_columns, input_size()));
      half_.emplace_back(weight_const(0).leftCols(first));
      for (std::size_t l = 1; l < blocks_.size(); ++l) half_.emplace_back(weight_const(l));
    }
  }
  [[nodiscard]] bool half_weights() const noexcept { return !half_.empty(); }
  // Do the products of a batch of B samples read the bfloat16 copy?
  [[nodiscard]] bool uses_half_weights(Eigen::Index batch) const noexcept {
    return !half_.empty() && batch <= half_batch_max;
  }
  // The bfloat16 copy of layer l's weights (of its first columns for l = 0).
  [[nodiscard]] const detail::bf16_matrix& half_weight(std::size_t l) const {
    if (l >= half_.size())
      throw error::create("mlp: no bfloat16 copy of layer " + std::to_string(l));
    return half_[l];
  }

  // ---- inference ----

  // Outputs (output_size × B) for inputs x (input_size × B); with FiLM, c is film_dim × B.
  [[nodiscard]] matrix forward(const Eigen::Ref<const matrix>& x) const {
    mlp_workspace<Scalar> ws;
    return forward(ws, x);
  }
  [[nodiscard]] matrix forward(const Eigen::Ref<const matrix>& x,
                               const Eigen::Ref<const matrix>& c) const {
    mlp_workspace<Scalar> ws;
    return forward(ws, x, c);
  }
  const matrix& forward(mlp_workspace<Scalar>& ws, const Eigen::Ref<const matrix>& x) const {
    check_input(x.rows(), x.cols());
    require_film(false);
    first_layer(ws, x);
    return forward_preactivated(ws);
  }
  const matrix& forward(mlp_workspace<Scalar>& ws, const Eigen::Ref<const matrix>& x,
                        const Eigen::Ref<const matrix>& c) const {
    check_input(x.rows(), x.cols());
    check_cond(c.rows(), c.cols(), x.cols());
    first_layer(ws, x);
    return run_preactivated(ws, &c);
  }

  // a = the first x.rows() columns of weight(0) times x (a already widths[1] × B, x at most
  // input_size() rows: otherwise a dimension_error), from the bfloat16 copy when it holds
  // exactly those columns and the batch is small enough.
  void first_columns_product(const Eigen::Ref<const matrix>& x, matrix& a) const {
    product(0, x, a, false);
  }

  // The first layer's pre-activation buffer (widths[1] × B), for callers that compute
  // W_0 x + b_0 themselves — e.g. from parts of x that stay constant over many calls, using
  // column blocks of weight(0). Then forward_preactivated() runs the rest.
  matrix& first_preactivation(mlp_workspace<Scalar>& ws, Eigen::Index batch) const {
    ws.out.resize(blocks_.size());
    ws.out[0].resize(static_cast<Eigen::Index>(blocks_[0].out), batch);
    return ws.out[0];
  }
  const matrix& forward_preactivated(mlp_workspace<Scalar>& ws) const {
    require_film(false);
    return run_preactivated(ws, nullptr);
  }
  const matrix& forward_preactivated(mlp_workspace<Scalar>& ws,
                                     const Eigen::Ref<const matrix>& c) const {
    return run_preactivated(ws, &c);
  }

 private:
  const matrix& run_preactivated(mlp_workspace<Scalar>& ws,
                                 const Eigen::Ref<const matrix>* c) const {
    const std::size_t L = blocks_.size();
    if (ws.out.size() != L || ws.out[0].rows() != static_cast<Eigen::Index>(blocks_[0].out) ||
        ws.out[0].cols() == 0)
      throw error::create(
          "mlp: the workspace holds no first-layer pre-activation of this network "
          "(call first_preactivation first)");
    const Eigen::Index B = ws.out[0].cols();
    if (c != nullptr) check_cond(c->rows(), c->cols(), B);
    for (std::size_t l = 0; l + 1 < L; ++l) {
      apply_activation(config_.hidden, ws.out[l]);
      if (film(l)) {
        ws.film.noalias() = film_weight(l) * *c;
        ws.film.colwise() += film_bias(l);
        const auto n = static_cast<Eigen::Index>(blocks_[l].out);
        ws.out[l].array() = ws.out[l].array() * (Scalar(1) + ws.film.topRows(n).array()) +
                            ws.film.bottomRows(n).array();
      }
      ws.out[l + 1].resize(static_cast<Eigen::Index>(blocks_[l + 1].out), B);
      product(l + 1, ws.out[l], ws.out[l + 1], true);
    }
    return ws.out[L - 1];
  }

 public:
  // ---- training ----

  // Forward pass that records what backward() needs. Returns the outputs.
  const matrix& forward(mlp_tape<Scalar>& tape, const Eigen::Ref<const matrix>& x) const {
    check_input(x.rows(), x.cols());
    require_film(false);
    tape.cond.resize(0, 0);
    tape.input = x;
    return record(tape);
  }
  const matrix& forward(mlp_tape<Scalar>& tape, const Eigen::Ref<const matrix>& x,
                        const Eigen::Ref<const matrix>& c) const {
    check_input(x.rows(), x.cols());
    check_cond(c.rows(), c.cols(), x.cols());
    tape.cond = c;
    tape.input = x;
    return record(tape);
  }

  // The tape's input buffer (input_size × batch), for trainers that assemble each batch in place
  // rather than copy it in; then forward_recorded() runs the recording pass on it.
  matrix& record_input(mlp_tape<Scalar>& tape, Eigen::Index batch) const {
    tape.input.resize(static_cast<Eigen::Index>(input_size()), batch);
    return tape.input;
  }
  const matrix& forward_recorded(mlp_tape<Scalar>& tape) const {
    check_input(tape.input.rows(), tape.input.cols());
    require_film(false);
    tape.cond.resize(0, 0);
    return record(tape);
  }
  const matrix& forward_recorded(mlp_tape<Scalar>& tape, const Eigen::Ref<const matrix>& c) const {
    check_input(tape.input.rows(), tape.input.cols());
    check_cond(c.rows(), c.cols(), tape.input.cols());
    tape.cond = c;
    return record(tape);
  }

  // Adds ∂L/∂θ to `grad` (laid out like parameters()) given dy = ∂L/∂output for the batch
  // recorded in `tape`. If dx (dc) is given it receives ∂L/∂input (∂L/∂conditioning). The
  // tape's backward buffers are reused, so repeated calls of one shape allocate nothing.
  void backward(mlp_tape<Scalar>& tape, const Eigen::Ref<const matrix>& dy, vector& grad,
                matrix* dx = nullptr, matrix* dc = nullptr) const {
    const std::size_t L = blocks_.size();
    if (tape.pre.size() != L || tape.input.rows() != static_cast<Eigen::Index>(input_size()))
      throw error::create("mlp backward: the tape was not recorded by this network");
    if (dy.rows() != static_cast<Eigen::Index>(output_size()) || dy.cols() != tape.input.cols())
      throw dimension_error::create("mlp backward", "output gradient",
                                    {output_size(), tape.input.cols()}, {dy.rows(), dy.cols()});
    if (grad.size() != params_.size()) grad = vector::Zero(params_.size());
    if (dc != nullptr) dc->setZero(tape.cond.rows(), tape.cond.cols());
    tape.delta.resize(L - 1);
    tape.dfilm.resize(L - 1);
    // The output layer reads dy where it lies; each hidden layer k then reads tape.delta[k].
    backward_layer(tape, L - 1, dy, grad, dx, dc);
    for (std::size_t l = L - 1; l-- > 0;) backward_layer(tape, l, tape.delta[l], grad, dx, dc);
  }

 private:
  struct block {
    std::size_t in = 0, out = 0;
    std::size_t w = 0, b = 0, f = 0, fb = 0;  // offsets into the flat parameter vector
  };

  [[nodiscard]] static std::size_t align(std::size_t n) noexcept { return (n + 15) / 16 * 16; }

  [[nodiscard]] Eigen::Index rows_of(std::size_t l, std::size_t block::*field) const noexcept {
    const block& b = blocks_[l];
    if (field != &block::w && field != &block::b && !film(l)) return 0;
    return static_cast<Eigen::Index>(field == &block::w || field == &block::b ? b.out : 2 * b.out);
  }
  [[nodiscard]] Eigen::Index cols_of(std::size_t l, std::size_t block::*field) const noexcept {
    if (field != &block::w && field != &block::b && !film(l)) return 0;
    return static_cast<Eigen::Index>(field == &block::w ? blocks_[l].in : config_.film_dim);
  }
  [[noreturn]] void bad_layer(std::size_t l) const {
    throw error::create("mlp: layer " + std::to_string(l) + " of " +
                        std::to_string(blocks_.size()));
  }
  template <class P>
  [[nodiscard]] auto mat(P* base, std::size_t l, std::size_t block::*field) const {
    if (l >= blocks_.size()) bad_layer(l);
    using map = std::conditional_t<std::is_const_v<P>, const_matrix_map, matrix_map>;
    return map(base + blocks_[l].*field, rows_of(l, field), cols_of(l, field));
  }
  template <class P>
  [[nodiscard]] auto vec(P* base, std::size_t l, std::size_t block::*field) const {
    if (l >= blocks_.size()) bad_layer(l);
    using map = std::conditional_t<std::is_const_v<P>, const_vector_map, vector_map>;
    return map(base + blocks_[l].*field, rows_of(l, field));
  }

  // out = W in (+ b_l), W the first in.rows() columns of W_l (out already sized): from the
  // bfloat16 copy when it holds exactly those columns and the batch is small enough.
  template <class In>
  void product(std::size_t l, const In& in, matrix& out, bool add_bias) const {
    if (!uses_half_weights(in.cols()) || half_[l].cols() != in.rows())
      return stored_weights_product(l, in, out, add_bias);
    check_product(l, in, out);
    multiply_half(half_[l], in, out);
    if (add_bias) out.colwise() += bias(l);
  }
  // The same from the weights themselves (what training differentiates): for float the weight
  // kernel (nn/detail/gemm.hpp), for double Eigen's product.
  template <class In>
  void stored_weights_product(std::size_t l, const In& in, matrix& out, bool add_bias) const {
    const auto w = weight(l);
    check_product(l, in, out);
    if constexpr (std::is_same_v<Scalar, float>) {
      detail::weight_product(w.data(), w.rows(), w.rows(), in.rows(), in.data(), in.outerStride(),
                             in.cols(), out.data(), out.outerStride(),
                             add_bias ? bias(l).data() : nullptr);
    } else {
      out.noalias() = w.leftCols(in.rows()) * in;
      if (add_bias) out.colwise() += bias(l);
    }
  }

  // The kernels write through out.data(): a wrong shape is an error, not an overrun.
  template <class In>
  void check_product(std::size_t l, const In& in, const matrix& out) const {
    const auto w = weight(l);
    if (in.rows() > w.cols())
      throw dimension_error::create("mlp",
                                    std::string("layer ")
                                        .append(std::to_string(l))
                                        .append(" input rows (at most its weights' columns)"),
                                    w.cols(), in.rows());
    if (out.rows() != w.rows() || out.cols() != in.cols())
      throw dimension_error::create(
          "mlp", std::string("layer ").append(std::to_string(l)).append(" output buffer"),
          {w.rows(), in.cols()}, {out.rows(), out.cols()});
  }

  // out = W x for the bfloat16 copy W (x: W.cols() × B; out already W.rows() × B).
  template <class X>
  static void multiply_half(const detail::bf16_matrix& w, const X& x, matrix& out) {
    if constexpr (std::is_same_v<Scalar, float>)
      w.multiply(x.data(), x.outerStride(), x.cols(), out.data(), out.outerStride());
  }
  [[nodiscard]] const_matrix_map weight_const(std::size_t l) const { return weight(l); }

  void check_input(Eigen::Index rows, Eigen::Index cols) const {
    if (rows != static_cast<Eigen::Index>(input_size()))
      throw dimension_error::create("mlp", "input rows", input_size(), rows);
    if (cols == 0) throw dimension_error::create("mlp: empty batch", 1, 0);
  }
  void check_cond(Eigen::Index rows, Eigen::Index cols, Eigen::Index batch) const {
    require_film(true);
    if (rows != static_cast<Eigen::Index>(config_.film_dim) || cols != batch)
      throw dimension_error::create("mlp", "conditioning (film_dim × batch)",
                                    {config_.film_dim, batch}, {rows, cols});
  }
  void require_film(bool given) const {
    if (given && config_.film_dim == 0)
      throw error::create("mlp: conditioning given to a network without FiLM");
    if (!given && config_.film_dim > 0 && blocks_.size() > 1)
      throw error::create("mlp: the network has FiLM; pass its conditioning (" +
                          std::to_string(config_.film_dim) + " rows)");
  }

  void first_layer(mlp_workspace<Scalar>& ws, const Eigen::Ref<const matrix>& x) const {
    product(0, x, first_preactivation(ws, x.cols()), true);
  }

  // The training forward on tape.input (and tape.cond with FiLM).
  const matrix& record(mlp_tape<Scalar>& tape) const {
    const std::size_t L = blocks_.size();
    tape.pre.resize(L);
    tape.next.resize(L - 1);
    tape.act.resize(L - 1);
    tape.film.resize(L - 1);
    for (std::size_t l = 0; l < L; ++l) {
      const matrix& in = l == 0 ? tape.input : tape.next[l - 1];
      tape.pre[l].resize(static_cast<Eigen::Index>(blocks_[l].out), in.cols());
      stored_weights_product(l, in, tape.pre[l], true);
      if (l + 1 == L) break;
      if (!film(l)) {
        activated(tape.pre[l], tape.next[l]);
        continue;
      }
      const auto n = static_cast<Eigen::Index>(blocks_[l].out);
      activated(tape.pre[l], tape.act[l]);
      tape.film[l].noalias() = film_weight(l) * tape.cond;
      tape.film[l].colwise() += film_bias(l);
      tape.next[l].array() = tape.act[l].array() * (Scalar(1) + tape.film[l].topRows(n).array()) +
                             tape.film[l].bottomRows(n).array();
    }
    return tape.pre[L - 1];
  }

  // h = act(pre) column by column, each column copied and activated while it is in cache.
  void activated(const matrix& pre, matrix& h) const {
    h.resize(pre.rows(), pre.cols());
    for (Eigen::Index j = 0; j < pre.cols(); ++j) {
      auto out = h.col(j);
      out = pre.col(j);
      apply_activation(config_.hidden, out);
    }
  }

  // Layer l's part of backward, given da = ∂L/∂(pre-activation of layer l).
  template <class Delta>
  void backward_layer(mlp_tape<Scalar>& tape, std::size_t l, const Delta& da, vector& grad,
                      matrix* dx, matrix* dc) const {
    const matrix& in = l == 0 ? tape.input : tape.next[l - 1];
    weight_of(grad, l).noalias() += da * in.transpose();
    bias_of(grad, l) += da.rowwise().sum();
    if (l == 0) {
      if (dx != nullptr) dx->noalias() = weight(0).transpose() * da;
      return;
    }
    const std::size_t k = l - 1;
    matrix& dh = tape.delta[k];
    dh.noalias() = weight(l).transpose() * da;  // ∂L/∂(input of layer l)
    if (film(k)) {
      const auto n = static_cast<Eigen::Index>(blocks_[k].out);
      matrix& dfilm = tape.dfilm[k];
      dfilm.resize(2 * n, dh.cols());
      dfilm.topRows(n) = dh.cwiseProduct(tape.act[k]);
      dfilm.bottomRows(n) = dh;
      film_weight_of(grad, k).noalias() += dfilm * tape.cond.transpose();
      film_bias_of(grad, k) += dfilm.rowwise().sum();
      if (dc != nullptr) dc->noalias() += film_weight(k).transpose() * dfilm;
      dh.array() *= Scalar(1) + tape.film[k].topRows(n).array();
    }
    activation_backward(config_.hidden, tape.pre[k], dh);
  }

  template <class Engine>
  void initialise(Engine& engine, init_scheme init, Scalar output_scale) {
    if (init == init_scheme::automatic)
      init = config_.hidden == activation::tanh || config_.hidden == activation::identity
                 ? init_scheme::xavier
                 : init_scheme::he;
    for (std::size_t l = 0; l < blocks_.size(); ++l) {
      const double fan_in = static_cast<double>(blocks_[l].in);
      const double fan_out = static_cast<double>(blocks_[l].out);
      const double scale = l + 1 == blocks_.size() ? static_cast<double>(output_scale) : 1.0;
      auto w = weight(l);
      // Column by column in storage order, so the draw sequence is fixed by the shapes alone
      // (the values by the standard library's distributions: the same bits within one).
      if (init == init_scheme::he) {
        std::normal_distribution<double> d(0.0, std::sqrt(2.0 / fan_in));
        for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = Scalar(scale * d(engine));
      } else {
        const double a = std::sqrt(6.0 / (fan_in + fan_out));
        std::uniform_real_distribution<double> d(-a, a);
        for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = Scalar(scale * d(engine));
      }
    }
  }

  mlp_config config_;
  std::vector<block> blocks_;
  vector params_;
  std::vector<detail::bf16_matrix> half_;  // set_half_weights
};

}  // namespace ltldiff::nn

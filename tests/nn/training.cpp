// The training hot path: the recording forward on an input assembled in the tape, the backward
// that reuses the tape's buffers, the chunked activation derivatives, and the one-pass AdamW
// (with clipping folded in and the moving average fused) — each against a reference written
// here the plain way.
#include <algorithm>
#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

#include <catch2/catch.hpp>

#include "ltldiff/nn/activation.hpp"
#include "ltldiff/nn/mlp.hpp"
#include "ltldiff/nn/optimizer.hpp"

using namespace ltldiff::nn;

namespace {

// Where the compiler may fuse a multiply and an add into one rounding (x86 with FMA, ARMv8),
// two spellings of one formula can differ in the last bit; elsewhere they agree exactly.
#if defined(__FP_FAST_FMA) || defined(__FP_FAST_FMAF)
constexpr bool may_contract = true;
#else
constexpr bool may_contract = false;
#endif

template <class Scalar>
using matrix_t = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <class Scalar>
using vector_t = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

template <class Derived>
void fill_normal(Eigen::DenseBase<Derived>& m, std::mt19937_64& rng, double sd) {
  std::normal_distribution<double> d(0.0, sd);
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = typename Derived::Scalar(d(rng));
}

template <class Scalar>
matrix_t<Scalar> normal(Eigen::Index r, Eigen::Index c, std::mt19937_64& rng, double sd = 1) {
  matrix_t<Scalar> m(r, c);
  fill_normal(m, rng, sd);
  return m;
}

template <class Scalar>
mlp<Scalar> random_net(mlp_config cfg, unsigned seed) {
  std::mt19937_64 rng(seed);
  mlp<Scalar> net(std::move(cfg), rng);
  // Non-zero biases and FiLM maps, so every gradient block is exercised.
  for (std::size_t l = 0; l < net.layers(); ++l) {
    auto b = net.bias(l);
    fill_normal(b, rng, 0.3);
    if (net.film(l)) {
      auto f = net.film_weight(l);
      auto fb = net.film_bias(l);
      fill_normal(f, rng, 0.3);
      fill_normal(fb, rng, 0.3);
    }
  }
  return net;
}

// Entries equal bit for bit where no contraction can differ, else within `rel` of the larger
// magnitude in the pair's block.
template <class A, class B>
bool agree(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double rel,
           bool exact = !may_contract) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  if (exact) return a == b;
  const double scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  return (a - b).cwiseAbs().maxCoeff() <= rel * std::max(scale, 1e-30);
}

// The allocating forward and backward the mlp had before its tape kept buffers: whole-matrix
// passes (bias, copy, activation), a copy of dy, fresh ∂L/∂h matrices, and the activation
// derivative through its whole-array expression path.
template <class Scalar>
struct reference_pass {
  using matrix = matrix_t<Scalar>;
  std::vector<matrix> pre, act, film, next;
  matrix input, cond;

  matrix forward(const mlp<Scalar>& net, const matrix& x, const matrix* c) {
    const std::size_t L = net.layers();
    input = x;
    if (c != nullptr) cond = *c;
    pre.assign(L, matrix());
    act.assign(L, matrix());
    film.assign(L, matrix());
    next.assign(L, matrix());
    for (std::size_t l = 0; l < L; ++l) {
      const matrix& in = l == 0 ? input : next[l - 1];
      pre[l] = net.weight(l) * in;
      pre[l].colwise() += net.bias(l);
      if (l + 1 == L) break;
      matrix h = pre[l];
      apply_activation(net.config().hidden, h);
      if (net.film(l)) {
        const Eigen::Index n = pre[l].rows();
        act[l] = h;
        film[l] = net.film_weight(l) * cond;
        film[l].colwise() += net.film_bias(l);
        h.array() =
            h.array() * (Scalar(1) + film[l].topRows(n).array()) + film[l].bottomRows(n).array();
      }
      next[l] = h;
    }
    return pre[L - 1];
  }

  void backward(const mlp<Scalar>& net, const matrix& dy, vector_t<Scalar>& grad, matrix* dx,
                matrix* dc) const {
    const std::size_t L = net.layers();
    grad = vector_t<Scalar>::Zero(net.parameters().size());
    if (dc != nullptr) *dc = matrix::Zero(cond.rows(), cond.cols());
    matrix da = dy;
    for (std::size_t l = L; l-- > 0;) {
      const matrix& in = l == 0 ? input : next[l - 1];
      net.weight_of(grad, l) += da * in.transpose();
      net.bias_of(grad, l) += da.rowwise().sum();
      if (l == 0) {
        if (dx != nullptr) *dx = net.weight(0).transpose() * da;
        break;
      }
      matrix dh = net.weight(l).transpose() * da;
      const std::size_t k = l - 1;
      if (net.film(k)) {
        const Eigen::Index n = dh.rows();
        matrix dfilm(2 * n, dh.cols());
        dfilm.topRows(n) = dh.cwiseProduct(act[k]);
        dfilm.bottomRows(n) = dh;
        net.film_weight_of(grad, k) += dfilm * cond.transpose();
        net.film_bias_of(grad, k) += dfilm.rowwise().sum();
        if (dc != nullptr) *dc += net.film_weight(k).transpose() * dfilm;
        dh.array() *= Scalar(1) + film[k].topRows(n).array();
      }
      // An expression (× 1 is exact), so the derivative takes the whole-array path.
      activation_backward(net.config().hidden, pre[k].array() * Scalar(1), dh);
      da = dh;
    }
  }
};

}  // namespace

TEST_CASE("the chunked activation derivatives equal the whole-array expressions",
          "[nn][activation][training]") {
  const activation f = GENERATE(activation::silu, activation::mish);
  INFO(to_string(f) << ", seed 3");
  std::mt19937_64 rng(3);
  // 70 × 9: chunks of 64 that straddle columns, and a remainder; values past the Mish clamp.
  Eigen::MatrixXf pre = normal<float>(70, 9, rng, 8.0);
  pre(5, 2) = 35.0f;
  pre(6, 2) = -120.0f;
  const Eigen::MatrixXf dy = normal<float>(70, 9, rng);
  Eigen::MatrixXf chunked = dy, whole = dy;
  activation_backward(f, pre, chunked);
  activation_backward(f, pre.array() * 1.0f, whole);
  CHECK(chunked.allFinite());
  CHECK(agree(chunked, whole, 1e-6));
  // A column of a matrix is contiguous too. Columns of 70 floats start unaligned, so a few
  // entries go through the scalar exp, not the SIMD one: equal to rounding.
  Eigen::MatrixXf column = dy;
  for (Eigen::Index j = 0; j < pre.cols(); ++j) {
    auto c = column.col(j);
    activation_backward(f, pre.col(j), c);
  }
  CHECK(agree(column, whole, 1e-6, false));
}

TEST_CASE("the in-place training pass agrees with finite differences past the chunk size",
          "[nn][mlp][training]") {
  const activation act =
      GENERATE(activation::mish, activation::silu, activation::relu, activation::tanh);
  const std::size_t film = GENERATE(0, 3);
  INFO("activation " << to_string(act) << ", film_dim " << film << ", seed 17");
  // Hidden widths past the 64-entry activation chunk, and odd ones.
  mlp<double> net = random_net<double>({{9, 70, 33, 4}, act, film}, 17);
  std::mt19937_64 rng(18);
  const Eigen::Index B = 3;
  const Eigen::MatrixXd x = normal<double>(9, B, rng), w = normal<double>(4, B, rng);
  const Eigen::MatrixXd c =
      film > 0 ? normal<double>(Eigen::Index(film), B, rng) : Eigen::MatrixXd();
  auto loss = [&](const mlp<double>& m, const Eigen::MatrixXd& in) {
    const Eigen::MatrixXd y = film > 0 ? m.forward(in, c) : m.forward(in);
    return (y.array() * w.array()).sum();
  };

  mlp_tape<double> tape;
  net.record_input(tape, B) = x;
  const Eigen::MatrixXd y = film > 0 ? net.forward_recorded(tape, c) : net.forward_recorded(tape);
  CHECK((y - (film > 0 ? net.forward(x, c) : net.forward(x))).cwiseAbs().maxCoeff() < 1e-12);
  Eigen::VectorXd grad;
  Eigen::MatrixXd dx;
  net.backward(tape, w, grad, &dx);

  const double h = 1e-6;
  Eigen::VectorXd fd(net.parameters().size());
  for (Eigen::Index i = 0; i < fd.size(); ++i) {
    const double keep = net.parameters()[i];
    net.parameters()[i] = keep + h;
    const double up = loss(net, x);
    net.parameters()[i] = keep - h;
    const double down = loss(net, x);
    net.parameters()[i] = keep;
    fd[i] = (up - down) / (2 * h);
  }
  CHECK((grad - fd).cwiseAbs().maxCoeff() < 1e-6 * (1 + fd.cwiseAbs().maxCoeff()));
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::MatrixXd up = x, down = x;
    up.data()[i] += h;
    down.data()[i] -= h;
    CHECK(dx.data()[i] == Approx((loss(net, up) - loss(net, down)) / (2 * h)).margin(1e-6));
  }
}

TEST_CASE("the tape path gives the allocating reference's outputs and gradients",
          "[nn][mlp][training]") {
  const activation act = GENERATE(activation::mish, activation::silu, activation::relu);
  const std::size_t film = GENERATE(0, 8);
  // Widths in multiples of the SIMD width (every column starts aligned, as in the reference
  // networks), and odd ones.
  const bool aligned = GENERATE(true, false);
  const std::vector<std::size_t> widths =
      aligned ? std::vector<std::size_t>{48, 64, 80, 16} : std::vector<std::size_t>{7, 20, 9, 3};
  INFO("activation " << to_string(act) << ", film_dim " << film << ", widths "
                     << (aligned ? "aligned" : "odd") << ", seed 21");
  const mlp<float> net = random_net<float>({widths, act, film}, 21);
  std::mt19937_64 rng(22);
  const Eigen::Index B = 32;
  const Eigen::MatrixXf x = normal<float>(Eigen::Index(widths.front()), B, rng);
  const Eigen::MatrixXf dy = normal<float>(Eigen::Index(widths.back()), B, rng);
  const Eigen::MatrixXf c = normal<float>(Eigen::Index(film), B, rng);
  const Eigen::MatrixXf* cp = film > 0 ? &c : nullptr;

  reference_pass<float> ref;
  const Eigen::MatrixXf y_ref = ref.forward(net, x, cp);
  Eigen::VectorXf g_ref;
  Eigen::MatrixXf dx_ref, dc_ref;
  ref.backward(net, dy, g_ref, &dx_ref, film > 0 ? &dc_ref : nullptr);

  mlp_tape<float> tape;
  Eigen::VectorXf grad;
  Eigen::MatrixXf dx, dc;
  // Twice through one tape: the second pass reuses every buffer and must not see the first.
  for (int pass = 0; pass < 2; ++pass) {
    net.record_input(tape, B) = x;
    const Eigen::MatrixXf& y =
        film > 0 ? net.forward_recorded(tape, c) : net.forward_recorded(tape);
    // Forward: no multiply-add is fused differently, so the outputs agree exactly when aligned.
    CHECK(agree(y, y_ref, 1e-6, aligned));
    grad.setZero(net.parameters().size());
    net.backward(tape, dy, grad, &dx, film > 0 ? &dc : nullptr);
    // The chunked activation derivative is the one place a fused multiply-add can differ.
    const bool exact = aligned && (!may_contract || act == activation::relu);
    CHECK(agree(grad, g_ref, 1e-6, exact));
    CHECK(agree(dx, dx_ref, 1e-6, exact));
    if (film > 0) CHECK(agree(dc, dc_ref, 1e-6, exact));
  }
}

TEST_CASE("a tape reused across batch sizes gives a fresh tape's gradients",
          "[nn][mlp][training]") {
  const mlp<double> net = random_net<double>({{5, 24, 24, 2}, activation::mish, 0}, 5);
  std::mt19937_64 rng(6);
  mlp_tape<double> reused;
  for (const Eigen::Index B : {7, 2, 9}) {
    INFO("batch " << B << ", seed 6");
    const Eigen::MatrixXd x = normal<double>(5, B, rng), dy = normal<double>(2, B, rng);
    mlp_tape<double> fresh;
    Eigen::VectorXd a, b;
    (void)net.forward(fresh, x);
    net.backward(fresh, dy, a);
    net.record_input(reused, B) = x;
    (void)net.forward_recorded(reused);
    net.backward(reused, dy, b);
    CHECK(a == b);
  }
  CHECK_THROWS_WITH(net.forward_recorded(reused, Eigen::MatrixXd::Zero(1, 9)),
                    "mlp: conditioning given to a network without FiLM");
  (void)net.record_input(reused, 0);
  CHECK_THROWS_WITH(net.forward_recorded(reused), "mlp: empty batch");
}

namespace {

// AdamW / Adam-L2 and the moving average written element by element, as the papers state them.
template <class Scalar>
struct scalar_adam {
  adam_options<Scalar> o;
  std::vector<Scalar> m, v;
  long t = 0;

  void step(std::vector<Scalar>& p, const std::vector<Scalar>& grad, Scalar scale) {
    ++t;
    const Scalar c1 = Scalar(1) - std::pow(o.beta1, Scalar(t));
    const Scalar c2 = Scalar(1) - std::pow(o.beta2, Scalar(t));
    for (std::size_t i = 0; i < p.size(); ++i) {
      Scalar g = grad[i] * scale;
      if (o.weight_decay != 0 && !o.decoupled_weight_decay) g += o.weight_decay * p[i];
      m[i] = o.beta1 * m[i] + (1 - o.beta1) * g;
      v[i] = o.beta2 * v[i] + (1 - o.beta2) * (g * g);
      if (o.weight_decay != 0 && o.decoupled_weight_decay)
        p[i] *= Scalar(1) - o.learning_rate * o.weight_decay;
      p[i] -= o.learning_rate * (m[i] / c1) / (std::sqrt(v[i] / c2) + o.epsilon);
    }
  }
};

template <class Scalar>
void check_adam_against_scalar_loop(bool decoupled, Scalar weight_decay, bool with_average) {
  // 1,000 + 7 entries: two chunks and a remainder that is no multiple of any SIMD width.
  const Eigen::Index n = 1007;
  std::mt19937_64 rng(41);
  vector_t<Scalar> p = normal<Scalar>(n, 1, rng);
  adam_options<Scalar> o{Scalar(0.01), Scalar(0.9),  Scalar(0.999),
                         Scalar(1e-8), weight_decay, decoupled};
  adam<Scalar> opt(n, o);
  ema<Scalar> avg(p, Scalar(0.99));
  scalar_adam<Scalar> ref{o, std::vector<Scalar>(n, 0), std::vector<Scalar>(n, 0)};
  std::vector<Scalar> q(p.data(), p.data() + n), shadow = q;
  long updates = 0;
  // Float: Eigen's SIMD square root is a refined reciprocal estimate, not the correctly
  // rounded std::sqrt, so float agrees to rounding; double's SIMD square root is exact.
  const bool exact = std::is_same_v<Scalar, double> && !may_contract;
  const double rel = std::is_same_v<Scalar, double> ? 1e-13 : 1e-6;
  for (int step = 0; step < 6; ++step) {
    const vector_t<Scalar> g = normal<Scalar>(n, 1, rng);
    const Scalar scale = step % 2 == 0 ? Scalar(1) : Scalar(0.37);
    opt.step(p, g, scale, with_average ? &avg : nullptr);
    ref.step(q, std::vector<Scalar>(g.data(), g.data() + n), scale);
    if (with_average) {
      const Scalar k = Scalar(updates++);
      const Scalar d = std::min(Scalar(0.99), (1 + k) / (10 + k));
      for (Eigen::Index i = 0; i < n; ++i) shadow[i] = d * shadow[i] + (1 - d) * q[i];
    }
    CHECK(agree(p, Eigen::Map<const vector_t<Scalar>>(q.data(), n), rel, exact));
    CHECK(
        agree(opt.first_moment(), Eigen::Map<const vector_t<Scalar>>(ref.m.data(), n), rel, exact));
    CHECK(agree(opt.second_moment(), Eigen::Map<const vector_t<Scalar>>(ref.v.data(), n), rel,
                exact));
    if (with_average)
      CHECK(agree(avg.shadow(), Eigen::Map<const vector_t<Scalar>>(shadow.data(), n), rel, exact));
  }
  CHECK(opt.steps() == 6);
  CHECK(avg.updates() == (with_average ? 6 : 0));
}

}  // namespace

TEST_CASE("the one-pass adam step equals a scalar loop of the textbook update",
          "[nn][optimizer][training]") {
  const int variant = GENERATE(0, 1, 2);  // AdamW, Adam with L2, no decay
  const bool with_average = GENERATE(false, true);
  INFO("variant " << variant << ", with average " << with_average << ", seed 41");
  const bool decoupled = variant == 0;
  const double decay = variant == 2 ? 0.0 : 0.05;
  SECTION("float") {
    check_adam_against_scalar_loop<float>(decoupled, float(decay), with_average);
  }
  SECTION("double") {
    check_adam_against_scalar_loop<double>(decoupled, decay, with_average);
  }
}

TEST_CASE("a scaled, averaged adam step is the clipped step followed by the average's update",
          "[nn][optimizer][training]") {
  // What the trainers did before the passes were fused: clip_grad_norm rewrote the gradient,
  // adam stepped, ema updated — three passes; the fused step gives the same bits.
  std::mt19937_64 rng(43);
  const Eigen::Index n = 4096 + 16;
  Eigen::VectorXf p = normal<float>(n, 1, rng), q = p;
  adam<float> fused(n, adamw_options(2e-3f, 1e-2f)), plain(n, adamw_options(2e-3f, 1e-2f));
  ema<float> fused_avg(p, 0.999f), plain_avg(p, 0.999f);
  for (int step = 0; step < 4; ++step) {
    Eigen::VectorXf g = normal<float>(n, 1, rng, 0.1);
    const float norm = g.norm(), scale = norm > 1.0f ? 1.0f / norm : 1.0f;
    fused.step(p, g, scale, &fused_avg);
    (void)clip_grad_norm(g, 1.0f);
    plain.step(q, g);
    plain_avg.update(q);
    CHECK(agree(p, q, 1e-6));
    CHECK(agree(fused_avg.shadow(), plain_avg.shadow(), 1e-6));
  }
  Eigen::VectorXf wrong = Eigen::VectorXf::Zero(3);
  ema<float> small(wrong);
  CHECK_THROWS_WITH(fused.step(p, p, 1.0f, &small), "ema: parameter entries: expected 3, got 4112");
}

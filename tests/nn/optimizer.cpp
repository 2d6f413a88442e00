#include "ltldiff/nn/optimizer.hpp"

#include <cmath>

#include <catch2/catch.hpp>

using namespace ltldiff::nn;
using vector = Eigen::VectorXd;

TEST_CASE("adam's first steps match the update written out by hand", "[nn][optimizer]") {
  vector p(2), g(2);
  p << 1.0, -2.0;
  g << 0.5, -4.0;
  adam<double> opt(2, {0.1, 0.9, 0.999, 1e-8, 0, false});
  opt.step(p, g);
  // Step 1: m̂ = g, v̂ = g², so the update is lr · g / (|g| + ε) = ±lr.
  CHECK(p[0] == Approx(1.0 - 0.1 * 0.5 / (0.5 + 1e-8)));
  CHECK(p[1] == Approx(-2.0 + 0.1 * 4.0 / (4.0 + 1e-8)));
  // Step 2 with the same gradient: m̂ and v̂ are still g and g².
  opt.step(p, g);
  CHECK(p[0] == Approx(1.0 - 0.2).epsilon(1e-7));
  CHECK(opt.steps() == 2);
}

TEST_CASE("adamw decays weights outside the adaptive step, adam with L2 inside",
          "[nn][optimizer]") {
  vector p = vector::Constant(1, 2.0), g = vector::Zero(1);
  adam<double> w(1, adamw_options(0.1, 0.5));
  w.step(p, g);  // zero gradient: only the decay acts, θ ← θ (1 − lr λ)
  CHECK(p[0] == Approx(2.0 * (1 - 0.05)));
  vector q = vector::Constant(1, 2.0);
  adam<double> l2(1, {0.1, 0.9, 0.999, 1e-8, 0.5, false});
  l2.step(q, g);  // the gradient becomes λθ = 1, so the first step is a full −lr
  CHECK(q[0] == Approx(2.0 - 0.1).epsilon(1e-7));
}

TEST_CASE("adam minimises a badly scaled quadratic", "[nn][optimizer]") {
  vector p(3), scale(3);
  p << 3.0, -1.0, 0.5;
  scale << 100.0, 1.0, 0.01;
  adam<double> opt(3, {0.05, 0.9, 0.999, 1e-8, 0, false});
  for (int i = 0; i < 3000; ++i) opt.step(p, scale.cwiseProduct(p));
  CHECK(p.cwiseAbs().maxCoeff() < 1e-2);
}

TEST_CASE("gradient clipping bounds the norm and keeps the direction", "[nn][optimizer]") {
  vector g(2);
  g << 3.0, 4.0;
  CHECK(clip_grad_norm(g, 1.0) == Approx(5.0));
  CHECK(g.norm() == Approx(1.0));
  CHECK(g[0] / g[1] == Approx(0.75));
  CHECK_THROWS_WITH(clip_grad_norm(g, 0.0), "clip_grad_norm: max_norm must be > 0");
  vector small = vector::Constant(2, 0.1);
  (void)clip_grad_norm(small, 1.0);
  CHECK(small[0] == 0.1);
}

TEST_CASE("ema follows the weights with warm-up, then at its decay", "[nn][optimizer]") {
  vector p = vector::Zero(1);
  ema<double> avg(p, 0.9);
  p[0] = 10.0;
  avg.update(p);  // k = 0: d = min(0.9, 1/10) = 0.1
  CHECK(avg.shadow()[0] == Approx(9.0));
  ema<double> plain(vector::Zero(1), 0.9, false);
  plain.update(p);
  CHECK(plain.shadow()[0] == Approx(1.0));
  for (int i = 0; i < 200; ++i) plain.update(p);
  CHECK(plain.shadow()[0] == Approx(10.0).epsilon(1e-6));
  CHECK_THROWS_WITH(plain.update(vector::Zero(2)), "ema: parameter entries: expected 1, got 2");
}

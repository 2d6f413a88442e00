// The two-agent toy task end to end: train one unconditioned denoiser per agent and the
// regressor on demonstrations, sample joint trajectories without (Base) and with LTLMAG's
// guidance, report how often "!in_b U in_a" holds, and draw both sets of samples as an SVG.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/diffusion.hpp"
#include "ltldiff/ltlf/embedding.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "number.hpp"
#include "two_agent_task.hpp"

namespace {

namespace dif = ltldiff::diffusion;
namespace ltlf = ltldiff::ltlf;

constexpr const char* usage =
    "usage: ltldiff_two_agent [--seed N] [--steps N] [--samples N] [--xi X] [--clip C] [--svg "
    "FILE]\n"
    "  --clip C  clip each step's implied clean trajectory to [-C, C] (0: off; default 1.5,\n"
    "            the demonstrations lie in [-1, 1]^2)\n";

struct options {
  std::uint64_t seed = 2025;
  std::size_t steps = 2000, samples = 200;
  double xi = 0.3;
  double clip = 1.5;
  std::string svg = "two_agent_guidance.svg";
};

// The value of a flag as a finite number in [min, max] (the tool's one number reader).
template <class T>
[[nodiscard]] bool read_number(std::string_view s, T& out, T min = ltldiff::tools::lowest_number<T>,
                               T max = std::numeric_limits<T>::max()) {
  const std::optional<T> v = ltldiff::tools::parse_number(s, min, max);
  if (v) out = *v;
  return v.has_value();
}

// Every flag takes a value; false on an unknown flag, a missing value or one out of range.
[[nodiscard]] bool parse_args(int argc, char** argv, options& o) {
  for (int i = 1; i < argc; i += 2) {
    if (i + 1 >= argc) return false;
    const std::string_view flag = argv[i], value = argv[i + 1];
    bool ok = false;
    if (flag == "--seed")
      ok = read_number(value, o.seed);
    else if (flag == "--steps")
      ok = read_number<std::size_t>(value, o.steps, 1);
    else if (flag == "--samples")
      ok = read_number<std::size_t>(value, o.samples, 1);
    else if (flag == "--xi")
      ok = read_number(value, o.xi, 0.0);
    else if (flag == "--clip")
      ok = read_number(value, o.clip, 0.0);
    else if (flag == "--svg") {
      o.svg = value;
      ok = !value.empty();
    }
    if (!ok) return false;
  }
  return true;
}

// The exact LTLf verdict of each joint sample (one per column).
[[nodiscard]] std::vector<bool> verdicts(dif::satisfaction<float>& sat,
                                         const Eigen::MatrixXf& joint) {
  std::vector<bool> out;
  for (Eigen::Index j = 0; j < joint.cols(); ++j)
    out.push_back(sat.satisfied({joint.col(j).data(), std::size_t(joint.rows())}));
  return out;
}

[[nodiscard]] std::string rate(const std::vector<bool>& ok) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3)
    << double(std::ranges::count(ok, true)) / double(ok.size());
  return s.str();
}

// World [-1.6, 1.6] × [-0.4, 1.6], y up, at a fixed 150 px per unit: both panels share one
// scale so the two sets of samples compare by eye.
constexpr double scale = 150, panel_w = 3.2 * scale, panel_h = 2.0 * scale;
constexpr double margin = 20, title_h = 30, caption_h = 50;
constexpr std::array<const char*, 2> colour{"#1f5fbf", "#d0402a"};  // agent 0, agent 1

struct panel {
  double left, top;
  [[nodiscard]] double px(double x) const { return left + (x + 1.6) * scale; }
  [[nodiscard]] double py(double y) const { return top + (1.6 - y) * scale; }
};

void draw_panel(std::ostream& out, const panel& p, int id, const std::string& title,
                const Eigen::MatrixXf& joint, const std::vector<bool>& ok) {
  out << "<text x='" << p.left + panel_w / 2 << "' y='" << p.top - 10
      << "' text-anchor='middle' font-size='16'>" << title << "</text>\n"
      << "<clipPath id='c" << id << "'><rect x='" << p.left << "' y='" << p.top << "' width='"
      << panel_w << "' height='" << panel_h << "'/></clipPath>\n"
      << "<rect x='" << p.left << "' y='" << p.top << "' width='" << panel_w << "' height='"
      << panel_h << "' fill='white' stroke='#888'/>\n";
  // Region n is agent n's goal, so it takes that agent's colour.
  const std::array<Eigen::Vector2f, 2> goal{toy::goal_a, toy::goal_b};
  for (std::size_t n = 0; n < toy::agents; ++n)
    out << "<circle cx='" << p.px(goal[n].x()) << "' cy='" << p.py(goal[n].y()) << "' r='"
        << toy::radius * scale << "' fill='" << colour[n] << "' fill-opacity='0.12' stroke='"
        << colour[n] << "'/>\n";
  // Samples over the regions, so the eye sees where they end; clipped to the world box.
  out << "<g clip-path='url(#c" << id
      << ")' fill='none' stroke-width='1.2' stroke-opacity='0.3'>\n";
  const ltldiff::trajectory::joint_layout l = toy::layout();
  for (Eigen::Index j = 0; j < joint.cols(); ++j)
    for (std::size_t n = 0; n < toy::agents; ++n) {
      out << "<polyline stroke='" << colour[n] << "'"
          << (ok[std::size_t(j)] ? "" : " stroke-dasharray='5 4'") << " points='";
      for (std::size_t h = 0; h < l.horizon; ++h)
        out << p.px(joint(Eigen::Index(l.index(n, h, 0)), j)) << ','
            << p.py(joint(Eigen::Index(l.index(n, h, 1)), j)) << ' ';
      out << "'/>\n";
    }
  out << "</g>\n";
  // Labels and the start last, so the bundles of samples do not hide them.
  for (std::size_t n = 0; n < toy::agents; ++n)
    out << "<text x='" << p.px(goal[n].x()) << "' y='" << p.py(goal[n].y()) + 7
        << "' text-anchor='middle' font-size='20' font-weight='bold' fill='" << colour[n] << "'>"
        << "AB"[n] << "</text>\n";
  out << "<circle cx='" << p.px(toy::start.x()) << "' cy='" << p.py(toy::start.y())
      << "' r='5' fill='black'/>\n<text x='" << p.px(toy::start.x()) << "' y='"
      << p.py(toy::start.y()) + 22 << "' text-anchor='middle' font-size='13'>start</text>\n";
}

}  // namespace

int main(int argc, char** argv) {
  options o;
  if (!parse_args(argc, argv, o)) {
    std::cerr << usage;
    return 2;
  }
  // Opened before training, so a bad path fails at once rather than after minutes.
  std::ofstream svg(o.svg);
  if (!svg) {
    std::cerr << "ltldiff_two_agent: cannot open " << o.svg << " for writing\n";
    return 1;
  }

  // The sizes and order of random draws of tests/diffusion/ltlmag.cpp, so seed 2025 with
  // 2000 steps trains the very models that test checks.
  ltlf::formula_store store;
  const ltlf::formula f = ltlf::parse(store, toy::formula_text);
  const dif::noise_schedule schedule = dif::noise_schedule::squared_cosine(50);
  std::mt19937_64 rng(o.seed);
  const Eigen::MatrixXf demos = toy::demonstrations(2000, rng);
  dif::satisfaction<float> sat{store, f, toy::predicates(), toy::layout()};
  const std::vector<float> e = ltlf::embed<float>(store, f, {"in_a", "in_b"}, 128);
  const Eigen::MatrixXf z = Eigen::Map<const Eigen::VectorXf>(e.data(), 128);
  dif::regressor<float> g{
      dif::regressor_config{2 * 16, 128, 32, {128, 128}, ltldiff::nn::activation::mish, true}, rng};
  const dif::train_options t{.steps = o.steps,
                             .batch = 128,
                             .learning_rate = 1e-3,
                             .ema_decay = 0.995,
                             .log_every = 500,
                             .log = &std::cout};
  std::vector<dif::denoiser<float>> pi;
  for (std::size_t n = 0; n < toy::agents; ++n) {
    std::cout << "training agent " << n << " policy\n";
    pi.emplace_back(dif::denoiser_config{16, 0, 0, 32, {128, 128}, ltldiff::nn::activation::mish},
                    rng);
    const dif::denoiser_dataset<float> d{demos.middleRows(Eigen::Index(16 * n), 16),
                                         Eigen::MatrixXf(0, 1)};
    (void)train(pi.back(), schedule, d, t, rng);
  }
  std::cout << "training regressor\n";
  dif::regressor_data<float> data(demos, z, sat, schedule);
  (void)train(g, data, t, rng);

  const std::array<const dif::denoiser<float>*, 2> policies{&pi[0], &pi[1]};
  const dif::sampler_options so{.guidance = {.xi = o.xi}, .clip_sample = o.clip};
  dif::ltlmag_sampler<toy::trajectory, 2> base(policies, nullptr, dif::ddpm_plan(schedule), so);
  dif::ltlmag_sampler<toy::trajectory, 2> guided(policies, &g, dif::ddpm_plan(schedule), so);
  // Both samplers draw the same noise, so the difference between them is the guidance alone.
  std::mt19937_64 a = rng, b = rng;
  const Eigen::MatrixXf none(0, 2);
  const Eigen::MatrixXf unguided_x = base.sample(a, Eigen::Index(o.samples), z, none);
  const Eigen::MatrixXf guided_x = guided.sample(b, Eigen::Index(o.samples), z, none);
  const std::vector<bool> demo_ok = verdicts(sat, demos), unguided_ok = verdicts(sat, unguided_x),
                          guided_ok = verdicts(sat, guided_x);
  std::cout << "formula " << toy::formula_text << "\n"
            << "demonstrations: satisfaction " << rate(demo_ok) << "\n"
            << "unguided (Base): satisfaction " << rate(unguided_ok) << "\n"
            << "guided (LTLMAG, xi " << o.xi << "): satisfaction " << rate(guided_ok) << "\n";

  std::ostringstream xi;
  xi << o.xi;
  const double width = 2 * panel_w + 3 * margin, height = title_h + panel_h + caption_h + margin;
  svg << std::fixed << std::setprecision(1)
      << "<?xml version='1.0' encoding='UTF-8'?>\n<svg xmlns='http://www.w3.org/2000/svg' width='"
      << width << "' height='" << height << "' font-family='sans-serif'>\n<rect width='100%' "
      << "height='100%' fill='white'/>\n";
  draw_panel(svg, {margin, title_h + 5}, 0, "unguided (Base)", unguided_x, unguided_ok);
  draw_panel(svg, {2 * margin + panel_w, title_h + 5}, 1, "guided (LTLMAG, ξ = " + xi.str() + ")",
             guided_x, guided_ok);
  const double y = title_h + 5 + panel_h + 22;
  svg << "<text x='" << width / 2 << "' y='" << y << "' text-anchor='middle' font-size='14'>"
      << "φ = " << toy::formula_text << "   satisfaction: Base " << rate(unguided_ok) << ", LTLMAG "
      << rate(guided_ok) << ", demonstrations " << rate(demo_ok) << "</text>\n"
      << "<text x='" << width / 2 << "' y='" << y + 20 << "' text-anchor='middle' font-size='12'>"
      << "<tspan fill='" << colour[0] << "'>agent 0 (to A)</tspan>, <tspan fill='" << colour[1]
      << "'>agent 1 (to B)</tspan>; solid: the joint sample satisfies φ, dashed: it violates φ"
      << "</text>\n</svg>\n";
  svg.close();
  if (!svg) {
    std::cerr << "ltldiff_two_agent: cannot write " << o.svg << "\n";
    return 1;
  }
  std::cout << "wrote " << o.svg << "\n";
}

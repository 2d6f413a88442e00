#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <random>
#include <sstream>
#include <vector>

#include <catch2/catch.hpp>

#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/arm/write_dataset.hpp"
#include "ltldiff/policy/guidance.hpp"
#include "ltldiff/policy/rollout.hpp"
#include "ltldiff/policy/training.hpp"

using namespace ltldiff;

namespace {

struct scratch_dataset {
  std::filesystem::path dir;
  scratch_dataset(const arm::task& t, std::size_t demos, arm::generator g) {
    dir = std::filesystem::temp_directory_path() /
          ("ltldiff_guidance_test_" + std::to_string(std::random_device{}()));
    arm::generation_request q;
    q.kind = g;
    q.demos = demos;
    (void)arm::write_dataset(t, q, dir, false, [](const auto&) {});
  }
  ~scratch_dataset() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

// Policies whose normalisers are the dataset's (a few training steps: the weights do not
// matter here).
policy::policy_set quick_policies(const scratch_dataset& d, bool conditioned = false) {
  policy::policy_training o;
  o.conditioned = conditioned;
  o.hidden = {32};
  o.train.steps = 2;
  o.train.batch = 8;
  return policy::train_policies(d.dir, o, 3);
}

// The world after `steps` steps of the scripted solution of `seed`, with the margins of every
// state so far.
struct midway {
  arm::world world;
  std::vector<double> history;
};
midway scripted_midway(const arm::task& t, std::uint64_t seed, std::size_t steps) {
  const arm::episode e = arm::run_script(t, seed);
  std::mt19937_64 engine(seed);
  midway m{arm::world(t.make_scene(engine)), {}};
  const std::size_t P = t.propositions.size();
  for (std::size_t s = 0;; ++s) {
    m.history.resize((s + 1) * P);
    (void)policy::state_margins(t, m.world, std::span(m.history).subspan(s * P, P));
    if (s == steps) break;
    m.world.step(e.actions.at(s));
  }
  return m;
}

}  // namespace

// Where no joint reaches its velocity limit the chunk's states are exactly its targets, so the
// score's gradient is its derivative: central differences along random joint directions.
TEST_CASE("the chunk score's gradient is its derivative within the velocity limits",
          "[policy][guidance][gradient]") {
  const arm::task& t = arm::find_task("lift_barrier");
  const scratch_dataset d(t, 2, arm::generator::baseline);
  const policy::policy_set p = quick_policies(d);
  const policy::task_formulas fs(t);
  policy::chunk_scorer score(t, p, fs.formulas[0], {.temperature = 0.05, .bottom = -1});
  for (const std::size_t at : {10u, 30u, 50u}) {
    INFO("after " << at << " scripted steps");
    const midway m = scripted_midway(t, 11, at);
    score.set_history(m.history);
    // Targets that move every joint 0.005 rad per step from where it is: within the velocity
    // limits (≥ 0.13), and gently enough that the carried barrier stays held (a dropped object
    // lies where the earlier targets left it, a dependence the per-state gradient leaves out).
    const std::size_t A = 2, n = p.chunk.chunk_size();
    std::mt19937_64 rng(at);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXf x(Eigen::Index(A * n));
    std::vector<double> dir(A * n, 0.0);
    for (std::size_t i = 0; i < A; ++i) {
      Eigen::MatrixXf chunk(Eigen::Index(n), 1);
      Eigen::VectorXd step(7);
      for (int j = 0; j < 7; ++j) step[j] = 0.005 * u(rng);
      for (std::size_t h = 0; h < p.chunk.horizon; ++h) {
        for (int j = 0; j < 7; ++j)
          chunk(Eigen::Index(h * 8) + j, 0) = float(m.world.arm(i).q[j] + double(h + 1) * step[j]);
        chunk(Eigen::Index(h * 8 + 7), 0) = float(m.world.arm(i).command);
        for (int j = 0; j < 7; ++j) dir[i * n + h * 8 + std::size_t(j)] = u(rng);
      }
      p.agents[i].action.apply(chunk);
      x.segment(Eigen::Index(i * n), Eigen::Index(n)) = chunk;
    }
    std::vector<float> grad(x.size());
    const double rho = score.score(m.world, std::span(x.data(), std::size_t(x.size())), grad);
    const double h = 1e-3;
    Eigen::VectorXf plus = x, minus = x;
    for (Eigen::Index k = 0; k < x.size(); ++k) {
      plus[k] += float(h * dir[std::size_t(k)]);
      minus[k] -= float(h * dir[std::size_t(k)]);
    }
    const double up = score.score(m.world, std::span(plus.data(), std::size_t(plus.size())), {});
    const double down =
        score.score(m.world, std::span(minus.data(), std::size_t(minus.size())), {});
    const double fd = (up - down) / (2 * h);
    double along = 0;
    for (std::size_t k = 0; k < grad.size(); ++k) along += double(grad[k]) * dir[k];
    INFO("rho " << rho << ", gradient along the direction " << along << ", differences " << fd);
    CHECK(std::isfinite(rho));
    CHECK(std::abs(fd) > 2e-6);  // the chunk moves the score
    CHECK(std::abs(along - fd) <= 1e-2 * std::abs(fd) + 1e-8);
    for (std::size_t i = 0; i < A; ++i)  // the gripper commands get none
      for (std::size_t hh = 0; hh < p.chunk.horizon; ++hh) CHECK(grad[i * n + hh * 8 + 7] == 0.0f);
  }
}

TEST_CASE("agents' policies trained on two threads are those trained on one",
          "[policy][training]") {
  const arm::task& t = arm::find_task("lift_barrier");
  const scratch_dataset d(t, 2, arm::generator::baseline);
  policy::policy_training o;
  o.hidden = {32};
  o.train.steps = 20;
  o.train.batch = 16;
  std::ostringstream one_log, two_log;
  const policy::policy_set one = policy::train_policies(d.dir, o, 4, &one_log, 1);
  const policy::policy_set two = policy::train_policies(d.dir, o, 4, &two_log, 2);
  REQUIRE(two.agents.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(two.agents[i].network.network().mlp().parameters() ==
          one.agents[i].network.network().mlp().parameters());
    CHECK(two.agents[i].observation.offset == one.agents[i].observation.offset);
  }
  CHECK(one.agents[0].network.network().mlp().parameters() !=
        one.agents[1].network.network().mlp().parameters());
  CHECK(two_log.str() == one_log.str());  // each agent's lines, in agent order
  CHECK(one_log.str().find("training panda-1's policy") != std::string::npos);

  // The trainer's progress lines on a stream of their own: the same text as from one job, on
  // that stream only (never written from two threads at once).
  o.train.log_every = 10;
  std::ostringstream one_own, one_trainer, two_own, two_trainer;
  o.train.log = &one_trainer;
  (void)policy::train_policies(d.dir, o, 4, &one_own, 1);
  o.train.log = &two_trainer;
  (void)policy::train_policies(d.dir, o, 4, &two_own, 2);
  CHECK(one_own.str() == one_log.str());
  CHECK(two_own.str() == one_own.str());
  // Each line ends in a measured rate ("  12.3 steps/s"); the rest — step, loss — is the same
  // bits.
  const auto without_rates = [](const std::ostringstream& s) {
    std::istringstream in(s.str());
    std::string out;
    for (std::string line; std::getline(in, line);)
      out.append(line.substr(0, line.rfind("  "))).append("\n");
    return out;
  };
  CHECK(without_rates(two_trainer) == without_rates(one_trainer));
  const std::string trainer_lines = without_rates(one_trainer);
  CHECK(std::count(trainer_lines.begin(), trainer_lines.end(), '\n') == 4);  // 2 agents × 2
}

TEST_CASE("the guidance pool: every window's chunk noised, scored, conditioned",
          "[policy][guidance]") {
  const arm::task& t = arm::find_task("lift_barrier");
  const scratch_dataset d(t, 3, arm::generator::ltlf);
  const policy::policy_set p = quick_policies(d);
  const policy::task_formulas fs(t);
  const arm::dataset_manifest m = arm::read_manifest(d.dir);
  std::size_t windows = 0;
  for (const arm::demo_entry& e : m.episodes) windows += std::size_t(e.steps);
  policy::guide_training o;
  o.draws = 2;
  std::mt19937_64 probe_engine(1);
  const arm::world probe(t.make_scene(probe_engine));
  const policy::condition_layout layout{2, std::size_t(probe.observation_size()), fs.max_states};
  const auto schedule = diffusion::noise_schedule::squared_cosine(p.schedule_steps);
  const policy::guidance_pool pool =
      policy::make_guidance_pool(t, p, fs, d.dir, o, layout, schedule, 5);
  REQUIRE(pool.samples() == Eigen::Index(2 * windows));
  REQUIRE(pool.joint_size() == Eigen::Index(2 * p.chunk.chunk_size()));
  std::size_t zero = 0;
  for (Eigen::Index j = 0; j < pool.samples(); ++j) {
    const double norm = pool.targets().col(j).norm();
    if (norm == 0)
      ++zero;
    else
      CHECK(norm == Approx(1).epsilon(1e-5));
  }
  CHECK(zero < std::size_t(pool.samples()) / 2);
  // Each episode is told its own formula: its z_φ heads the condition; the DFA state is one-hot.
  diffusion::regressor_data<float>::batch b;
  std::mt19937_64 engine(2);
  pool.draw(engine, 64, b);
  for (Eigen::Index j = 0; j < 64; ++j) {
    const auto onehot = b.conditions.col(j).tail(Eigen::Index(fs.max_states));
    CHECK(onehot.sum() == 1.0f);
    CHECK(onehot.maxCoeff() == 1.0f);
    bool known = false;
    for (const arm::compiled_formula& f : fs.formulas)
      known = known || std::abs(b.conditions(0, j) - float(f.embedding[0])) < 1e-6f;
    CHECK(known);
  }
  SECTION("g_phi learns the pool, and its file gives it back") {
    policy::guide_training small = o;
    small.hidden = {64, 64};
    small.train.steps = 300;
    small.train.batch = 64;
    diffusion::train_report report;
    const policy::chunk_guide g = policy::train_guide(t, p, d.dir, small, 5, nullptr, &report);
    double first = 0, last = 0;
    for (std::size_t k = 0; k < 30; ++k) first += report.losses[k], last += report.losses[299 - k];
    CHECK(last < 0.8 * first);
    const policy::chunk_guide back = policy::guide_from_safetensors(policy::to_safetensors(g));
    CHECK(back.layout.size() == g.layout.size());
    CHECK(back.options.temperature == g.options.temperature);
    CHECK(back.regressor.network().mlp().parameters() == g.regressor.network().mlp().parameters());
    // A guided rollout: deterministic, and guidance changes the actions.
    policy::rollout_options ro;
    ro.max_steps = 12;
    ro.sampling_steps = 4;
    const std::vector<std::uint64_t> seeds{1, 2};
    const std::vector<std::size_t> paper{0};
    const auto run = [&](const policy::chunk_guide* guide) {
      return policy::run_episodes(t, p, guide, fs, paper, seeds, ro, [](auto...) {});
    };
    const auto guided = run(&g), again = run(&g), plain = run(nullptr);
    CHECK(guided[0].episode.actions == again[0].episode.actions);
    CHECK(guided[0].episode.actions != plain[0].episode.actions);
  }
}

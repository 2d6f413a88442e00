#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/policy/chunk_policy.hpp"
#include "ltldiff/policy/rollout.hpp"
#include "ltldiff/policy/training.hpp"
#include "untrained_policies.hpp"

using namespace ltldiff;
using policy::normalizer;

TEST_CASE("normalisers fit moments and ranges with their floors", "[policy][normalizer]") {
  Eigen::MatrixXf x(3, 4);
  x << 1, 2, 3, 6,  //
      0, 0, 0, 0,   //
      -1, 1, -1, 1;
  const normalizer m = normalizer::moments(x, 0.5f);
  CHECK(m.offset(0) == Approx(3.0));
  CHECK(m.scale(0) == Approx(std::sqrt((4.0 + 1 + 0 + 9) / 4)));
  CHECK(m.offset(1) == 0.0f);
  CHECK(m.scale(1) == 0.5f);  // constant: the floor
  CHECK(m.scale(2) == Approx(1.0));
  const normalizer r = normalizer::range(x, 0.25f);
  CHECK(r.offset(0) == Approx(3.5));
  CHECK(r.scale(0) == Approx(2.5));
  CHECK(r.scale(1) == 0.25f);
  Eigen::MatrixXf y = x;
  r.apply(y);
  CHECK(y.row(0).minCoeff() == Approx(-1.0));
  CHECK(y.row(0).maxCoeff() == Approx(1.0));
  SECTION("stacked steps are normalised alike, and invert undoes apply") {
    Eigen::MatrixXf two(6, 4);
    two << x, x;
    Eigen::MatrixXf back = two;
    m.apply(two);
    CHECK(two.topRows(3).isApprox(two.bottomRows(3)));
    m.invert(two);
    CHECK((two - back).cwiseAbs().maxCoeff() < 1e-6f);
  }
  Eigen::MatrixXf wrong(4, 1);
  CHECK_THROWS_WITH(m.apply(wrong), Catch::Contains("expected 3, got 4"));
  CHECK_THROWS_WITH(normalizer::moments(Eigen::MatrixXf(3, 0), 1), Catch::Contains("no samples"));
  x(1, 1) = NAN;
  CHECK_THROWS_WITH(normalizer::range(x, 1), Catch::Contains("not all finite"));
}

namespace {

// Two agents, 12 observation entries, states numbered so every window entry names its source:
// obs(t, agent, k) = 100·episode + 10·t + agent + 0.01·k; action(t, agent, d) = -(that) - d.
constexpr std::size_t entries = 12;
float numbered_obs(std::size_t e, std::size_t t, std::size_t agent, std::size_t k) {
  return float(100 * e + 10 * t + agent) + 0.01f * float(k);
}
arm::demo_arrays numbered(std::size_t episode, std::size_t steps) {
  arm::demo_arrays a;
  a.steps = steps;
  a.agents = 2;
  a.observation = entries;
  for (std::size_t t = 0; t <= steps; ++t)
    for (std::size_t i = 0; i < 2; ++i)
      for (std::size_t k = 0; k < entries; ++k) a.obs.push_back(numbered_obs(episode, t, i, k));
  for (std::size_t t = 0; t < steps; ++t)
    for (std::size_t i = 0; i < 2; ++i)
      for (std::size_t d = 0; d < 8; ++d)
        a.action.push_back(-double(100 * episode + 10 * t + i) - double(d));
  return a;
}

}  // namespace

TEST_CASE("training windows: the history before each step, the chunk from it",
          "[policy][windows]") {
  const std::vector<arm::demo_arrays> eps{numbered(0, 3), numbered(1, 2)};
  std::vector<arm::demo_entry> entries_of(2);
  entries_of[0].embedding.assign(128, 0.5);
  entries_of[1].embedding.assign(128, -2.0);
  const policy::chunk_options c{.horizon = 3, .observation_steps = 2, .execute = 2};
  const policy::agent_windows w = policy::make_windows(eps, entries_of, 1, c, true);
  // What agent 1 observes of a state: its 12 entries, then agent 0's opening and TCP (7–10).
  constexpr Eigen::Index seen = entries + 4;
  REQUIRE(w.histories.rows() == 2 * seen);
  REQUIRE(w.histories.cols() == 5);  // 3 + 2 steps
  REQUIRE(w.chunks.rows() == 24);
  REQUIRE(w.states.cols() == 7);  // 4 + 3 states
  REQUIRE(w.states.rows() == seen);
  // The same windows by direct indexing: history states max(0, t-1), t; chunk actions
  // min(t + h, T - 1).
  const auto act = [](std::size_t e, std::size_t t, std::size_t d) {
    return float(-double(100 * e + 10 * t + 1) - double(d));
  };
  Eigen::Index col = 0;
  for (std::size_t e = 0; e < 2; ++e) {
    const std::size_t T = e == 0 ? 3 : 2;
    for (std::size_t t = 0; t < T; ++t, ++col) {
      INFO("episode " << e << ", step " << t);
      for (std::size_t j = 0; j < 2; ++j) {
        const std::size_t state = j == 0 ? (t == 0 ? 0 : t - 1) : t;
        for (std::size_t k = 0; k < entries; ++k)
          CHECK(w.histories(Eigen::Index(j) * seen + Eigen::Index(k), col) ==
                numbered_obs(e, state, 1, k));
        for (std::size_t k = 0; k < 4; ++k)
          CHECK(w.histories(Eigen::Index(j) * seen + Eigen::Index(entries + k), col) ==
                numbered_obs(e, state, 0, 7 + k));
      }
      for (std::size_t h = 0; h < 3; ++h)
        for (std::size_t d = 0; d < 8; ++d)
          CHECK(w.chunks(Eigen::Index(h * 8 + d), col) == act(e, std::min(t + h, T - 1), d));
      CHECK(w.embeddings(0, col) == (e == 0 ? 0.5f : -2.0f));
    }
  }
  // Relative joints: the joint targets less the agent's joints (its first 7 entries) at step t.
  policy::chunk_options rel = c;
  rel.relative_joints = true;
  const policy::agent_windows r = policy::make_windows(eps, entries_of, 1, rel, false);
  for (std::size_t h = 0; h < 3; ++h)
    for (std::size_t d = 0; d < 8; ++d) {
      const float q = d < 7 ? numbered_obs(1, 1, 1, d) : 0.0f;  // episode 1, step 1 (column 4)
      CHECK(r.chunks(Eigen::Index(h * 8 + d), 4) == act(1, std::min<std::size_t>(1 + h, 1), d) - q);
    }
  CHECK(policy::make_windows(eps, entries_of, 0, c, false).embeddings.rows() == 0);
  CHECK_THROWS_WITH(policy::make_windows(eps, entries_of, 2, c, false),
                    Catch::Contains("cannot give windows for agent 2"));
  entries_of[1].embedding.resize(3);
  CHECK_THROWS_WITH(policy::make_windows(eps, entries_of, 0, c, true),
                    Catch::Contains("has 3 embedding numbers, not 128"));
}

namespace {

// Untrained (seeded) policies for a task: enough to test files and rollouts.
policy::policy_set random_policies(const arm::task& t, bool conditioned, std::uint64_t seed) {
  diffusion::denoiser_config c;
  c.embedding_size = conditioned ? 128 : 0;
  c.hidden = {32, 32};
  c.time_size = 16;
  return ltldiff::support::untrained_policies(
      t, {.horizon = 4, .observation_steps = 2, .execute = 3}, 20, c, seed,
      [](policy::agent_policy& a, Eigen::Index seen) {
        a.observation.offset = Eigen::VectorXf::Random(seen);
        a.observation.scale = Eigen::VectorXf::Constant(seen, 1.5f);
        a.action.offset = Eigen::VectorXf::Zero(8);
        a.action.scale = Eigen::VectorXf::Constant(8, 0.3f);
      });
}

}  // namespace

TEST_CASE("a policy set survives its safetensors file", "[policy][io]") {
  const arm::task& t = arm::find_task("lift_barrier");
  const policy::policy_set p = random_policies(t, true, 5);
  const policy::policy_set q = policy::from_safetensors(policy::to_safetensors(p));
  CHECK(q.task == "lift_barrier");
  CHECK(q.chunk == p.chunk);
  CHECK(q.schedule_steps == 20);
  // encode and decode are inverse, in either frame, at the decision's joints.
  for (const bool relative : {false, true}) {
    policy::policy_set f = random_policies(t, false, 5);
    f.chunk.relative_joints = relative;
    std::vector<double> world(f.chunk.chunk_size()), back(8), q0(7);
    for (std::size_t k = 0; k < world.size(); ++k) world[k] = 0.01 * double(k) - 0.1;
    for (std::size_t k = 0; k < 7; ++k) q0[k] = 0.2 * double(k);
    std::vector<float> x(f.chunk.chunk_size());
    f.encode(1, world.data(), q0.data(), x.data());
    for (std::size_t h = 0; h < f.chunk.horizon; ++h) {
      f.decode(1, x.data() + h * 8, q0.data(), back.data());
      for (std::size_t d = 0; d < 8; ++d) CHECK(back[d] == Approx(world[h * 8 + d]).margin(1e-6));
    }
    CHECK(policy::from_safetensors(policy::to_safetensors(f)).chunk.relative_joints == relative);
  }
  REQUIRE(q.agents.size() == 2);
  CHECK(q.conditioned());
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(q.agents[i].network.network().mlp().parameters() ==
          p.agents[i].network.network().mlp().parameters());
    CHECK(q.agents[i].observation.offset == p.agents[i].observation.offset);
    CHECK(q.agents[i].action.scale == p.agents[i].action.scale);
  }
  SECTION("a file whose parts disagree is refused by name") {
    nn::safetensors st = policy::to_safetensors(p);
    st.metadata()["policy.horizon"] = "5";
    CHECK_THROWS_WITH(policy::from_safetensors(st),
                      Catch::Contains("pi0.trajectory_size") && Catch::Contains("horizon 5"));
    st = policy::to_safetensors(p);
    st.metadata()["policy.execute"] = "9";
    CHECK_THROWS_WITH(policy::from_safetensors(st), Catch::Contains("execute must be 1 … horizon"));
    st = policy::to_safetensors(p);
    st.metadata()["policy.agents"] = "3";
    CHECK_THROWS_WITH(policy::from_safetensors(st), Catch::Contains("pi2."));
  }
}

TEST_CASE("rollouts: same seeds, same episodes; batched like alone", "[policy][rollout]") {
  const arm::task& t = arm::find_task("lift_barrier");
  const policy::policy_set p = random_policies(t, false, 9);
  policy::rollout_options o;
  o.max_steps = 40;
  o.sampling_steps = 4;
  const std::vector<std::uint64_t> seeds{3, 4, 5};
  std::size_t calls = 0;
  const policy::task_formulas fs(t);
  const std::vector<std::size_t> paper{0};
  const auto run = [&](std::span<const std::uint64_t> s) {
    return policy::run_episodes(t, p, nullptr, fs, paper, s, o,
                                [&](std::size_t, std::size_t, long) { ++calls; });
  };
  const std::vector<policy::episode_result> a = run(seeds), b = run(seeds);
  REQUIRE(a.size() == 3);
  for (std::size_t e = 0; e < 3; ++e) {
    CHECK(a[e].seed == seeds[e]);
    CHECK(a[e].episode.actions == b[e].episode.actions);
    CHECK(a[e].steps == 40);  // untrained: never succeeds
    CHECK(a[e].episode.actions.size() == 40);
    CHECK(a[e].episode.trace.front().size() == 41);
    CHECK(a[e].decisions == 14);  // ⌈40 / 3⌉
    // Alone: the same noise and observations; Eigen's products round a batch of one differently
    // from a batch of three, so the first chunk agrees to rounding.
    const std::vector<policy::episode_result> one = run(std::span(seeds).subspan(e, 1));
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t d = 0; d < 16; ++d)
        CHECK(std::abs(one[0].episode.actions[k][d] - a[e].episode.actions[k][d]) < 1e-4);
  }
  CHECK(calls == 14 * 2 + 14 * 3);
  CHECK(a[0].episode.actions != a[1].episode.actions);
  SECTION("conditioned policies are told each episode's formula") {
    const policy::policy_set conditioned = random_policies(t, true, 9);
    const std::vector<std::size_t> each{0, 1, 2};
    const auto told =
        policy::run_episodes(t, conditioned, nullptr, fs, each, seeds, o, [](auto...) {});
    const std::vector<std::size_t> second{1};
    const auto alone = policy::run_episodes(t, conditioned, nullptr, fs, second,
                                            std::span(seeds).subspan(1, 1), o, [](auto...) {});
    for (std::size_t d = 0; d < 16; ++d)
      CHECK(std::abs(told[1].episode.actions[0][d] - alone[0].episode.actions[0][d]) < 1e-4);
    // The same scene and noise told the paper's formula instead: other actions.
    const auto paper_told = policy::run_episodes(t, conditioned, nullptr, fs, paper,
                                                 std::span(seeds).subspan(1, 1), o, [](auto...) {});
    CHECK(paper_told[0].episode.actions[0] != alone[0].episode.actions[0]);
  }
  const std::vector<std::size_t> two{0, 1};
  CHECK_THROWS_WITH(
      policy::run_episodes(t, p, nullptr, fs, two, seeds, o, [](auto...) {}),
      Catch::Contains("formula indices (one, or one per episode): expected 3, got 2"));
  const policy::task_formulas pick(arm::find_task("pick_meat"));
  CHECK_THROWS_WITH(policy::run_episodes(arm::find_task("pick_meat"), p, nullptr, pick, paper,
                                         seeds, o, [](auto...) {}),
                    Catch::Contains("trained on 'lift_barrier', not on 'pick_meat'"));
}

TEST_CASE("the shield executes no candidate the monitor finds violating", "[policy][shield]") {
  // A safety task made for the test: panda-0's TCP must stay above 0.12 m (it starts at 0.17).
  // Untrained policies with joint targets within ±0.3 rad of the rest pose often cross it.
  arm::task t = arm::find_task("pick_meat");
  t.formula = "G(!p1)";
  t.variants.clear();
  t.propositions = {
      {"p1", "TCP low", "panda-0's TCP below 0.12 m",
       [](const arm::margin_context& c) { return 0.12 - arm::coordinate(c.tcp(0), 2); }}};
  policy::policy_set p = random_policies(t, false, 3);
  p.agents[0].action.offset.head<7>() = arm::panda_rest_pose().cast<float>();
  const policy::task_formulas fs(t);
  const std::vector<std::size_t> paper{0};
  std::vector<std::uint64_t> seeds(12);
  for (std::size_t k = 0; k < seeds.size(); ++k) seeds[k] = 20 + k;
  policy::rollout_options o;
  o.max_steps = 60;
  o.sampling_steps = 4;
  const auto plain = policy::run_episodes(t, p, nullptr, fs, paper, seeds, o, [](auto...) {});
  o.shield_candidates = 8;
  const auto shielded = policy::run_episodes(t, p, nullptr, fs, paper, seeds, o, [](auto...) {});
  const auto shielded_again =
      policy::run_episodes(t, p, nullptr, fs, paper, seeds, o, [](auto...) {});
  // The reference: the executed trace read directly — the TCP's height at every state.
  const auto stayed_up = [](const policy::episode_result& r) {
    const std::vector<Eigen::Vector3d>& path = r.episode.tcp_paths[0];
    return std::all_of(path.begin(), path.end(), [](const auto& x) { return x.z() >= 0.12; });
  };
  std::size_t plain_violated = 0, clean = 0;
  for (std::size_t e = 0; e < seeds.size(); ++e) {
    plain_violated += !stayed_up(plain[e]);
    CHECK(plain[e].shield_fallbacks == 0);
    CHECK(shielded[e].episode.actions == shielded_again[e].episode.actions);
    // Wherever some candidate kept φ alive, the one executed did: an episode with no fallback
    // never went below the floor, and its formula holds.
    if (shielded[e].shield_fallbacks == 0) {
      ++clean;
      CHECK(stayed_up(shielded[e]));
      CHECK(shielded[e].satisfied);
    }
  }
  CHECK(plain_violated >= 8);  // the case is real: unshielded, the floor is crossed (12 of 12)
  CHECK(clean >= 8);           // 11 of 12 here
}

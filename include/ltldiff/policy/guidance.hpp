// ltldiff/policy/guidance.hpp — the regressor g_φ of the arm world's joint action chunks and its
// training target (docs/policy.md, "Guidance"). A joint chunk is scored by the smooth robustness
// of the formula on the executed history followed by the states the chunk leads to — rolled
// through the world's own step, its propositions' margins and the arms' Jacobians — read as a
// prefix (an obligation still open at the chunk's end is pending, not violated). g* is the
// normalised gradient of that score with respect to the chunk's normalised actions; g_φ
// predicts it from the noisy chunk, the diffusion step and a condition: z_φ, every agent's
// current observation and the formula's DFA state after the history (one-hot), because the same
// chunk scores differently after different histories.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/dataset.hpp"
#include "ltldiff/arm/demo.hpp"
#include "ltldiff/arm/margin.hpp"
#include "ltldiff/arm/task.hpp"
#include "ltldiff/arm/world.hpp"
#include "ltldiff/diffusion/io.hpp"
#include "ltldiff/diffusion/regressor.hpp"
#include "ltldiff/diffusion/schedule.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/robustness.hpp"
#include "ltldiff/nn/random.hpp"
#include "ltldiff/policy/chunk_policy.hpp"

namespace ltldiff::policy {

struct guidance_options {
  double temperature = 0.01;  // smooth robustness τ (the margins are in metres and radians)
  double bottom = -1;         // ⊥: below any margin of the tasks
  bool dfa_state = true;      // give g_φ the DFA state after the history (docs/policy.md)
};

// A task's formulas compiled once (DFA, embedding), the paper's first: what the episodes of a
// rollout or the windows of a dataset are scored against.
struct task_formulas {
  std::vector<arm::compiled_formula> formulas;
  std::size_t max_states = 0;  // the largest DFA's state count: the one-hot's length

  explicit task_formulas(const arm::task& t) {
    for (const arm::task_variant& v : t.formulas()) {
      formulas.emplace_back(t, v);
      max_states = std::max(max_states, formulas.back().automaton.size());
    }
  }
  // The formula called `variant` ("paper", "panda0_first"); ltldiff::error listing them.
  [[nodiscard]] std::size_t index(std::string_view variant) const {
    std::string names;
    for (std::size_t k = 0; k < formulas.size(); ++k) {
      if (formulas[k].variant == variant) return k;
      names += (k ? ", " : "") + formulas[k].variant;
    }
    throw error::create("no formula variant '" + std::string(variant) + "' (" + names + ")");
  }
};

// The letter of a world state: bit k set where the task's proposition k holds, with its margins.
inline std::uint64_t state_margins(const arm::task& t, const arm::world& w,
                                   std::span<double> margins,
                                   std::vector<Eigen::RowVectorXd>* gradients = nullptr) {
  const arm::margin_context c(w);
  std::uint64_t letter = 0;
  if (gradients != nullptr) gradients->resize(t.propositions.size());
  for (std::size_t k = 0; k < t.propositions.size(); ++k) {
    arm::margin m = t.propositions[k].evaluate(c);
    margins[k] = m.value;
    if (m.holds()) letter |= std::uint64_t{1} << k;
    if (gradients != nullptr) (*gradients)[k] = std::move(m.gradient);
  }
  return letter;
}

// Scores joint chunks from one world state after a history (docs/policy.md, "Guidance").
// Invariant: history_ holds (states so far) × P margins, row-major, the current state last.
class chunk_scorer {
 public:
  chunk_scorer(const arm::task& t, const policy_set& p, const arm::compiled_formula& f,
               guidance_options o = {})
      : task_(&t),
        policies_(&p),
        rho_(f.store, f.phi),
        options_(o),
        names_(t.proposition_names()) {}

  // The history: margins of every state so far (P per state, the current one last).
  void set_history(std::span<const double> margins) {
    history_.assign(margins.begin(), margins.end());
  }

  // The margins (P per state) of history ‖ the chunk's states of the last score call.
  [[nodiscard]] std::span<const double> signal() const noexcept { return signal_; }

  // ρ of history ‖ the states the normalised joint chunk x leads to from `w` (copied), and
  // ∂ρ/∂x in `grad` if it is not empty. `exact`, if not null, gets the exact prefix robustness.
  double score(const arm::world& w, std::span<const float> x, std::span<float> grad,
               double* exact = nullptr) {
    const policy_set& p = *policies_;
    const std::size_t A = p.agents.size(), H = p.chunk.horizon, P = names_.size();
    constexpr std::size_t act = arm::action_size;
    const std::size_t past = history_.size() / P, T = past + H;
    signal_.resize(T * P);
    std::copy(history_.begin(), history_.end(), signal_.begin());
    arm::world sim = w;
    Eigen::VectorXd action(Eigen::Index(A * act));
    gradients_.resize(H);
    for (std::size_t h = 0; h < H; ++h) {
      for (std::size_t i = 0; i < A; ++i)
        p.decode(i, x.data() + i * p.chunk.chunk_size() + h * act, w.arm(i).q.data(),
                 action.data() + i * act);
      sim.step(action);
      (void)state_margins(*task_, sim, std::span(signal_).subspan((past + h) * P, P),
                          grad.empty() ? nullptr : &gradients_[h]);
    }
    const auto view = ltlf::signal_view<double>::row_major(signal_.data(), T, names_);
    const ltlf::robustness_options<double> smooth{
        .temperature = options_.temperature, .bottom = options_.bottom, .prefix = true};
    if (exact != nullptr)
      *exact = rho_.value(view, {.temperature = 0, .bottom = options_.bottom, .prefix = true});
    if (grad.empty()) return rho_.value(view, smooth);
    d_signal_.resize(T * P);
    const double rho = rho_.gradient(view, d_signal_.data(), smooth);
    // State h + 1 of the chunk is reached by action h: its joint targets get ∂ρ/∂q there (the
    // velocity limit passed straight through, docs/policy.md), the gripper commands none.
    std::fill(grad.begin(), grad.end(), 0.0f);
    for (std::size_t h = 0; h < H; ++h) {
      Eigen::RowVectorXd dq = Eigen::RowVectorXd::Zero(Eigen::Index(A * arm::panda_dof));
      for (std::size_t k = 0; k < P; ++k)
        if (const double d = d_signal_[(past + h) * P + k]; d != 0) dq += d * gradients_[h][k];
      for (std::size_t i = 0; i < A; ++i)
        for (int j = 0; j < arm::panda_dof; ++j)
          grad[i * p.chunk.chunk_size() + h * act + std::size_t(j)] =
              float(dq[Eigen::Index(i) * arm::panda_dof + j] * double(p.agents[i].action.scale[j]));
    }
    return rho;
  }

 private:
  const arm::task* task_;
  const policy_set* policies_;
  ltlf::robustness_evaluator<double> rho_;
  guidance_options options_;
  std::vector<std::string> names_;
  std::vector<double> history_, signal_, d_signal_;
  std::vector<std::vector<Eigen::RowVectorXd>> gradients_;
};

// The regressor's condition for one sample: [z_φ ‖ each agent's normalised observation ‖
// one-hot DFA state (if options.dfa_state)].
struct condition_layout {
  std::size_t agents = 0, observation = 0, dfa_states = 0;

  [[nodiscard]] std::size_t size() const noexcept {
    return ltlf::paper_embedding_dim + agents * observation + dfa_states;
  }
  void fill(Eigen::Ref<Eigen::VectorXf> c, const std::vector<double>& z, const policy_set& p,
            const arm::world& w, std::size_t dfa_state) const {
    c.setZero();
    for (std::size_t k = 0; k < ltlf::paper_embedding_dim; ++k) c[Eigen::Index(k)] = float(z[k]);
    for (std::size_t i = 0; i < agents; ++i) {
      // Agent i's own entries, normalised as its policy normalises them (the head of what it
      // observes).
      const auto n = Eigen::Index(observation);
      const normalizer& norm = p.agents[i].observation;
      c.segment(Eigen::Index(ltlf::paper_embedding_dim + i * observation), n) =
          ((w.observation(i).cast<float>() - norm.offset.head(n)).array() /
           norm.scale.head(n).array())
              .matrix();
    }
    if (dfa_states > 0)
      c[Eigen::Index(ltlf::paper_embedding_dim + agents * observation +
                     std::min(dfa_state, dfa_states - 1))] = 1;
  }
};

// A trained g_φ with what it needs at sampling time.
struct chunk_guide {
  diffusion::regressor<float> regressor;
  condition_layout layout;
  guidance_options options;
};

// g_φ's training samples, drawn once: for every window of the dataset (episode, step), `draws`
// noisy versions of the joint chunk at uniform diffusion steps with their targets and labels.
// Serves regressor_trainer batches (with a condition per sample).
class guidance_pool {
 public:
  using matrix = Eigen::MatrixXf;
  using batch = diffusion::regressor_data<float>::batch;

  guidance_pool(matrix noisy, matrix target, matrix conditions, std::vector<std::size_t> t,
                std::vector<float> satisfied, const diffusion::noise_schedule& s)
      : noisy_(std::move(noisy)),
        target_(std::move(target)),
        conditions_(std::move(conditions)),
        t_(std::move(t)),
        satisfied_(std::move(satisfied)),
        schedule_(&s),
        none_(conditions_.rows(), 1) {}

  [[nodiscard]] Eigen::Index joint_size() const noexcept { return noisy_.rows(); }
  [[nodiscard]] Eigen::Index samples() const noexcept { return noisy_.cols(); }
  [[nodiscard]] const diffusion::noise_schedule& schedule() const noexcept { return *schedule_; }
  // Not read: every batch carries its own conditions.
  [[nodiscard]] const matrix& embedding() const noexcept { return none_; }
  [[nodiscard]] const matrix& targets() const noexcept { return target_; }
  [[nodiscard]] std::span<const float> satisfied() const noexcept { return satisfied_; }

  template <class Engine>
  void draw(Engine& engine, Eigen::Index size, batch& b) const {
    std::uniform_int_distribution<Eigen::Index> pick(0, samples() - 1);
    b.noisy.resize(noisy_.rows(), size);
    b.target.resize(target_.rows(), size);
    b.conditions.resize(conditions_.rows(), size);
    b.t.resize(std::size_t(size));
    b.satisfied.resize(std::size_t(size));
    for (Eigen::Index j = 0; j < size; ++j) {
      const Eigen::Index i = pick(engine);
      b.noisy.col(j) = noisy_.col(i);
      b.target.col(j) = target_.col(i);
      b.conditions.col(j) = conditions_.col(i);
      b.t[std::size_t(j)] = t_[std::size_t(i)];
      b.satisfied[std::size_t(j)] = satisfied_[std::size_t(i)];
    }
  }

 private:
  matrix noisy_, target_, conditions_;
  std::vector<std::size_t> t_;
  std::vector<float> satisfied_;
  const diffusion::noise_schedule* schedule_;
  matrix none_;
};

struct guide_training {
  guidance_options guidance;
  std::size_t draws = 4;  // noisy versions of each window's chunk
  std::vector<std::size_t> hidden{256, 256};
  std::size_t time_size = 64;
  diffusion::train_options train{.steps = 3000,
                                 .batch = 256,
                                 .learning_rate = 1e-3,
                                 .weight_decay = 1e-6,
                                 .clip_norm = 1.0,
                                 .ema_decay = 0.995};
  diffusion::regressor_loss_weights loss{};
};

// The pool of the dataset in `dir` for policies `p`: every episode replayed on its scene, each
// window's joint chunk (normalised as the policies' actions) noised `draws` times and scored
// from the window's state after its history, against the formula the episode was made for.
[[nodiscard]] inline guidance_pool make_guidance_pool(
    const arm::task& t, const policy_set& p, const task_formulas& fs,
    const std::filesystem::path& dir, const guide_training& o, const condition_layout& layout,
    const diffusion::noise_schedule& schedule, std::uint64_t seed) {
  const arm::dataset_manifest m = arm::read_manifest(dir);
  const std::size_t A = p.agents.size(), P = t.propositions.size(), n = p.chunk.chunk_size();
  constexpr std::size_t act = arm::action_size;
  std::seed_seq sequence{std::uint32_t(seed), std::uint32_t(seed >> 32), 0x900du};
  std::mt19937_64 engine(sequence);
  std::uniform_int_distribution<std::size_t> step(0, schedule.steps() - 1);
  nn::normal_generator<float> normal;
  std::vector<Eigen::VectorXf> noisy, target, conditions;
  std::vector<std::size_t> ts;
  std::vector<float> labels;
  std::vector<chunk_scorer> scorers;
  for (const arm::compiled_formula& f : fs.formulas) scorers.emplace_back(t, p, f, o.guidance);
  std::vector<float> grad(A * n);
  for (std::size_t e = 0; e < m.episodes.size(); ++e) {
    const arm::demo_entry& entry = m.episodes[e];
    const arm::demo_arrays a = arm::read_episode(dir, m, e);
    const std::size_t f = fs.index(entry.variant);
    const arm::compiled_formula& formula = fs.formulas[f];
    std::mt19937_64 scene_engine(entry.seed);
    arm::world w(t.make_scene(scene_engine));
    std::vector<double> history;
    std::size_t state = 0;
    for (std::size_t s = 0; s < a.steps; ++s) {
      history.resize((s + 1) * P);
      const std::uint64_t letter = state_margins(t, w, std::span(history).subspan(s * P, P));
      state = formula.automaton.next(state, letter);
      scorers[f].set_history(history);
      // The window's clean joint chunk: actions s … s + H − 1 (the last repeated), normalised.
      Eigen::VectorXf x0(Eigen::Index(A * n));
      std::vector<double> chunk(n);
      for (std::size_t i = 0; i < A; ++i) {
        for (std::size_t h = 0; h < p.chunk.horizon; ++h) {
          const std::size_t r = std::min(s + h, a.steps - 1);
          std::copy_n(a.action.data() + (r * A + i) * act, act, chunk.data() + h * act);
        }
        p.encode(i, chunk.data(), w.arm(i).q.data(), x0.data() + i * n);
      }
      Eigen::VectorXf c(Eigen::Index(layout.size()));
      layout.fill(c, entry.embedding, p, w, state);
      for (std::size_t k = 0; k < o.draws; ++k) {
        const std::size_t td = step(engine);
        Eigen::MatrixXf eps(x0.size(), 1);
        normal.fill(engine, eps);
        const double ab = schedule.alpha_bar(td);
        const Eigen::VectorXf xt =
            float(std::sqrt(ab)) * x0 + float(std::sqrt(1 - ab)) * eps.col(0);
        double exact = 0;
        (void)scorers[f].score(w, std::span(xt.data(), std::size_t(xt.size())), grad, &exact);
        Eigen::Map<Eigen::VectorXf> g(grad.data(), Eigen::Index(grad.size()));
        const float norm = g.norm();
        target.push_back(norm > 1e-12f ? Eigen::VectorXf(g / norm)
                                       : Eigen::VectorXf::Zero(g.size()));
        noisy.push_back(xt);
        conditions.push_back(c);
        ts.push_back(td);
        labels.push_back(exact >= 0 ? 1.0f : 0.0f);
      }
      w.step(std::span<const double>(a.action.data() + s * A * act, A * act));
    }
  }
  const auto stack = [](const std::vector<Eigen::VectorXf>& cols, Eigen::Index rows) {
    Eigen::MatrixXf out(rows, Eigen::Index(cols.size()));
    for (std::size_t j = 0; j < cols.size(); ++j) out.col(Eigen::Index(j)) = cols[j];
    return out;
  };
  if (noisy.empty()) throw error::create((dir / "manifest.json").string() + ": no windows");
  return guidance_pool(stack(noisy, Eigen::Index(A * n)), stack(target, Eigen::Index(A * n)),
                       stack(conditions, Eigen::Index(layout.size())), std::move(ts),
                       std::move(labels), schedule);
}

// Trains g_φ for policies `p` on the dataset in `dir` (the losses in `report`, if given).
[[nodiscard]] inline chunk_guide train_guide(const arm::task& t, const policy_set& p,
                                             const std::filesystem::path& dir,
                                             const guide_training& o, std::uint64_t seed,
                                             std::ostream* log = nullptr,
                                             diffusion::train_report* report = nullptr) {
  const task_formulas fs(t);
  std::mt19937_64 probe_engine(1);
  const arm::world probe(t.make_scene(probe_engine));
  const condition_layout layout{p.agents.size(), std::size_t(probe.observation_size()),
                                o.guidance.dfa_state ? fs.max_states : 0};
  const diffusion::noise_schedule schedule =
      diffusion::noise_schedule::squared_cosine(p.schedule_steps);
  guidance_pool pool = make_guidance_pool(t, p, fs, dir, o, layout, schedule, seed);
  diffusion::regressor_config c;
  c.joint_size = std::size_t(pool.joint_size());
  c.embedding_size = layout.size();
  c.time_size = o.time_size;
  c.hidden = o.hidden;
  std::seed_seq sequence{std::uint32_t(seed), std::uint32_t(seed >> 32), 0x6u};
  std::mt19937_64 engine(sequence);
  chunk_guide g{diffusion::regressor<float>(c, engine), layout, o.guidance};
  if (log != nullptr)
    *log << "training g_phi on " << pool.samples() << " noisy joint chunks\n" << std::flush;
  diffusion::train_options to = o.train;
  if (log == nullptr)
    to.log = nullptr;
  else if (to.log == nullptr)
    to.log = log;
  diffusion::train_report r = diffusion::train(g.regressor, pool, to, engine, o.loss);
  if (report != nullptr) *report = std::move(r);
  return g;
}

// g_φ's file: the regressor ("g.") with its condition layout and scoring options.
[[nodiscard]] inline nn::safetensors to_safetensors(const chunk_guide& g) {
  nn::safetensors st;
  diffusion::put(st, g.regressor, "g.");
  auto& m = st.metadata();
  m["guide.agents"] = std::to_string(g.layout.agents);
  m["guide.observation"] = std::to_string(g.layout.observation);
  m["guide.dfa_states"] = std::to_string(g.layout.dfa_states);
  m["guide.temperature"] = std::to_string(g.options.temperature);
  m["guide.bottom"] = std::to_string(g.options.bottom);
  return st;
}

[[nodiscard]] inline chunk_guide guide_from_safetensors(const nn::safetensors& st) {
  const auto count = [&](const std::string& key) {
    return nn::metadata_count(st, key, nn::metadata_field(st, key, "guide"));
  };
  const auto real = [&](const std::string& key) {
    const std::string& v = nn::metadata_field(st, key, "guide");
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0' || !std::isfinite(x))
      throw format_error::create(st.source(), "", key + " is not a number: '" + v + "'");
    return x;
  };
  chunk_guide g{diffusion::get_regressor<float>(st, "g."),
                {count("guide.agents"), count("guide.observation"), count("guide.dfa_states")},
                {real("guide.temperature"), real("guide.bottom"), count("guide.dfa_states") > 0}};
  if (g.regressor.config().embedding_size != g.layout.size())
    throw format_error::create(st.source(), "g.embedding_size",
                               "the regressor's condition size does not match the guide's layout");
  return g;
}

}  // namespace ltldiff::policy

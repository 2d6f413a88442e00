// ltldiff/arm/dataset.hpp — demonstrations on disk (docs/demonstrations.md, "File format"):
// DIR/manifest.json (arm/dataset_manifest.hpp) and one folder of NumPy arrays per episode. The
// recorder that turns world states into an episode's arrays, an atomic writer, and a reader that
// checks every field and shape by name.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/dataset_manifest.hpp"
#include "ltldiff/arm/detail/manifest_io.hpp"
#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/margin.hpp"
#include "ltldiff/arm/task.hpp"
#include "ltldiff/arm/world.hpp"
#include "ltldiff/detail/npy.hpp"
#include "ltldiff/detail/read_file.hpp"
#include "ltldiff/detail/write_file.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

// One episode's arrays as flat row-major buffers; T = steps, n = agents, m = objects,
// P = propositions, O = observation entries. State row t is the state after t steps (rows
// 0..T); action row t is the command that takes state t to t + 1.
struct demo_arrays {
  std::size_t steps = 0, agents = 0, objects = 0, propositions = 0, observation = 0;
  std::vector<double> qpos;          // [T+1, n, 8]: 7 joints, the opening (m, 0–0.08)
  std::vector<double> tcp;           // [T+1, n, 7]: world x y z qw qx qy qz
  std::vector<double> object_poses;  // [T+1, m, 7]: world x y z qw qx qy qz
  std::vector<std::uint8_t> holder;  // [T+1, m]: bit i set while agent i holds the object
  std::vector<std::uint8_t> props;   // [T+1, P]: 1 where proposition k holds
  std::vector<float> obs;            // [T+1, n, O]: world::observation(i)
  std::vector<double> action;        // [T, n, 8]: 7 joint targets, the gripper command g

  bool operator==(const demo_arrays&) const = default;
};

namespace detail {

// The episode's files, each with its buffer and shape: the one table the writer, the reader and
// the checks share. `f(file name, buffer, shape)`.
template <class Arrays, class F>
void for_each_array(Arrays& a, F&& f) {
  using shape = std::vector<std::size_t>;
  const std::size_t states = a.steps + 1;
  f("qpos.npy", a.qpos, shape{states, a.agents, 8});
  f("tcp.npy", a.tcp, shape{states, a.agents, 7});
  f("objects.npy", a.object_poses, shape{states, a.objects, 7});
  f("holder.npy", a.holder, shape{states, a.objects});
  f("props.npy", a.props, shape{states, a.propositions});
  f("obs.npy", a.obs, shape{states, a.agents, a.observation});
  f("action.npy", a.action, shape{a.steps, a.agents, 8});
}

inline void append_pose(std::vector<double>& out, const frame<>& f) {
  out.insert(out.end(), f.translation.data(), f.translation.data() + 3);
  const Eigen::Vector4d q = to_wxyz(f.rotation);
  out.insert(out.end(), q.data(), q.data() + 4);
}

}  // namespace detail

// Records an episode's arrays from the states of a run: record(w) for the start state, then
// record(w, action) after each step (as the executor's step observer), action being the 8
// numbers per agent that took the previous state to this one.
// Invariant: after the first record, every buffer holds steps + 1 state rows (steps action rows)
// of the dimensions fixed by the first world.
class demo_recorder {
 public:
  explicit demo_recorder(const task& t) : task_(&t) {}
  explicit demo_recorder(task&&) = delete;  // it keeps a pointer to the task

  void record(const world& w, std::span<const double> action = {}) {
    const std::string where = "ltldiff::arm::demo_recorder::record: ";
    if (!started_) {
      if (!action.empty())
        throw error::create(where + "the start state is recorded without an action");
      if (w.arms() != task_->agents)
        throw error::create(where + "the world has " + std::to_string(w.arms()) + " arm(s), task " +
                            task_->name + " " + std::to_string(task_->agents) + " agent(s)");
      if (w.arms() > 8)
        throw error::create(where + "holder.npy keeps 8 bits per object: at most 8 agents");
      if (task_->propositions.size() > 64)
        throw error::create(where + "at most 64 propositions (one letter of 64 bits)");
    } else {
      if (w.arms() != a_.agents || w.objects() != a_.objects ||
          std::size_t(w.observation_size()) != a_.observation)
        throw error::create(where + "the world's arms, objects or goals differ from the start's");
      if (action.empty())
        throw error::create(where + "every state after the start comes with its action");
      if (action.size() != a_.agents * action_size)
        throw dimension_error::create(where + "action", a_.agents * action_size, action.size());
    }
    // The propositions first: they are the one part that may throw, and nothing is kept then.
    const margin_context c(w);
    std::uint64_t letter = 0;
    for (std::size_t k = 0; k < task_->propositions.size(); ++k)
      if (task_->propositions[k].evaluate(c).holds()) letter |= std::uint64_t(1) << k;
    if (!started_) {
      a_.agents = w.arms();
      a_.objects = w.objects();
      a_.propositions = task_->propositions.size();
      a_.observation = std::size_t(w.observation_size());
      started_ = true;
    } else {
      a_.action.insert(a_.action.end(), action.begin(), action.end());
      ++a_.steps;
    }
    for (std::size_t i = 0; i < w.arms(); ++i) {
      const arm_state& s = w.arm(i);
      a_.qpos.insert(a_.qpos.end(), s.q.data(), s.q.data() + panda_dof);
      a_.qpos.push_back(2 * s.finger);
      detail::append_pose(a_.tcp, s.tcp);
      const Eigen::VectorXf o = w.observation(i).cast<float>();
      a_.obs.insert(a_.obs.end(), o.data(), o.data() + o.size());
    }
    for (std::size_t j = 0; j < w.objects(); ++j) {
      detail::append_pose(a_.object_poses, w.object(j).pose);
      std::uint8_t bits = 0;
      for (const grasp& g : w.object(j).holders) bits |= std::uint8_t(1u << g.arm);
      a_.holder.push_back(bits);
    }
    for (std::size_t k = 0; k < a_.propositions; ++k)
      a_.props.push_back(std::uint8_t((letter >> k) & 1));
    letter_ = letter;
  }

  [[nodiscard]] bool empty() const noexcept { return !started_; }
  [[nodiscard]] const demo_arrays& arrays() const noexcept { return a_; }
  // The arrays; the recorder starts over (the next record is a start state).
  [[nodiscard]] demo_arrays take() {
    if (!started_) throw error::create("ltldiff::arm::demo_recorder::take: nothing recorded");
    demo_arrays out = std::move(a_);
    a_ = {};
    started_ = false;
    letter_ = 0;
    return out;
  }
  // The last recorded state's propositions: bit k set where proposition k holds (what an LTLf
  // monitor steps on).
  [[nodiscard]] std::uint64_t last_letter() const {
    if (!started_)
      throw error::create("ltldiff::arm::demo_recorder::last_letter: nothing recorded");
    return letter_;
  }

 private:
  const task* task_;
  demo_arrays a_;
  bool started_ = false;
  std::uint64_t letter_ = 0;
};

// Writes a dataset: episodes go into a temporary folder beside DIR ("DIR.tmp-<unique>"), and
// commit() writes manifest.json there and renames the folder to DIR, so DIR appears whole or not
// at all. An existing DIR is refused unless `force`; then it must be a dataset (it holds a
// manifest.json) or empty, and is replaced at commit. A writer destroyed before commit (an
// exception, a crash of the generator's loop) removes its temporary folder. Missing parent
// folders are created.
// Invariant: until commit, the temporary folder holds episode_000000 .. the last one added.
class dataset_writer {
 public:
  explicit dataset_writer(std::filesystem::path dir, bool force = false)
      : dir_(std::move(dir)), force_(force) {
    if (!dir_.has_filename()) dir_ = dir_.parent_path();  // "out/" is "out"
    if (dir_.empty()) throw fail("no folder named");
    check_target();
    std::error_code ec;
    if (dir_.has_parent_path()) {
      std::filesystem::create_directories(dir_.parent_path(), ec);
      if (ec) throw fail("cannot create its parent folder: " + ec.message());
    }
    const auto stamp = std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
    for (std::uint64_t attempt = 0; attempt < 100; ++attempt) {
      char unique[40];
      std::snprintf(unique, sizeof unique, "%016llx",
                    static_cast<unsigned long long>(
                        stamp ^ (reinterpret_cast<std::uintptr_t>(this) << 20) ^ attempt));
      unique_ = unique;
      temp_ = dir_;
      temp_ += ".tmp-" + unique_;
      if (std::filesystem::create_directory(temp_, ec)) return;
      if (ec) throw fail("cannot create '" + temp_.string() + "': " + ec.message());
    }
    throw fail("cannot find a free temporary folder name beside it");
  }
  dataset_writer(const dataset_writer&) = delete;
  dataset_writer& operator=(const dataset_writer&) = delete;
  ~dataset_writer() {
    std::error_code ec;
    if (!committed_) std::filesystem::remove_all(temp_, ec);
  }

  [[nodiscard]] const std::filesystem::path& dir() const noexcept { return dir_; }
  [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }

  // Writes the next episode's arrays (folder episode_dir(size())). `e.dir` is set to that
  // folder (it must be empty or equal to it); `e.steps` must equal `a.steps`. A failed write
  // removes the episode's folder, and the writer stays as it was.
  void add(demo_entry e, const demo_arrays& a) {
    if (committed_) throw fail("add after commit");
    const std::string name = episode_dir(entries_.size());
    if (!e.dir.empty() && e.dir != name)
      throw fail("episode " + std::to_string(entries_.size()) + " has dir '" + e.dir +
                 "', expected '" + name + "'");
    if (e.steps < 0 || std::size_t(e.steps) != a.steps)
      throw fail(name + ": steps " + std::to_string(e.steps) + ", its arrays have " +
                 std::to_string(a.steps));
    detail::for_each_array(
        a, [&](std::string_view file, const auto& values, const std::vector<std::size_t>& shape) {
          if (values.size() != ltldiff::detail::npy_count(shape))
            throw fail(name + ": " + std::string(file) + " holds " + std::to_string(values.size()) +
                       " values, not the " + std::to_string(ltldiff::detail::npy_count(shape)) +
                       " of its shape " + ltldiff::detail::npy_shape_text(shape));
        });
    const std::filesystem::path folder = temp_ / name;
    try {
      std::error_code ec;
      std::filesystem::create_directory(folder, ec);
      if (ec) throw fail("cannot create '" + folder.string() + "': " + ec.message());
      detail::for_each_array(
          a, [&](std::string_view file, const auto& values, const std::vector<std::size_t>& shape) {
            ltldiff::detail::write_npy(folder / file, std::span(values), std::span(shape));
          });
    } catch (...) {
      std::error_code ec;
      std::filesystem::remove_all(folder, ec);
      throw;
    }
    e.dir = name;
    entries_.push_back(std::move(e));
    dims_.push_back({a.agents, a.objects, a.propositions, a.observation});
  }

  // Writes manifest.json (with the episodes added, in order: `m.episodes` must be empty) and
  // renames the folder to DIR. The manifest is checked as the reader checks it, and each
  // episode's arrays against its agents, objects, propositions and observation names.
  void commit(dataset_manifest m) {
    if (committed_) throw fail("commit twice");
    if (!m.episodes.empty()) throw fail("commit: the manifest's episodes come from add()");
    m.episodes = entries_;
    detail::check_manifest(m, "ltldiff::arm::dataset_writer: manifest for '" + dir_.string() + "'");
    for (std::size_t k = 0; k < dims_.size(); ++k)
      if (dims_[k] != std::array<std::size_t, 4>{m.agents, m.objects.size(), m.propositions.size(),
                                                 m.observation.size()})
        throw fail(episode_dir(k) +
                   ": its arrays' agents, objects, propositions or observation entries differ "
                   "from the manifest's");
    ltldiff::detail::write_file(temp_ / "manifest.json", detail::manifest_text(m),
                                "dataset manifest");
    check_target();
    std::error_code ec;
    if (std::filesystem::exists(dir_, ec)) {
      // rename() cannot replace a folder that has files: move it aside, put ours in its place,
      // then remove it (or put it back if ours cannot go in).
      std::filesystem::path old = dir_;
      old += ".old-" + unique_;
      std::filesystem::rename(dir_, old, ec);
      if (ec) throw fail("cannot move the existing folder aside: " + ec.message());
      std::filesystem::rename(temp_, dir_, ec);
      if (ec) {
        const std::string why = ec.message();
        std::filesystem::rename(old, dir_, ec);
        throw fail("cannot rename '" + temp_.string() + "' to it: " + why);
      }
      std::filesystem::remove_all(old, ec);
    } else {
      std::filesystem::rename(temp_, dir_, ec);
      if (ec) throw fail("cannot rename '" + temp_.string() + "' to it: " + ec.message());
    }
    committed_ = true;
  }

 private:
  [[nodiscard]] error fail(const std::string& why) const {
    return error::create("ltldiff::arm::dataset_writer: '" + dir_.string() + "': " + why);
  }
  // DIR may not exist, or (forced) be a dataset or an empty folder.
  void check_target() const {
    std::error_code ec;
    if (!std::filesystem::exists(dir_, ec)) return;
    if (!force_) throw fail("exists (it is replaced only when forced)");
    if (!std::filesystem::is_directory(dir_, ec) ||
        !(std::filesystem::exists(dir_ / "manifest.json", ec) ||
          std::filesystem::is_empty(dir_, ec)))
      throw fail("exists and is not a dataset (no manifest.json): not replaced");
  }

  std::filesystem::path dir_, temp_;
  std::string unique_;
  bool force_ = false;
  bool committed_ = false;
  std::vector<demo_entry> entries_;
  std::vector<std::array<std::size_t, 4>> dims_;  // agents, objects, propositions, observation
};

// The manifest of the dataset in `dir`, every field checked by name: ltldiff::error
// "DIR/manifest.json: episodes[2].steps: expected a whole number from 0 to ..., found -1".
// Fields not in the format are ignored.
[[nodiscard]] inline dataset_manifest read_manifest(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "manifest.json";
  return detail::parse_manifest(ltldiff::detail::read_file(file, "dataset manifest"),
                                file.string());
}

// The index of the episode whose folder is `name` ("episode_000003"); ltldiff::error naming
// the dataset otherwise.
[[nodiscard]] inline std::size_t episode_index(const dataset_manifest& m, std::string_view name,
                                               const std::filesystem::path& dir) {
  for (std::size_t k = 0; k < m.episodes.size(); ++k)
    if (m.episodes[k].dir == name) return k;
  throw error::create((dir / "manifest.json").string() + ": no episode '" + std::string(name) +
                      "' (it lists " + std::to_string(m.episodes.size()) + ")");
}

// Episode `index`'s arrays, each file's dtype and shape checked against the manifest
// (ltldiff::format_error naming the file: "DIR/episode_000003/qpos.npy: shape (10, 1, 8),
// expected (11, 1, 8) (manifest.json: episodes[3].steps = 10, agents = 1)").
[[nodiscard]] inline demo_arrays read_episode(const std::filesystem::path& dir,
                                              const dataset_manifest& m, std::size_t index) {
  if (index >= m.episodes.size())
    throw error::create((dir / "manifest.json").string() + ": no episode " + std::to_string(index) +
                        " (it lists " + std::to_string(m.episodes.size()) + ")");
  const demo_entry& e = m.episodes[index];
  demo_arrays a;
  a.steps = std::size_t(e.steps);
  a.agents = m.agents;
  a.objects = m.objects.size();
  a.propositions = m.propositions.size();
  a.observation = m.observation.size();
  const std::string why =
      "manifest.json: episodes[" + std::to_string(index) + "].steps = " + std::to_string(e.steps) +
      ", agents = " + std::to_string(a.agents) + ", " + std::to_string(a.objects) + " objects, " +
      std::to_string(a.propositions) + " propositions, " + std::to_string(a.observation) +
      " observation entries";
  const std::filesystem::path folder = dir / e.dir;
  detail::for_each_array(
      a, [&](std::string_view file, auto& values, const std::vector<std::size_t>& shape) {
        using element = typename std::decay_t<decltype(values)>::value_type;
        values = ltldiff::detail::read_npy<element>(folder / file, shape, why);
      });
  return a;
}

}  // namespace ltldiff::arm

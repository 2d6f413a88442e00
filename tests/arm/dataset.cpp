// Demonstrations on disk: the .npy writer against NumPy's own bytes, its reader and every refusal,
// the recorder against the world and run_script's episode, the dataset writer and reader (round
// trips, determinism, atomicity, refusals by file and field); and the world and SVG additions the
// format needs (observation names, place_object, marks).
#include "ltldiff/arm/dataset.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "ltldiff/arm/svg.hpp"
#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/detail/npy.hpp"
#include "ltldiff/detail/read_file.hpp"
#include "ltldiff/detail/write_file.hpp"
#include "sample_dataset.hpp"
#include "temp_dir.hpp"

using namespace ltldiff::arm;
namespace fs = std::filesystem;
namespace npy = ltldiff::detail;
using ltldiff::arm::test::record_script;
using ltldiff::arm::test::write_sample_dataset;
using shape_t = std::vector<std::size_t>;

namespace {

std::string file_bytes(const fs::path& p) {
  return ltldiff::detail::read_file(p);
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  // memcmp may not be given null pointers, which empty vectors' data() can be.
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_bits(const demo_arrays& a, const demo_arrays& b) {
  return a.steps == b.steps && a.agents == b.agents && a.objects == b.objects &&
         a.propositions == b.propositions && a.observation == b.observation &&
         same_bits(a.qpos, b.qpos) && same_bits(a.tcp, b.tcp) &&
         same_bits(a.object_poses, b.object_poses) && same_bits(a.holder, b.holder) &&
         same_bits(a.props, b.props) && same_bits(a.obs, b.obs) && same_bits(a.action, b.action);
}

// The header NumPy 1.24 writes for np.save of a C-order array: magic, version 1.0, the header
// length, the dict, then `spaces` spaces and '\n' (the counts read off np.save's files).
std::string numpy_header(std::string_view dict, std::size_t spaces, std::size_t length) {
  std::string h("\x93NUMPY\x01\x00", 8);
  h += char(length & 0xFF);
  h += char(length >> 8);
  h += dict;
  h.append(spaces, ' ');
  h += '\n';
  return h;
}

// Edits a dataset's manifest.json through `edit` on its JSON.
template <class Edit>
void edit_manifest(const fs::path& dir, Edit&& edit) {
  nlohmann::ordered_json j =
      nlohmann::ordered_json::parse(ltldiff::detail::read_file(dir / "manifest.json"));
  edit(j);
  ltldiff::detail::write_file(dir / "manifest.json", j.dump(2));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// .npy

TEST_CASE("npy_bytes writes what np.save writes", "[arm][dataset][npy]") {
  SECTION("np.save(f, np.zeros((2, 3))): a 128-byte header, 48 bytes of zeros") {
    const std::vector<double> zeros(6, 0.0);
    const std::string bytes = npy::npy_bytes<double>(zeros, shape_t{2, 3});
    const std::string header =
        numpy_header("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", 58, 118);
    REQUIRE(header.size() == 128);
    CHECK(bytes == header + std::string(48, '\0'));
  }
  SECTION("the other dtypes and shapes, header by header") {
    CHECK(npy::npy_header("<f4", shape_t{4}) ==
          numpy_header("{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }", 60, 118));
    CHECK(npy::npy_header("|u1", shape_t{0, 2, 1}) ==
          numpy_header("{'descr': '|u1', 'fortran_order': False, 'shape': (0, 2, 1), }", 55, 118));
    CHECK(npy::npy_header("<i8", shape_t{}) ==
          numpy_header("{'descr': '<i8', 'fortran_order': False, 'shape': (), }", 62, 118));
  }
  SECTION("a header that is aligned already gets a whole 64 bytes more, as NumPy pads it") {
    // np.save of np.zeros((0, 2, 3, ..., 12, 130)): 192 bytes, nothing after the header.
    const shape_t s{0, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 130};
    const std::string dict =
        "{'descr': '<f8', 'fortran_order': False, 'shape': (0, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, "
        "12, 130), }";
    CHECK(npy::npy_bytes<double>(std::vector<double>{}, s) == numpy_header(dict, 20 + 64, 182));
  }
  SECTION("values are little-endian, row-major") {
    const std::vector<std::int64_t> v{1, -2, 258};
    const std::string bytes = npy::npy_bytes<std::int64_t>(v, shape_t{3});
    CHECK(bytes.substr(128) == std::string("\x01\0\0\0\0\0\0\0\xfe\xff\xff\xff\xff\xff\xff\xff"
                                           "\x02\x01\0\0\0\0\0\0",
                                           24));
  }
  SECTION("a shape that does not hold the values is refused") {
    CHECK_THROWS_WITH(npy::npy_bytes<double>(std::vector<double>(5), shape_t{2, 3}),
                      "ltldiff::detail::npy_bytes: shape (2, 3) does not hold 5 values");
  }
}

TEST_CASE("npy round trips every dtype and shape bit for bit", "[arm][dataset][npy]") {
  const std::vector<shape_t> shapes{{}, {0}, {5}, {2, 3, 4}, {3, 0, 2}, {1, 1, 1, 1}};
  std::mt19937_64 engine(42);
  INFO("seed 42");
  for (const shape_t& s : shapes) {
    const std::size_t n = npy::npy_count(s);
    std::vector<double> f8(n);
    std::vector<float> f4(n);
    std::vector<std::uint8_t> u1(n);
    std::vector<std::int64_t> i8(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint64_t r = engine();
      std::memcpy(&f8[k], &r, 8);  // any bits, NaN payloads and −0 included
      const auto r32 = std::uint32_t(r >> 7);
      std::memcpy(&f4[k], &r32, 4);
      u1[k] = std::uint8_t(r >> 3);
      i8[k] = std::int64_t(r);
    }
    INFO("shape " << npy::npy_shape_text(s));
    const auto back_f8 = npy::parse_npy<double>(npy::npy_bytes<double>(f8, s), "f8");
    const auto back_f4 = npy::parse_npy<float>(npy::npy_bytes<float>(f4, s), "f4");
    const auto back_u1 = npy::parse_npy<std::uint8_t>(npy::npy_bytes<std::uint8_t>(u1, s), "u1");
    const auto back_i8 = npy::parse_npy<std::int64_t>(npy::npy_bytes<std::int64_t>(i8, s), "i8");
    CHECK(back_f8.shape == s);
    CHECK(back_f4.shape == s);
    CHECK(back_u1.shape == s);
    CHECK(back_i8.shape == s);
    CHECK(same_bits(back_f8.values, f8));
    CHECK(same_bits(back_f4.values, f4));
    CHECK(back_u1.values == u1);
    CHECK(back_i8.values == i8);
  }
}

TEST_CASE("the npy reader takes what NumPy writes", "[arm][dataset][npy]") {
  SECTION("version 2.0 (np.lib.format.write_array(..., version=(2, 0)) of zeros((2,)))") {
    std::string bytes("\x93NUMPY\x02\x00t\x00\x00\x00", 12);
    bytes += "{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }";
    bytes.append(128 - 1 - bytes.size(), ' ');
    bytes += '\n';
    bytes += std::string("\0\0\0\0\0\0\xf0\x3f", 8) + std::string(8, '\0');  // 1.0, 0.0
    const auto a = npy::parse_npy<double>(bytes, "v2");
    CHECK(a.shape == shape_t{2});
    CHECK(a.values == std::vector<double>{1.0, 0.0});
  }
  SECTION("an older NumPy's 16-byte alignment, other key order, double quotes, no trailing comma") {
    std::string dict = "{\"shape\": (3,), \"fortran_order\": False, \"descr\": \"|u1\"}";
    std::string bytes("\x93NUMPY\x01\x00", 8);
    const std::size_t length = 80 - 10;  // a multiple of 16 in all
    bytes += char(length), bytes += '\0';
    bytes += dict;
    bytes.append(length - dict.size() - 1, ' ');
    bytes += '\n';
    bytes += "\x01\x02\x03";
    const auto a = npy::parse_npy<std::uint8_t>(bytes, "old");
    CHECK(a.shape == shape_t{3});
    CHECK(a.values == std::vector<std::uint8_t>{1, 2, 3});
  }
}

TEST_CASE("the npy reader refuses what it cannot read, naming the file", "[arm][dataset][npy]") {
  const std::string good = npy::npy_bytes<double>(std::vector<double>(6, 1.0), shape_t{2, 3});
  const auto with_dict = [](std::string_view dict) {
    std::string b("\x93NUMPY\x01\x00\x76\x00", 10);
    b += dict;
    b.append(127 - b.size(), ' ');
    return b + '\n';
  };
  CHECK_THROWS_WITH(npy::parse_npy<double>("PK\x03\x04 not numpy", "a.npy"),
                    "a.npy: byte 0: not a NumPy file (it does not start with \\x93NUMPY)");
  std::string v3 = good;
  v3[6] = 3;
  CHECK_THROWS_WITH(npy::parse_npy<double>(v3, "a.npy"),
                    "a.npy: byte 6: format version 3.0 (this reader knows 1.0 and 2.0)");
  CHECK_THROWS_AS(npy::parse_npy<double>(v3, "a.npy"), ltldiff::format_error);
  CHECK_THROWS_WITH(
      npy::parse_npy<double>(with_dict("{'descr': '>f8', 'fortran_order': False, 'shape': (0,), }"),
                             "a.npy"),
      "a.npy: dtype '>f8', expected '<f8'");
  CHECK_THROWS_WITH(npy::parse_npy<float>(good, "a.npy"), "a.npy: dtype '<f8', expected '<f4'");
  CHECK_THROWS_WITH(
      npy::parse_npy<double>(with_dict("{'descr': '<f8', 'fortran_order': True, 'shape': (0,), }"),
                             "a.npy"),
      "a.npy: fortran_order True (only C order is read)");
  CHECK_THROWS_WITH(npy::parse_npy<double>(good.substr(0, good.size() - 8), "a.npy"),
                    "a.npy: expected 48 bytes of data for shape (2, 3), found 40");
  CHECK_THROWS_WITH(npy::parse_npy<double>(good + "x", "a.npy"),
                    "a.npy: expected 48 bytes of data for shape (2, 3), found 49");
  CHECK_THROWS_WITH(npy::parse_npy<double>(good.substr(0, 60), "a.npy"),
                    "a.npy: byte 60: the header is cut short (its length says 118 bytes)");
  CHECK_THROWS_WITH(
      npy::parse_npy<double>(with_dict("{'descr': '<f8', 'fortran_order': False}"), "a.npy"),
      "a.npy: header has no 'shape'");
  CHECK_THROWS_WITH(
      npy::parse_npy<double>(
          with_dict("{'descr': '<f8', 'fortran_order': False, 'shape': (2,), 'x': 1}"), "a.npy"),
      "a.npy: byte 66: unknown header key 'x' (expected descr, fortran_order, shape)");
  CHECK_THROWS_WITH(
      npy::parse_npy<double>(
          with_dict("{'descr': '<f8', 'fortran_order': False, 'shape': (2, -1), }"), "a.npy"),
      "a.npy: byte 64: expected a whole number ≥ 0 in 'shape'");

  const ltldiff::support::temp_dir tmp("ltldiff_dataset_test");
  const fs::path file = tmp.path / "a.npy";
  npy::write_npy<double>(file, std::vector<double>(6, 1.0), shape_t{2, 3});
  CHECK(file_bytes(file) == good);
  CHECK(npy::read_npy<double>(file, shape_t{2, 3}) == std::vector<double>(6, 1.0));
  CHECK_THROWS_WITH(npy::read_npy<double>(file, shape_t{3, 2}, "the caller's reason"),
                    file.string() + ": shape (2, 3), expected (3, 2) (the caller's reason)");
  CHECK_THROWS_WITH(
      npy::read_npy<double>(tmp.path / "none.npy"),
      Catch::StartsWith("cannot open NumPy file '" + (tmp.path / "none.npy").string()));
}

// ---------------------------------------------------------------------------------------------
// The recorder

TEST_CASE("the recorder's rows are the world's states and the run's actions",
          "[arm][dataset][recorder]") {
  for (const char* name : {"pick_meat", "lift_barrier"}) {
    const task& t = find_task(name);
    INFO(name << " seed 3");
    const auto [e, a] = record_script(t, 3);
    REQUIRE(e.success);
    REQUIRE(a.steps == std::size_t(e.steps));
    CHECK(a.agents == t.agents);
    CHECK(a.propositions == t.propositions.size());
    const std::size_t n = a.agents, m = a.objects, p = a.propositions, o = a.observation;

    // Replay again and compare every state row with the world in that state.
    std::mt19937_64 engine(3);
    world w(t.make_scene(engine));
    CHECK(m == w.objects());
    CHECK(o == std::size_t(w.observation_size()));
    bool two_holders = false;
    for (std::size_t s = 0; s <= a.steps; ++s) {
      if (s > 0) w.step(e.actions[s - 1]);
      for (std::size_t i = 0; i < n; ++i) {
        const arm_state& st = w.arm(i);
        const double* q = &a.qpos[(s * n + i) * 8];
        for (int k = 0; k < 7; ++k) REQUIRE(q[k] == st.q[k]);
        REQUIRE(q[7] == 2 * st.finger);
        const double* tcp = &a.tcp[(s * n + i) * 7];
        const Eigen::Vector4d wxyz = to_wxyz(st.tcp.rotation);
        for (int k = 0; k < 3; ++k) REQUIRE(tcp[k] == st.tcp.translation[k]);
        for (int k = 0; k < 4; ++k) REQUIRE(tcp[3 + k] == wxyz[k]);
        // The TCP path run_script recorded, state for state.
        for (int k = 0; k < 3; ++k) REQUIRE(tcp[k] == e.tcp_paths[i][s][k]);
        const Eigen::VectorXd obs = w.observation(i);
        for (std::size_t k = 0; k < o; ++k)
          REQUIRE(a.obs[(s * n + i) * o + k] == float(obs[Eigen::Index(k)]));
      }
      for (std::size_t j = 0; j < m; ++j) {
        std::uint8_t bits = 0;
        for (std::size_t i = 0; i < n; ++i)
          if (w.holds(i, j)) bits |= std::uint8_t(1u << i);
        REQUIRE(a.holder[s * m + j] == bits);
        two_holders = two_holders || bits == 3;
        const Eigen::Vector4d wxyz = to_wxyz(w.object(j).pose.rotation);
        for (int k = 0; k < 3; ++k)
          REQUIRE(a.object_poses[(s * m + j) * 7 + k] == w.object(j).pose.translation[k]);
        for (int k = 0; k < 4; ++k) REQUIRE(a.object_poses[(s * m + j) * 7 + 3 + k] == wxyz[k]);
      }
      // props row s is run_script's trace at state s.
      for (std::size_t k = 0; k < p; ++k) REQUIRE(a.props[s * p + k] == (e.trace[k][s] ? 1 : 0));
    }
    // Row T is the final state: the world after every action.
    CHECK(w.steps() == e.steps);
    // Action rows are the executor's actions.
    REQUIRE(a.action.size() == a.steps * n * 8);
    for (std::size_t s = 0; s < a.steps; ++s)
      REQUIRE(std::vector<double>(a.action.begin() + std::ptrdiff_t(s * n * 8),
                                  a.action.begin() + std::ptrdiff_t((s + 1) * n * 8)) ==
              e.actions[s]);
    // The last row of pick_meat has the meat grasped, lifted and high; the barrier is lifted by
    // both arms at once.
    if (t.name == "pick_meat") {
      for (std::size_t k = 0; k < p; ++k) CHECK(a.props[a.steps * p + k] == 1);
      CHECK(a.holder[a.steps * m + 0] == 1);
    } else {
      CHECK(two_holders);
    }
  }
}

TEST_CASE("the recorder as the executor's step observer", "[arm][dataset][recorder]") {
  const task& t = find_task("pick_meat");
  std::mt19937_64 engine(5);
  world w(t.make_scene(engine));
  demo_recorder rec(t);
  rec.record(w);
  const std::uint64_t start_letter = rec.last_letter();
  std::vector<std::vector<double>> seen;
  executor x(w, {}, [&](const world& s, std::span<const double> action) {
    rec.record(s, action);
    seen.emplace_back(action.begin(), action.end());
    // The monitor's letter is the state's propositions.
    std::uint64_t letter = 0;
    const margin_context c(s);
    for (std::size_t k = 0; k < t.propositions.size(); ++k)
      if (t.propositions[k].evaluate(c).holds()) letter |= std::uint64_t(1) << k;
    REQUIRE(rec.last_letter() == letter);
  });
  const Eigen::Vector3d above = w.object(0).pose.translation + Eigen::Vector3d(0, 0, 0.1);
  x.move({{0, top_down(above, 0)}});
  x.close({0});
  const demo_arrays& a = rec.arrays();
  CHECK(start_letter == 0);
  REQUIRE(a.steps == seen.size());
  REQUIRE(a.steps == std::size_t(w.steps()));
  CHECK(std::vector<double>(a.action.end() - 8, a.action.end()) == seen.back());
  CHECK(a.qpos[a.steps * 8 + 7] == 2 * w.arm(0).finger);
  // The closing gripper commands fall toward −1.
  CHECK(seen.back()[7] < 0);

  const demo_arrays taken = rec.take();
  CHECK(taken.steps == seen.size());
  CHECK(rec.empty());
  CHECK(rec.arrays().qpos.empty());
}

TEST_CASE("the recorder refuses records out of order", "[arm][dataset][recorder]") {
  const task& t = find_task("pick_meat");
  std::mt19937_64 engine(0);
  world w(t.make_scene(engine));
  demo_recorder rec(t);
  const std::vector<double> action(8, 0.0);
  CHECK_THROWS_WITH(rec.last_letter(),
                    "ltldiff::arm::demo_recorder::last_letter: nothing recorded");
  CHECK_THROWS_WITH(rec.take(), "ltldiff::arm::demo_recorder::take: nothing recorded");
  CHECK_THROWS_WITH(rec.record(w, action),
                    "ltldiff::arm::demo_recorder::record: the start state is recorded without an "
                    "action");
  rec.record(w);
  CHECK_THROWS_WITH(rec.record(w),
                    "ltldiff::arm::demo_recorder::record: every state after the start comes with "
                    "its action");
  CHECK_THROWS_AS(rec.record(w, std::vector<double>(7, 0.0)), ltldiff::dimension_error);
  const task& two = find_task("lift_barrier");
  demo_recorder other(two);
  CHECK_THROWS_WITH(
      other.record(w),
      "ltldiff::arm::demo_recorder::record: the world has 1 arm(s), task lift_barrier "
      "2 agent(s)");
}

// ---------------------------------------------------------------------------------------------
// The dataset

TEST_CASE("describe_dataset fills the task's fields", "[arm][dataset]") {
  const task& t = find_task("pick_meat");
  std::mt19937_64 engine(0);
  const world w(t.make_scene(engine));
  const dataset_manifest m = describe_dataset(t, w, "ltlf", 9);
  CHECK(m.task == "pick_meat");
  CHECK(m.agents == 1);
  CHECK(m.seed == 9);
  CHECK(m.dt == 0.05);
  CHECK(m.paper_formula == t.formula);
  CHECK(m.formula == "G(!p3 -> !p3 U p1) & G(p1 -> WX F p2) & G(p2 -> F p3)");
  CHECK(m.propositions == std::vector<std::string>{"p1", "p2", "p3"});
  REQUIRE(m.objects.size() == w.objects());
  CHECK(m.objects[0].name == w.object_spec_of(0).name);
  CHECK(m.bases.size() == 1);
  CHECK(m.bases[0].x == w.scene_spec().arms[0].x);
  CHECK(m.observation == w.observation_names());
  REQUIRE(m.variants.size() == 1);
  CHECK(m.variants[0].name == "paper");
  CHECK(m.variants[0].formula == m.formula);
  CHECK(m.episodes.empty());
  // A box's size is its edges; a union of shapes is their joint extent.
  object_spec two{
      "two",
      {shape::box(0.04, 0.02, 0.06), shape::box(0.02, 0.02, 0.02, frame<>::offset(0.1, 0, 0))},
      frame<>::offset(0, 0, 0.03)};
  const world x(scene{{arm_base{-0.615, 0, 0, panda_rest_pose()}}, {two}, {}});
  const dataset_manifest mx = describe_dataset(t, x, "ltlf", 0);
  CHECK(mx.objects[0].size[0] == Approx(0.13));
  CHECK(mx.objects[0].size[1] == Approx(0.02));
  CHECK(mx.objects[0].size[2] == Approx(0.06));
}

TEST_CASE("a written dataset reads back bit for bit", "[arm][dataset]") {
  const ltldiff::support::temp_dir tmp("ltldiff_dataset_test");
  const task& t = find_task("pick_meat");
  const std::vector<std::uint64_t> seeds{0, 1, 2};
  const dataset_manifest m = write_sample_dataset(tmp.path / "demos", t, seeds);
  REQUIRE(m.episodes.size() == 3);
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    INFO("episode " << k);
    const auto [e, arrays] = record_script(t, seeds[k]);
    const demo_entry& entry = m.episodes[k];
    CHECK(entry.dir == episode_dir(k));
    CHECK(fs::is_directory(tmp.path / "demos" / entry.dir));
    CHECK(entry.steps == e.steps);
    CHECK(entry.seed == seeds[k]);
    CHECK(entry.variant == (k % 2 ? "paper-again" : "paper"));
    CHECK(entry.attempts == long(k) + 1);
    CHECK(entry.embedding.size() == 128);
    CHECK(entry.phases.front() == demo_phase{"start", 0});
    CHECK(entry.phases.size() > 1);
    CHECK(same_bits(read_episode(tmp.path / "demos", m, k), arrays));
  }
  // The manifest reads back equal to what was committed.
  std::mt19937_64 engine(0);
  dataset_manifest expected = describe_dataset(t, world(t.make_scene(engine)), "baseline", 17);
  expected.variants.push_back({"paper-again", expected.formula});
  expected.episodes = m.episodes;
  CHECK(m == expected);
  CHECK(episode_index(m, "episode_000002", tmp.path / "demos") == 2);
  CHECK_THROWS_WITH(episode_index(m, "episode_000009", tmp.path / "demos"),
                    (tmp.path / "demos" / "manifest.json").string() +
                        ": no episode 'episode_000009' (it lists 3)");
  // Nothing is left beside it.
  std::size_t entries = 0;
  for (const auto& d : fs::directory_iterator(tmp.path)) entries += d.exists();
  CHECK(entries == 1);
}

TEST_CASE("the same episodes give the same bytes", "[arm][dataset]") {
  const ltldiff::support::temp_dir tmp("ltldiff_dataset_test");
  const task& t = find_task("pick_meat");
  (void)write_sample_dataset(tmp.path / "a", t, {4, 5});
  (void)write_sample_dataset(tmp.path / "b", t, {4, 5});
  std::size_t files = 0;
  for (const auto& f : fs::recursive_directory_iterator(tmp.path / "a")) {
    if (!f.is_regular_file()) continue;
    ++files;
    const fs::path other = tmp.path / "b" / fs::relative(f.path(), tmp.path / "a");
    INFO(f.path());
    CHECK(file_bytes(f.path()) == file_bytes(other));
  }
  CHECK(files == 1 + 2 * 7);
  // The manifest is 2-space indented JSON with one line per embedding.
  const std::string text = file_bytes(tmp.path / "a" / "manifest.json");
  CHECK(text.rfind("{\n  \"format\": \"ltldiff-demos/1\",\n  \"task\": \"pick_meat\",\n", 0) == 0);
  CHECK(text.find("\"embedding\": [") != std::string::npos);
  CHECK(text.find("\"units\": {\n    \"length\": \"m\",\n    \"angle\": \"rad\",") !=
        std::string::npos);
}

TEST_CASE("an existing folder is replaced only when forced, and only if it is a dataset",
          "[arm][dataset]") {
  const ltldiff::support::temp_dir tmp("ltldiff_dataset_test");
  const task& t = find_task("pick_meat");
  const fs::path dir = tmp.path / "demos";
  (void)write_sample_dataset(dir, t, {0});
  CHECK_THROWS_WITH(dataset_writer(dir), "ltldiff::arm::dataset_writer: '" + dir.string() +
                                             "': exists (it is replaced only when forced)");
  const dataset_manifest again = write_sample_dataset(dir, t, {1, 2}, true);
  CHECK(again.episodes.size() == 2);
  CHECK(read_manifest(dir).episodes.at(1).seed == 2);
  CHECK_FALSE(fs::exists(dir / episode_dir(2)));
  // The replaced folder and the temporary one are gone.
  std::size_t entries = 0;
  for (const auto& d : fs::directory_iterator(tmp.path)) entries += d.exists();
  CHECK(entries == 1);

  const fs::path other = tmp.path / "notes";
  fs::create_directories(other);
  ltldiff::detail::write_file(other / "keep.txt", "mine");
  CHECK_THROWS_WITH(dataset_writer(other, true),
                    "ltldiff::arm::dataset_writer: '" + other.string() +
                        "': exists and is not a dataset (no manifest.json): not replaced");
  CHECK(file_bytes(other / "keep.txt") == "mine");
  // An empty folder may be replaced; a trailing slash names the same folder.
  fs::create_directories(tmp.path / "empty");
  dataset_writer w(tmp.path / "empty" / "", true);
  CHECK(w.dir() == tmp.path / "empty");
}

TEST_CASE("a writer destroyed before commit leaves nothing", "[arm][dataset]") {
  const ltldiff::support::temp_dir tmp("ltldiff_dataset_test");
  const task& t = find_task("pick_meat");
  const fs::path dir = tmp.path / "sub" / "demos";
  {
    dataset_writer w(dir);
    const auto [e, arrays] = record_script(t, 0);
    demo_entry entry;
    entry.steps = e.steps;
    entry.embedding.assign(128, 0.0);
    w.add(entry, arrays);
    CHECK(w.size() == 1);
    // The episode is in the temporary folder beside DIR, and DIR does not exist yet.
    std::size_t temps = 0;
    for (const auto& d : fs::directory_iterator(dir.parent_path()))
      temps += d.path().filename().string().rfind("demos.tmp-", 0) == 0 &&
               fs::exists(d.path() / "episode_000000" / "qpos.npy");
    CHECK(temps == 1);
    CHECK_FALSE(fs::exists(dir));
  }
  CHECK_FALSE(fs::exists(dir));
  CHECK(fs::is_empty(dir.parent_path()));
  // The same after an exception between add and commit.
  try {
    dataset_writer w(dir);
    throw std::runtime_error("the generator failed");
  } catch (const std::runtime_error&) {
  }
  CHECK(fs::is_empty(dir.parent_path()));
}

TEST_CASE("the writer refuses entries and manifests the reader would refuse", "[arm][dataset]") {
  const ltldiff::support::temp_dir tmp("ltldiff_dataset_test");
  const task& t = find_task("pick_meat");
  const auto [e, arrays] = record_script(t, 0);
  std::mt19937_64 engine(0);
  const dataset_manifest m = describe_dataset(t, world(t.make_scene(engine)), "ltlf", 0);
  const fs::path dir = tmp.path / "demos";
  const std::string prefix = "ltldiff::arm::dataset_writer: '" + dir.string() + "': ";
  dataset_writer w(dir);
  demo_entry entry;
  entry.steps = e.steps - 1;
  entry.formula = m.formula;
  entry.embedding.assign(128, 0.5);
  CHECK_THROWS_WITH(w.add(entry, arrays), prefix + "episode_000000: steps " +
                                              std::to_string(e.steps - 1) + ", its arrays have " +
                                              std::to_string(e.steps));
  entry.steps = e.steps;
  entry.dir = "episode_000007";
  CHECK_THROWS_WITH(w.add(entry, arrays),
                    prefix + "episode 0 has dir 'episode_000007', expected 'episode_000000'");
  entry.dir.clear();
  demo_arrays short_obs = arrays;
  short_obs.obs.pop_back();
  CHECK_THROWS_WITH(w.add(entry, short_obs),
                    Catch::StartsWith(prefix + "episode_000000: obs.npy holds ") &&
                        Catch::EndsWith(" values, not the " + std::to_string(arrays.obs.size()) +
                                        " of its shape (" + std::to_string(arrays.steps + 1) +
                                        ", 1, " + std::to_string(arrays.observation) + ")"));
  CHECK(w.size() == 0);
  entry.variant = "unknown";
  w.add(entry, arrays);
  CHECK_THROWS_WITH(w.commit(m), "ltldiff::arm::dataset_writer: manifest for '" + dir.string() +
                                     "': episodes[0].variant: 'unknown' is not among the variants");
  dataset_manifest listed = m;
  listed.episodes.push_back({});
  CHECK_THROWS_WITH(w.commit(listed), prefix + "commit: the manifest's episodes come from add()");
  dataset_manifest bad = m;
  bad.generator = "scripted";
  CHECK_THROWS_WITH(w.commit(bad),
                    Catch::EndsWith("generator: 'ltlf' or 'baseline', not 'scripted'"));
  CHECK_FALSE(fs::exists(dir));
}

TEST_CASE("the reader names the file and the field it refuses", "[arm][dataset]") {
  const ltldiff::support::temp_dir tmp("ltldiff_dataset_test");
  const task& t = find_task("pick_meat");
  const fs::path dir = tmp.path / "demos";
  const dataset_manifest good = write_sample_dataset(dir, t, {0, 1});
  const std::string manifest = (dir / "manifest.json").string();
  const std::string original = file_bytes(dir / "manifest.json");
  const auto restore = [&] { ltldiff::detail::write_file(dir / "manifest.json", original); };

  SECTION("a missing field") {
    edit_manifest(dir, [](auto& j) { j["episodes"][1].erase("steps"); });
    CHECK_THROWS_WITH(read_manifest(dir), manifest + ": episodes[1]: missing field 'steps'");
  }
  SECTION("a mistyped field") {
    edit_manifest(dir, [](auto& j) { j["episodes"][1]["steps"] = "12"; });
    CHECK_THROWS_WITH(read_manifest(dir),
                      manifest + ": episodes[1].steps: expected a whole number from 0 to " +
                          std::to_string(std::numeric_limits<long>::max()) + ", found \"12\"");
    restore();
    edit_manifest(dir, [](auto& j) { j["objects"][0]["size"] = {0.1, 0.1}; });
    CHECK_THROWS_WITH(read_manifest(dir),
                      manifest + ": objects[0].size: expected 3 numbers (x, y, z)");
    restore();
    edit_manifest(dir, [](auto& j) { j["seed"] = -1; });
    CHECK_THROWS_WITH(read_manifest(dir),
                      manifest +
                          ": seed: expected a whole number from 0 to 18446744073709551615, "
                          "found -1");
    restore();
    edit_manifest(dir, [](auto& j) { j["episodes"][0]["success"] = 1; });
    CHECK_THROWS_WITH(read_manifest(dir),
                      manifest + ": episodes[0].success: expected true or false, found 1");
    restore();
    edit_manifest(dir, [](auto& j) { j["units"]["length"] = "mm"; });
    CHECK_THROWS_WITH(read_manifest(dir), manifest + ": units.length: 'mm', expected 'm'");
  }
  SECTION("a field that breaks the format's rules") {
    edit_manifest(dir, [](auto& j) { j["format"] = "ltldiff-demos/2"; });
    CHECK_THROWS_WITH(read_manifest(dir),
                      manifest + ": format: 'ltldiff-demos/2', expected 'ltldiff-demos/1'");
    restore();
    edit_manifest(dir, [](auto& j) { j["episodes"][0]["embedding"].erase(0); });
    CHECK_THROWS_WITH(read_manifest(dir),
                      manifest + ": episodes[0].embedding: 127 numbers, expected 128");
    restore();
    edit_manifest(dir, [](auto& j) { j["episodes"][1]["dir"] = "episode_000000"; });
    CHECK_THROWS_WITH(read_manifest(dir), manifest +
                                              ": episodes[1].dir: 'episode_000000', "
                                              "expected 'episode_000001'");
    restore();
    edit_manifest(dir, [](auto& j) { j["observation"].erase(0); });
    CHECK_THROWS_WITH(read_manifest(dir), Catch::StartsWith(manifest + ": observation: "));
    restore();
    ltldiff::detail::write_file(dir / "manifest.json", "{\"format\": ");
    CHECK_THROWS_WITH(read_manifest(dir), Catch::StartsWith(manifest + ": not valid JSON: "));
  }
  SECTION("an episode whose arrays disagree with its steps") {
    const long steps = good.episodes[1].steps;
    edit_manifest(dir, [&](auto& j) {
      j["episodes"][1]["steps"] = steps - 1;
      j["episodes"][1]["phases"] = nlohmann::ordered_json::array();
    });
    const dataset_manifest m = read_manifest(dir);
    CHECK_THROWS_WITH(
        read_episode(dir, m, 1),
        (dir / "episode_000001" / "qpos.npy").string() + ": shape (" + std::to_string(steps + 1) +
            ", 1, 8), expected (" + std::to_string(steps) +
            ", 1, 8) (manifest.json: episodes[1].steps = " + std::to_string(steps - 1) +
            ", agents = 1, " + std::to_string(m.objects.size()) + " objects, 3 propositions, " +
            std::to_string(m.observation.size()) + " observation entries)");
    CHECK_THROWS_AS(read_episode(dir, m, 1), ltldiff::format_error);
    CHECK_NOTHROW(read_episode(dir, m, 0));
  }
  SECTION("a cut file") {
    const fs::path obs = dir / "episode_000000" / "obs.npy";
    const std::string bytes = file_bytes(obs);
    ltldiff::detail::write_file(obs, bytes.substr(0, bytes.size() - 4));
    CHECK_THROWS_WITH(read_episode(dir, good, 0),
                      Catch::StartsWith(obs.string() + ": expected ") &&
                          Catch::EndsWith(", found " + std::to_string(bytes.size() - 4 - 128)));
    fs::remove(obs);
    CHECK_THROWS_WITH(read_episode(dir, good, 0),
                      Catch::StartsWith("cannot open NumPy file '" + obs.string() + "'"));
  }
  CHECK_THROWS_WITH(read_episode(dir, good, 2), manifest + ": no episode 2 (it lists 2)");
  CHECK_THROWS_WITH(read_manifest(tmp.path / "none"),
                    Catch::StartsWith("cannot open dataset manifest '" +
                                      (tmp.path / "none" / "manifest.json").string() + "'"));
}

// ---------------------------------------------------------------------------------------------
// What the format needs of the world and the pictures

TEST_CASE("observation_names names every observation entry", "[arm][dataset][world]") {
  for (const task& t : all_tasks()) {
    std::mt19937_64 engine(0);
    const world w(t.make_scene(engine));
    INFO(t.name);
    const std::vector<std::string> names = w.observation_names();
    REQUIRE(names.size() == std::size_t(w.observation_size()));
    CHECK(names[0] == "q1");
    CHECK(names[6] == "q7");
    CHECK(names[7] == "opening");
    CHECK(std::vector<std::string>(names.begin() + 8, names.begin() + 15) ==
          std::vector<std::string>{"tcp_x", "tcp_y", "tcp_z", "tcp_qw", "tcp_qx", "tcp_qy",
                                   "tcp_qz"});
    // Each named entry is the number observation() puts there.
    const Eigen::VectorXd o = w.observation(0);
    for (std::size_t j = 0; j < w.objects(); ++j) {
      const std::string& n = w.object_spec_of(j).name;
      const std::size_t at = 15 + 8 * j;
      CHECK(names[at] == n + "_x");
      CHECK(names[at + 3] == n + "_qw");
      CHECK(names[at + 7] == n + "_held");
      CHECK(o[Eigen::Index(at)] == w.object(j).pose.translation.x());
    }
    for (std::size_t g = 0; g < w.goals().size(); ++g) {
      const std::size_t at = 15 + 8 * w.objects() + 2 * g;
      CHECK(names[at] == w.goals()[g].name + "_x");
      CHECK(names[at + 1] == w.goals()[g].name + "_y");
      CHECK(o[Eigen::Index(at + 1)] == w.goals()[g].centre.y());
    }
  }
}

TEST_CASE("place_object puts a free object where a recorded state has it",
          "[arm][dataset][world]") {
  world w(scene{
      {arm_base{-0.615, 0, 0, panda_rest_pose()}},
      {object_spec{"cubeA", {shape::box(0.04, 0.04, 0.04)}, frame<>::offset(0, 0, 0.02)},
       object_spec{"cubeB", {shape::box(0.04, 0.04, 0.04)}, frame<>::offset(0.2, 0, 0.02)},
       object_spec{"post", {shape::box(0.04, 0.04, 0.2)}, frame<>::offset(0.4, 0, 0.1), true}},
      {}});
  CHECK(w.collisions().empty());
  // Tilted and in the air, into cubeB: kept as given, and the contact counts at once.
  frame<> pose = frame<>::offset(0.21, 0, 0.03) * frame<>::rotation_x(0.3);
  w.place_object(0, pose);
  CHECK(w.object(0).pose.translation == pose.translation);
  CHECK(w.object(0).pose.rotation == pose.rotation);
  REQUIRE(w.collisions().size() == 1);
  CHECK(w.describe(w.collisions()[0]) == "cubeA – cubeB");
  CHECK_THROWS_WITH(w.place_object(2, frame<>::offset(0, 0, 0)),
                    "ltldiff::arm::world::place_object: object post is fixed");
  CHECK_THROWS_WITH(w.place_object(3, frame<>::offset(0, 0, 0)),
                    "ltldiff::arm::world::place_object: object 3 out of range (the scene has 3)");
  frame<> bad = pose;
  bad.rotation(0, 0) = 2;
  CHECK_THROWS_WITH(w.place_object(1, bad),
                    "ltldiff::arm::world::place_object: object cubeB: pose not finite or not a "
                    "rotation");
  // The next step settles it again: yaw only, on the table (cubeB's top is too far above).
  std::vector<double> hold(w.arm(0).q.data(), w.arm(0).q.data() + 7);
  hold.push_back(1);
  w.step(hold);
  CHECK(w.object(0).pose.rotation(2, 2) == Approx(1));
  CHECK(w.object(0).pose.translation.z() == Approx(0.02));
}

TEST_CASE("render_svg draws labelled marks and is unchanged without them", "[arm][dataset][svg]") {
  const world w(
      scene{{arm_base{-0.615, 0, 0, panda_rest_pose()}},
            {object_spec{"cubeA", {shape::box(0.04, 0.04, 0.04)}, frame<>::offset(0, 0, 0.02)}},
            {}});
  const std::vector<std::vector<Eigen::Vector3d>> paths{
      {Eigen::Vector3d(0, 0, 0.2), Eigen::Vector3d(0.1, 0, 0.2)}};
  const std::string plain = render_svg(w, paths);
  CHECK(render_svg(w, paths, {}, {}) == plain);
  CHECK(plain.find("class=\"mark\"") == std::string::npos);
  const std::vector<svg_mark> marks{{Eigen::Vector3d(0, 0, 0.2), "1 grasp <a>", 0},
                                    {Eigen::Vector3d(1.5, 0, 0.2), "far", {}}};
  const std::string marked = render_svg(w, paths, {}, marks);
  std::size_t groups = 0;
  for (std::size_t at = marked.find("class=\"mark\""); at != std::string::npos;
       at = marked.find("class=\"mark\"", at + 1))
    ++groups;
  CHECK(groups == 4);  // two marks in each of two views
  CHECK(marked.find("<title>1 grasp &lt;a&gt;</title>") != std::string::npos);
  CHECK(marked.find("stroke=\"#1f77b4\" stroke-width=\"2\"") != std::string::npos);
  CHECK(marked.find("stroke=\"#222222\" stroke-width=\"2\"") != std::string::npos);
  // One agent's marks on one spot of a view share a ring: a lift seen from above.
  const std::vector<svg_mark> lift{{Eigen::Vector3d(0, 0, 0.2), "2 grasp", 0},
                                   {Eigen::Vector3d(0, 0, 0.3), "3 lift", 0},
                                   {Eigen::Vector3d(0, 0, 0.3), "other", {}}};
  const std::string lifted = render_svg(w, paths, {}, lift);
  const auto top = lifted.substr(0, lifted.find("<g id=\"side\""));
  const auto side = lifted.substr(lifted.find("<g id=\"side\""));
  CHECK(top.find("<title>2 grasp, 3 lift</title>") != std::string::npos);
  CHECK(top.find("<title>other</title>") != std::string::npos);
  CHECK(side.find("<title>2 grasp</title>") != std::string::npos);
  CHECK(side.find("<title>3 lift</title>") != std::string::npos);
  // The views grow to the far mark.
  const auto width = [](const std::string& svg) {
    const std::size_t at = svg.find("width=\"") + 7;
    return std::stod(svg.substr(at, 16));
  };
  CHECK(width(marked) > width(plain) + 400);
}

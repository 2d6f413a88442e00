// One experiment cell end to end: datasets, networks and evaluation, with the cache shared
// between cells — the policies' purpose, shown on scenes they have not seen (a long test:
// excluded from the sanitizer run by its [long] tag, see tests/CMakeLists.txt).
#include <algorithm>
#include <filesystem>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "ltldiff/experiment/cell.hpp"

using namespace ltldiff;

TEST_CASE("a Pick Meat cell: Base policies from 50 demonstrations succeed on new scenes",
          "[experiment][cell][long]") {
  const auto cache = std::filesystem::temp_directory_path() /
                     ("ltldiff_cell_test_" + std::to_string(std::random_device{}()));
  experiment::cell_request q;
  q.task = "pick_meat";
  q.method = "base";
  q.demos = 50;
  q.episodes = 20;
  q.cache = cache;
  const experiment::cell_result r = experiment::run_cell(q);
  INFO(r.successes << " of " << r.episodes << " successes");
  CHECK(r.episodes == 20);
  CHECK(r.networks_trained == 1);
  CHECK(r.ci95[0] >= 0.5);
  CHECK(r.evaluation_seeds_first == experiment::evaluation_seed_base);
  CHECK(r.proposition_failures.size() == 3);
  // The record survives its file.
  experiment::write_cell(cache / "cell.json", r);
  CHECK(experiment::read_cell(cache / "cell.json") == r);
  SECTION("LTLDoG-R reuses Base's policies and trains g_phi alone") {
    q.method = "ltldog_r";
    q.guide.train.steps = 200;
    q.guide.draws = 1;
    const experiment::cell_result g = experiment::run_cell(q);
    CHECK(g.networks_trained == 1);
    CHECK(g.episodes == 20);
    // Run again: everything from the cache, the same episodes.
    const experiment::cell_result again = experiment::run_cell(q);
    CHECK(again.networks_trained == 0);
    CHECK(again.successes == g.successes);
    CHECK(again.satisfied == g.satisfied);
    CHECK(again.mean_steps == g.mean_steps);
  }
  std::filesystem::remove_all(cache);
}

TEST_CASE("cells share the cache entries their methods have in common", "[experiment][cell]") {
  experiment::cell_request q;
  q.task = "lift_barrier";
  const auto paths = [&](const char* m) {
    return experiment::cell_paths(q, experiment::parts_of(m));
  };
  const experiment::cell_paths base = paths("base"), ltldog_r = paths("ltldog_r"),
                               ltldiff = paths("ltldiff"), shielded = paths("shielded"),
                               no_dfa = paths("no_dfa_state"), train = paths("train");
  CHECK(ltldog_r.policies == base.policies);
  CHECK(ltldog_r.dataset == train.dataset);
  CHECK(train.policies != base.policies);  // conditioned on z_φ
  CHECK(ltldiff.dataset != base.dataset);  // the LTLf-guided generator
  CHECK(shielded.policies == ltldiff.policies);
  CHECK(shielded.guide == ltldiff.guide);
  // The ablation shares LTLDiff's policies; its g_φ, trained without the DFA state, is its own.
  CHECK(no_dfa.policies == ltldiff.policies);
  CHECK(no_dfa.guide != ltldiff.guide);
  CHECK_FALSE(
      experiment::guide_settings_of(q, experiment::parts_of("no_dfa_state")).guidance.dfa_state);
  CHECK(experiment::guide_settings_of(q, experiment::parts_of("ltldiff")).guidance.dfa_state);

  // Every entry lies under the code's folder: other code, or another instruction set, misses.
  const std::filesystem::path root = experiment::cache_root(q);
  CHECK(root.parent_path() == q.cache);
  CHECK(root.filename().string() ==
        "unversioned-" + std::string(experiment::detail::instruction_set()));
  for (const auto& p : {base.dataset, base.policies, ltldiff.guide})
    CHECK(std::mismatch(root.begin(), root.end(), p.begin(), p.end()).first == root.end());
  q.code = "0123456789abcdef";
  const experiment::cell_paths other = paths("base");
  CHECK(other.dataset.parent_path().parent_path() ==
        q.cache / ("0123456789abcdef-" + std::string(experiment::detail::instruction_set())));
  CHECK(other.policies != base.policies);
  for (const char* bad : {"", "..", "a/b"}) {
    q.code = bad;
    CHECK_THROWS_WITH(experiment::cache_root(q),
                      "cell: the code '" + std::string(bad) + "' is not a folder name");
  }
}

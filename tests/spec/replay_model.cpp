#include "ltldiff/spec/replay_model.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

using namespace ltldiff::spec;

namespace {
std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("ltldiff_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}
}  // namespace

TEST_CASE("a replay answers in order and then says it is exhausted", "[spec][replay]") {
  const std::string path = temp_file(
      "replay1.jsonl", "{\"answer\": \"one\"}\n\n{\"answer\": \"two\", \"user\": \"u2\"}\n");
  replay_model m(path);
  CHECK(m.remaining() == 2);
  CHECK(m("s", "anything") == "one");
  CHECK(m("s", "u2") == "two");
  CHECK_THROWS_WITH(m("s", "u3"),
                    "replay file '" + path + "' has no answer left for call 3 (it holds 2)");
}

TEST_CASE("a replay refuses a prompt it was not recorded for", "[spec][replay]") {
  const std::string path = temp_file("replay2.jsonl", "{\"answer\": \"x\", \"user\": \"u1\"}\n");
  replay_model m(path);
  CHECK_THROWS_WITH(
      m("s", "other"),
      "replay file '" + path + "', line 1: recorded for a different prompt than this call's");
}

TEST_CASE("malformed replay files are errors naming the line", "[spec][replay]") {
  const std::string bad = temp_file("replay3.jsonl", "{\"answer\": \"x\"}\n{\"nope\": 1}\n");
  CHECK_THROWS_WITH(
      replay_model(bad),
      "replay file '" + bad + "', line 2: expected an object with a string \"answer\"");
  const std::string broken = temp_file("replay4.jsonl", "{\"answer\": \n");
  CHECK_THROWS_AS(replay_model(broken), ltldiff::error);
  const std::string huge = temp_file("replay6.jsonl", "{\"answer\": \"x\", \"n\": 1e99999}\n");
  CHECK_THROWS_WITH(replay_model(huge),
                    Catch::StartsWith("replay file '" + huge + "', line 1: not JSON"));
  CHECK_THROWS_WITH(replay_model("/nonexistent/r.jsonl"),
                    "cannot open replay file '/nonexistent/r.jsonl': No such file or directory");
}

TEST_CASE("a recording replays to the same answers", "[spec][replay]") {
  const std::string path = temp_file("replay5.jsonl", "");
  std::filesystem::remove(path);
  {
    int n = 0;
    recording_model rec(
        [&n](std::string_view, std::string_view u) {
          return std::string(u) + "#" + std::to_string(++n);
        },
        path);
    CHECK(rec("sys", "a") == "a#1");
    CHECK(rec("sys", "b\n\"q\"") == "b\n\"q\"#2");
  }
  replay_model m(path);
  CHECK(m("sys", "a") == "a#1");
  CHECK(m("sys", "b\n\"q\"") == "b\n\"q\"#2");
  CHECK_THROWS(m("sys", "c"));
}

// The HTTP backend against a real httplib::Server on 127.0.0.1, with scripted replies.
#include "ltldiff/spec/chat_model.hpp"

#include <deque>
#include <mutex>
#include <thread>

#include <catch2/catch.hpp>

#include "ltldiff/spec/generate.hpp"

using namespace ltldiff::spec;
using namespace std::chrono_literals;

namespace {

struct reply {
  int status = 200;
  std::string body;
  std::chrono::milliseconds delay{0};
};

std::string content(std::string_view text) {
  return nlohmann::json{{"choices", {{{"message", {{"role", "assistant"}, {"content", text}}}}}}}
      .dump();
}

// A chat server that answers each request with the next scripted reply and records requests.
class fake_server {
 public:
  explicit fake_server(std::deque<reply> script) : script_(std::move(script)) {
    server_.Post(".*", [this](const httplib::Request& req, httplib::Response& res) {
      reply r{500, "script exhausted", 0ms};
      {
        std::lock_guard lock(mutex_);
        paths_.push_back(req.path);
        bodies_.push_back(req.body);
        auth_.push_back(req.get_header_value("Authorization"));
        if (!script_.empty()) r = script_.front(), script_.pop_front();
      }
      std::this_thread::sleep_for(r.delay);
      res.status = r.status;
      res.set_content(r.body, "application/json");
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::sleep_for(1ms);
  }
  ~fake_server() {
    server_.stop();
    thread_.join();
  }
  [[nodiscard]] std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  [[nodiscard]] std::size_t requests() {
    std::lock_guard lock(mutex_);
    return paths_.size();
  }
  std::vector<std::string> paths_, bodies_, auth_;

 private:
  httplib::Server server_;
  std::mutex mutex_;
  std::deque<reply> script_;
  int port_ = 0;
  std::thread thread_;
};

chat_endpoint endpoint(const fake_server& s) {
  chat_endpoint e;
  e.base_url = s.url();
  e.model = "test-model";
  e.api_key = "k123";
  e.timeout = 2000ms;
  e.attempts = 3;
  e.backoff = 1ms;
  return e;
}

}  // namespace

TEST_CASE("a chat completion sends the messages and returns the content", "[spec][chat]") {
  fake_server s({{200, content("hello"), 0ms}});
  chat_model m(endpoint(s));
  CHECK(m("sys text", "user text") == "hello");
  REQUIRE(s.requests() == 1);
  CHECK(s.paths_[0] == "/v1/chat/completions");
  CHECK(s.auth_[0] == "Bearer k123");
  const auto j = nlohmann::json::parse(s.bodies_[0]);
  CHECK(j["model"] == "test-model");
  CHECK(j["messages"][0]["role"] == "system");
  CHECK(j["messages"][0]["content"] == "sys text");
  CHECK(j["messages"][1]["role"] == "user");
  CHECK(j["messages"][1]["content"] == "user text");
}

TEST_CASE("the base URL may carry a path prefix", "[spec][chat]") {
  fake_server s({{200, content("a"), 0ms}, {200, content("b"), 0ms}});
  chat_endpoint e = endpoint(s);
  e.base_url = s.url() + "/v1/";
  CHECK(chat_model(e)("s", "u") == "a");
  e.base_url = s.url() + "/api";
  CHECK(chat_model(e)("s", "u") == "b");
  CHECK(s.paths_ == std::vector<std::string>{"/v1/chat/completions", "/api/v1/chat/completions"});
}

TEST_CASE("server errors are retried with backoff, client errors are not", "[spec][chat]") {
  SECTION("500 then success") {
    fake_server s({{500, "busy", 0ms}, {503, "busy", 0ms}, {200, content("ok"), 0ms}});
    CHECK(chat_model(endpoint(s))("s", "u") == "ok");
    CHECK(s.requests() == 3);
  }
  SECTION("500 every time") {
    fake_server s({{500, "boom", 0ms}, {500, "boom", 0ms}, {500, "boom", 0ms}});
    CHECK_THROWS_WITH(
        chat_model(endpoint(s))("s", "u"),
        "chat model: " + s.url() + "/v1/chat/completions: HTTP 500: boom (after 3 attempts)");
    CHECK(s.requests() == 3);
  }
  SECTION("401 at once") {
    fake_server s({{401, "bad key", 0ms}});
    CHECK_THROWS_WITH(
        chat_model(endpoint(s))("s", "u"),
        "chat model: " + s.url() + "/v1/chat/completions: HTTP 401: bad key (after 1 attempt)");
    CHECK(s.requests() == 1);
  }
}

TEST_CASE("malformed replies are clear errors", "[spec][chat]") {
  fake_server s({{200, "<html>", 0ms}, {200, R"({"choices": []})", 0ms}});
  chat_model m(endpoint(s));
  CHECK_THROWS_WITH(m("s", "u"), Catch::StartsWith("chat model: malformed reply from " + s.url() +
                                                   "/v1/chat/completions: not JSON"));
  CHECK_THROWS_WITH(m("s", "u"),
                    "chat model: malformed reply from " + s.url() +
                        "/v1/chat/completions: no string at choices[0].message.content");
}

TEST_CASE("a reply slower than the timeout fails after the attempts", "[spec][chat]") {
  fake_server s({{200, content("late"), 700ms}, {200, content("late"), 700ms}});
  chat_endpoint e = endpoint(s);
  e.timeout = 150ms;
  e.attempts = 2;
  CHECK_THROWS_WITH(
      chat_model(e)("s", "u"),
      "chat model: " + s.url() + "/v1/chat/completions: no reply within 150 ms (after 2 attempts)");
}

TEST_CASE("bad endpoints are refused up front", "[spec][chat]") {
  chat_endpoint e;
  CHECK_THROWS_WITH(chat_model(e),
                    "chat model: no base URL (set --endpoint or LTLDIFF_LLM_BASE_URL)");
  e.base_url = "ftp://x";
  e.model = "m";
  CHECK_THROWS_WITH(chat_model(e),
                    "chat model: base URL 'ftp://x' must start with http:// or https://");
  e.base_url = "http://127.0.0.1:1";  // nothing listens on port 1
  e.attempts = 1;
  CHECK_THROWS_WITH(chat_model(e)("s", "u"), Catch::Contains("request failed"));
}

TEST_CASE("generation over HTTP: malformed, wrong, failing and slow answers",
          "[spec][chat][generate]") {
  const std::string good =
      R"({"task": "Lift", "propositions": ["item grasped", "item lifted"], "ltl_formula": "G(p1 -> F p2) & F p1"})";
  fake_server s({
      {200, content("```json\n" + good + "\n```"), 0ms},  // 1 kept
      {200, content(R"({"task": "Lift",, })"), 0ms},      // 2 malformed JSON
      {200, content(R"({"task": "Lift", "propositions": ["a"], "ltl_formula": "F b"})"),
       0ms},  // 3 wrong
      {500, "overloaded", 0ms},
      {500, "overloaded", 0ms},  // 4 fails twice...
      {200, content(good), 600ms},
      {200, content(good), 600ms},  // 5 ...and is too slow twice
  });
  chat_endpoint e = endpoint(s);
  e.timeout = 300ms;
  e.attempts = 2;
  chat_model m(e);
  generate_options o;
  o.k = 5;
  const generation_result r = generate_spec("Task: Lift", m, o);
  REQUIRE(r.spec);
  CHECK(r.report.chosen == 1);
  const auto& c = r.report.candidates;
  CHECK(c[1].reason.find("malformed JSON") != std::string::npos);
  CHECK(c[2].reason.find("'b' is not a declared proposition") != std::string::npos);
  CHECK(c[3].reason.find("HTTP 500: overloaded (after 2 attempts)") != std::string::npos);
  CHECK(c[4].reason.find("no reply within 300 ms (after 2 attempts)") != std::string::npos);
}

// ltldiff/spec/chat_model.hpp — a language model behind an OpenAI-compatible
// /v1/chat/completions endpoint, over cpp-httplib (link ltldiff::http).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <string_view>
#include <thread>
#include <utility>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "ltldiff/error.hpp"

namespace ltldiff::spec {

struct chat_endpoint {
  // "http://host:port" or "https://host", optionally with a path prefix; the request goes to
  // <prefix>/v1/chat/completions, or <prefix>/chat/completions if the prefix ends in /v1.
  std::string base_url;
  std::string model;
  std::string api_key;  // sent as a bearer token when not empty
  double temperature = 0.7;
  std::chrono::milliseconds timeout{60'000};  // connect, read and write, per attempt
  int attempts = 4;  // tries for timeouts, connection errors, HTTP 429 and 5xx
  std::chrono::milliseconds backoff{500};  // before the second try; doubles after each
};

// Fills base_url, model and api_key from LTLDIFF_LLM_BASE_URL, LTLDIFF_LLM_MODEL and
// LTLDIFF_LLM_API_KEY (each optional here; chat_model checks what it needs).
[[nodiscard]] inline chat_endpoint chat_endpoint_from_environment() {
  chat_endpoint e;
  const auto get = [](const char* name) {
    const char* v = std::getenv(name);
    return v ? std::string(v) : std::string();
  };
  e.base_url = get("LTLDIFF_LLM_BASE_URL");
  e.model = get("LTLDIFF_LLM_MODEL");
  e.api_key = get("LTLDIFF_LLM_API_KEY");
  return e;
}

class chat_model {
 public:
  explicit chat_model(chat_endpoint endpoint) : e_(std::move(endpoint)) {
    if (e_.base_url.empty())
      throw error::create("chat model: no base URL (set --endpoint or LTLDIFF_LLM_BASE_URL)");
    if (e_.model.empty())
      throw error::create("chat model: no model name (set --model or LTLDIFF_LLM_MODEL)");
    const std::size_t scheme = e_.base_url.find("://");
    if (scheme == std::string::npos || (e_.base_url.compare(0, scheme, "http") != 0 &&
                                        e_.base_url.compare(0, scheme, "https") != 0))
      throw error::create("chat model: base URL '" + e_.base_url +
                          "' must start with http:// or https://");
    const std::size_t path = e_.base_url.find('/', scheme + 3);
    host_ = e_.base_url.substr(0, path);
    std::string prefix = path == std::string::npos ? "" : e_.base_url.substr(path);
    while (!prefix.empty() && prefix.back() == '/') prefix.pop_back();
    path_ = prefix + (prefix.ends_with("/v1") ? "/chat/completions" : "/v1/chat/completions");
    if (e_.attempts < 1) e_.attempts = 1;
  }

  // One chat completion: the system and user messages in, the first choice's content out.
  // Throws ltldiff::error naming the URL, the HTTP status or transport error, and the number
  // of attempts; a reply without choices[0].message.content is "malformed".
  std::string operator()(std::string_view system, std::string_view user) {
    const std::string body = nlohmann::json{
        {"model", e_.model},
        {"temperature", e_.temperature},
        {"messages",
         {{{"role", "system"}, {"content", system}},
          {{"role", "user"},
           {"content", user}}}}}.dump();
    const std::string url = host_ + path_;
    std::chrono::milliseconds wait = e_.backoff;
    std::string last;
    int attempt = 1;
    for (; attempt <= e_.attempts; ++attempt) {
      if (attempt > 1) {
        std::this_thread::sleep_for(wait);
        wait *= 2;
      }
      httplib::Client client(host_);
      client.set_connection_timeout(e_.timeout);
      client.set_read_timeout(e_.timeout);
      client.set_write_timeout(e_.timeout);
      if (!e_.api_key.empty()) client.set_bearer_token_auth(e_.api_key);
      const httplib::Result res = client.Post(path_, body, "application/json");
      if (!res) {
        last = res.error() == httplib::Error::Read
                   ? "no reply within " + std::to_string(e_.timeout.count()) + " ms"
                   : "request failed (" + httplib::to_string(res.error()) + ")";
        continue;
      }
      if (res->status == 200) return content_of(res->body, url);
      last = "HTTP " + std::to_string(res->status) + ": " + res->body.substr(0, 200);
      if (res->status != 429 && res->status < 500) break;  // the request itself is wrong
    }
    const int made = std::min(attempt, e_.attempts);
    throw error::create("chat model: " + url + ": " + last + " (after " + std::to_string(made) +
                        " attempt" + (made > 1 ? "s" : "") + ")");
  }

 private:
  static std::string content_of(const std::string& reply, const std::string& url) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(reply);
    } catch (const nlohmann::json::exception& e) {
      throw error::create("chat model: malformed reply from " + url + ": not JSON (" + e.what() +
                          ")");
    }
    const nlohmann::json* c = nullptr;
    if (j.is_object() && j.contains("choices") && j["choices"].is_array() &&
        !j["choices"].empty() && j["choices"][0].is_object() &&
        j["choices"][0].contains("message") && j["choices"][0]["message"].is_object() &&
        j["choices"][0]["message"].contains("content"))
      c = &j["choices"][0]["message"]["content"];
    if (!c || !c->is_string())
      throw error::create("chat model: malformed reply from " + url +
                          ": no string at choices[0].message.content");
    return c->get<std::string>();
  }

  chat_endpoint e_;
  std::string host_, path_;
};

}  // namespace ltldiff::spec

// ltldiff/spec/replay_model.hpp — language models for reproducible runs: replay recorded
// answers from a file, and record a live model's answers into one.
#pragma once

#include <cstddef>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ltldiff/detail/read_file.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::spec {

// Answers calls in order from a JSON Lines file: one object per line, {"answer": "..."},
// optionally with the "user" prompt it was recorded for (then a different prompt is an error:
// a replay that no longer matches its run is caught, not silently reused). Blank lines are
// skipped. Errors name the file and line.
class replay_model {
 public:
  explicit replay_model(std::string path) : path_(std::move(path)) {
    const std::string text = ltldiff::detail::read_file(path_, "replay file");
    std::size_t no = 0;
    for (std::size_t pos = 0; pos < text.size();) {
      std::size_t nl = text.find('\n', pos);
      if (nl == std::string::npos) nl = text.size();
      const std::string_view line = std::string_view(text).substr(pos, nl - pos);
      pos = nl + 1;
      ++no;
      if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(line);
      } catch (const nlohmann::json::exception& e) {
        throw error::create(where(no) + "not JSON (" + e.what() + ")");
      }
      if (!j.is_object() || !j.contains("answer") || !j["answer"].is_string())
        throw error::create(where(no) + "expected an object with a string \"answer\"");
      record r{no, j["answer"].get<std::string>(), {}, false};
      if (j.contains("user") && j["user"].is_string())
        r.user = j["user"].get<std::string>(), r.has_user = true;
      records_.push_back(std::move(r));
    }
  }

  std::string operator()(std::string_view /*system*/, std::string_view user) {
    if (next_ >= records_.size())
      throw error::create("replay file '" + path_ + "' has no answer left for call " +
                          std::to_string(next_ + 1) + " (it holds " +
                          std::to_string(records_.size()) + ")");
    const record& r = records_[next_++];
    if (r.has_user && r.user != user)
      throw error::create(where(r.line) + "recorded for a different prompt than this call's");
    return r.answer;
  }

  [[nodiscard]] std::size_t remaining() const noexcept { return records_.size() - next_; }

 private:
  struct record {
    std::size_t line;
    std::string answer, user;
    bool has_user;
  };
  [[nodiscard]] std::string where(std::size_t line) const {
    return "replay file '" + path_ + "', line " + std::to_string(line) + ": ";
  }
  std::string path_;
  std::vector<record> records_;
  std::size_t next_ = 0;
};

// Wraps a model and appends every call to a JSON Lines file that replay_model reads back.
template <class Model>
class recording_model {
 public:
  recording_model(Model inner, const std::string& path)
      : inner_(std::move(inner)), out_(path, std::ios::app) {
    if (!out_) throw error::create("cannot write replay file '" + path + "'");
  }
  std::string operator()(std::string_view system, std::string_view user) {
    std::string answer = inner_(system, user);
    out_ << nlohmann::json{{"system", system}, {"user", user}, {"answer", answer}}.dump() << '\n';
    out_.flush();
    return answer;
  }

 private:
  Model inner_;
  std::ofstream out_;
};

}  // namespace ltldiff::spec

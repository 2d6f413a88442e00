// ltldiff/spec/extract.hpp — the JSON object inside a language model's answer.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace ltldiff::spec {

struct extracted_json {
  std::string json;    // the object's text, if found
  std::string reason;  // why not, otherwise
  [[nodiscard]] bool ok() const noexcept { return reason.empty(); }
};

// Takes the first ``` fenced block if there is one (any info string such as ```json), then the
// first '{' and its matching '}' (braces inside JSON strings do not count). Text around the
// object is ignored; the object itself is not repaired (trailing commas, comments and the like
// are left for the JSON parser to reject, with its reason).
[[nodiscard]] inline extracted_json extract_json_object(std::string_view answer) {
  if (const std::size_t fence = answer.find("```"); fence != std::string_view::npos) {
    std::size_t body = answer.find('\n', fence);
    const std::size_t close = body == std::string_view::npos ? body : answer.find("```", body);
    if (body != std::string_view::npos && close != std::string_view::npos)
      answer = answer.substr(body + 1, close - body - 1);
  }
  const std::size_t open = answer.find('{');
  if (open == std::string_view::npos) return {{}, "no JSON object in the answer"};
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = open; i < answer.size(); ++i) {
    const char c = answer[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{') {
      ++depth;
    } else if (c == '}' && --depth == 0) {
      return {std::string(answer.substr(open, i - open + 1)), {}};
    }
  }
  return {{}, "the JSON object in the answer is not closed"};
}

}  // namespace ltldiff::spec

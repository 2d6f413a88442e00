// ltldiff/arm/detail/dataset_json.hpp — the demonstration manifest as JSON: a printer with
// 2-space indentation that keeps arrays of numbers and strings on one line (an embedding is 128
// numbers), and typed reads that name the field they refuse ("episodes[2].steps").
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "ltldiff/error.hpp"

namespace ltldiff::arm::detail {

using ordered_json = nlohmann::ordered_json;

// Scalars as nlohmann prints them (shortest text that reads back to the same double; strings
// escaped), objects one member a line, arrays of scalars on one line.
inline void append_json(std::string& out, const ordered_json& j, std::size_t indent = 0) {
  const auto block = [&](char open, char close, auto&& each) {
    out += open;
    out += '\n';
    each();
    out += '\n';
    out.append(indent, ' ');
    out += close;
  };
  if (j.is_object() && !j.empty()) {
    block('{', '}', [&] {
      bool first = true;
      for (auto it = j.begin(); it != j.end(); ++it) {
        if (!first) out += ",\n";
        first = false;
        out.append(indent + 2, ' ');
        out += ordered_json(it.key()).dump();
        out += ": ";
        append_json(out, it.value(), indent + 2);
      }
    });
  } else if (j.is_array() && std::any_of(j.begin(), j.end(),
                                         [](const ordered_json& x) { return x.is_structured(); })) {
    block('[', ']', [&] {
      for (std::size_t k = 0; k < j.size(); ++k) {
        if (k) out += ",\n";
        out.append(indent + 2, ' ');
        append_json(out, j[k], indent + 2);
      }
    });
  } else if (j.is_array()) {
    out += '[';
    for (std::size_t k = 0; k < j.size(); ++k) out += (k ? ", " : "") + j[k].dump();
    out += ']';
  } else {
    out += j.dump();
  }
}

// Typed access to a parsed manifest. Every refusal is an ltldiff::error
// "<source>: <field>: <why>", the field as a path from the top ("episodes[2].steps").
class json_fields {
 public:
  using json = nlohmann::json;
  explicit json_fields(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw error::create(source_ + ": " + (field.empty() ? "" : field + ": ") + why);
  }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }

  [[nodiscard]] static std::string path(const std::string& parent, std::string_view key) {
    return parent.empty() ? std::string(key) : parent + "." + std::string(key);
  }
  [[nodiscard]] static std::string path(const std::string& parent, std::size_t index) {
    return parent + "[" + std::to_string(index) + "]";
  }

  // The member `key` of the object `o` (at `parent`), which must be there.
  [[nodiscard]] const json& member(const json& o, const std::string& parent,
                                   std::string_view key) const {
    const auto it = o.find(std::string(key));  // nlohmann 3.10 has no string_view lookup
    if (it == o.end()) fail(parent, "missing field '" + std::string(key) + "'");
    return *it;
  }
  void expect_object(const json& j, const std::string& field) const {
    if (!j.is_object()) wrong(j, field, "an object");
  }
  void expect_array(const json& j, const std::string& field) const {
    if (!j.is_array()) wrong(j, field, "an array");
  }
  [[nodiscard]] std::string text(const json& j, const std::string& field) const {
    if (!j.is_string()) wrong(j, field, "a string");
    return j.get<std::string>();
  }
  [[nodiscard]] bool flag(const json& j, const std::string& field) const {
    if (!j.is_boolean()) wrong(j, field, "true or false");
    return j.get<bool>();
  }
  // A whole number in [0, max] (nlohmann keeps every non-negative integer as unsigned).
  [[nodiscard]] std::uint64_t whole(
      const json& j, const std::string& field,
      std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) const {
    if (!j.is_number_unsigned() || j.get<std::uint64_t>() > max)
      wrong(j, field, "a whole number from 0 to " + std::to_string(max));
    return j.get<std::uint64_t>();
  }
  [[nodiscard]] long count(const json& j, const std::string& field) const {
    return static_cast<long>(whole(j, field, std::uint64_t(std::numeric_limits<long>::max())));
  }
  [[nodiscard]] double number(const json& j, const std::string& field) const {
    if (!j.is_number()) wrong(j, field, "a number");
    return j.get<double>();
  }

 private:
  [[noreturn]] void wrong(const json& j, const std::string& field, const std::string& want) const {
    std::string found = j.dump();
    if (found.size() > 40) found = found.substr(0, 37) + "...";
    fail(field, "expected " + want + ", found " + found);
  }

  std::string source_;
};

}  // namespace ltldiff::arm::detail

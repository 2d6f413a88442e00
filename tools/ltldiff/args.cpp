#include "args.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

namespace ltldiff::cli {

args::args(std::string command, std::span<char*> argv) : command_(std::move(command)) {
  for (char* a : argv) items_.emplace_back(a);
}

bool args::flag(std::string_view name) {
  for (auto it = items_.begin(); it != items_.end(); ++it)
    if (*it == name) {
      items_.erase(it);
      return true;
    }
  return false;
}

std::optional<std::string> args::option(std::string_view name) {
  for (auto it = items_.begin(); it != items_.end(); ++it) {
    if (*it != name) continue;
    if (it + 1 == items_.end()) throw usage_error(std::string(name) + " needs a value");
    std::string value = *(it + 1);
    items_.erase(it, it + 2);
    return value;
  }
  return std::nullopt;
}

std::vector<std::string> args::positionals(std::size_t min, std::size_t max) {
  for (const std::string& a : items_)
    if (a.size() > 1 && a[0] == '-') throw usage_error("unknown option '" + a + "'");
  if (items_.size() < min) throw usage_error("missing argument");
  if (items_.size() > max) throw usage_error("unexpected argument '" + items_[max] + "'");
  return items_;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t begin = 0;;) {
    const std::size_t comma = text.find(',', begin);
    out.push_back(text.substr(begin, comma - begin));
    if (comma == std::string::npos) return out;
    begin = comma + 1;
  }
}

std::string read_file(const std::string& path) {
  if (path == "-") {
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    return ss.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw error("cannot open '" + path + "': " + std::strerror(errno));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw error("cannot read '" + path + "'");
  return text;
}

}  // namespace ltldiff::cli

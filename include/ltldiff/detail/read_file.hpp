// ltldiff/detail/read_file.hpp — the one whole-file reader every module and tool uses.
#pragma once

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "ltldiff/error.hpp"

namespace ltldiff::detail {

// The bytes of `path`. `what` names the kind of file in errors ("trace file", "specification"):
// "cannot open trace file 'run.csv': No such file or directory". A directory is refused by
// name (an ifstream would open it and then fail to read). Standard input is the caller's job.
[[nodiscard]] inline std::string read_file(const std::filesystem::path& path,
                                           std::string_view what = "file") {
  const std::string name = path.string();
  const auto fail = [&](std::string_view verb, std::string_view why) {
    std::string m = "cannot ";
    m.append(verb).append(" ").append(what).append(" '").append(name).append("'");
    if (!why.empty()) m.append(": ").append(why);
    return error::create(m);
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw fail("open", "Is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fail("open", std::strerror(errno));
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0)
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw fail("read", "");
  return text;
}

}  // namespace ltldiff::detail

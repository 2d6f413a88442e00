// ltldiff/detail/write_file.hpp — the one whole-file writer every module and tool uses: to a
// temporary beside the target, then renamed over it, so a failed write loses nothing.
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

// Writes `bytes` to `path.tmp`, then renames that over `path`: a failed write leaves an
// existing file as it was (the rename replaces it in one step on POSIX file systems). The new
// file has default permissions, not the old file's. `what` names the kind of file in errors
// ("cannot write SVG file 'run.svg': cannot create 'run.svg.tmp': Permission denied").
inline void write_file(const std::filesystem::path& path, std::string_view bytes,
                       std::string_view what = "file") {
  std::filesystem::path temp = path;
  temp += ".tmp";
  const std::string prefix = "cannot write " + std::string(what) + " '" + path.string() + "': ";
  std::ofstream out(temp, std::ios::binary | std::ios::trunc);
  // Nothing was created when the open fails, so there is nothing to remove.
  if (!out)
    throw error::create(prefix + "cannot create '" + temp.string() + "': " + std::strerror(errno));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  std::error_code ec;
  if (!out) {
    std::filesystem::remove(temp, ec);
    throw error::create(prefix + "error writing '" + temp.string() + "'");
  }
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(temp, ec);
    throw error::create(prefix + "cannot rename '" + temp.string() + "' to it: " + why);
  }
}

}  // namespace ltldiff::detail

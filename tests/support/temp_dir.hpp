// tests/support/temp_dir.hpp — a fresh folder under the system's temporary directory, named by
// `prefix` and two random numbers (tests running at the same time do not share one), removed
// with everything in it when the object goes.
#pragma once

#include <filesystem>
#include <random>
#include <string>
#include <system_error>

namespace ltldiff::support {

struct temp_dir {
  std::filesystem::path path;

  explicit temp_dir(const std::string& prefix) {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() /
           (prefix + "_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path);
  }
  ~temp_dir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  temp_dir(const temp_dir&) = delete;
  temp_dir& operator=(const temp_dir&) = delete;
};

}  // namespace ltldiff::support

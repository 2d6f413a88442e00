// tests/support/data_dir.hpp — paths into the repository's data/ folder for tests and
// benchmarks. The folder's absolute path is compiled into data_dir.cpp alone, so no other source
// depends on where the tree was cloned (compiler caches reuse their objects across clones).
#pragma once

#include <string>
#include <string_view>

namespace ltldiff::support {

// data_path("specs") is "<repository>/data/specs".
[[nodiscard]] std::string data_path(std::string_view relative);

}  // namespace ltldiff::support

#include "data_dir.hpp"

std::string ltldiff::support::data_path(std::string_view relative) {
  return std::string(LTLDIFF_DATA_DIR "/").append(relative);
}

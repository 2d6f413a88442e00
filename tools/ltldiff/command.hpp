// tools/ltldiff/command.hpp — one ltldiff subcommand. Each command is defined in
// commands/<name>.cpp (`extern const command <name>_command{...}`), its usage text beside the
// code that reads its flags; main.cpp lists them, so adding one touches no other command.
#pragma once

#include <string_view>

#include "args.hpp"

namespace ltldiff::cli {

struct command {
  std::string_view name;
  std::string_view summary;
  std::string_view usage;  // full help text of the command
  int (*run)(args&);       // returns the process exit code
};

}  // namespace ltldiff::cli

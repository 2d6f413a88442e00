// tools/ltldiff/command.hpp — one ltldiff subcommand, and the list of them. Each command is
// defined in commands/<name>.cpp, its usage text beside the code that reads its flags.
#pragma once

#include <array>
#include <string_view>

#include "args.hpp"

namespace ltldiff::cli {

struct command {
  std::string_view name;
  std::string_view summary;
  std::string_view usage;  // full help text of the command
  int (*run)(args&);       // returns the process exit code
};

extern const command parse_command, check_command, embed_command, robustness_command,
    monitor_command, dfa_command, equiv_command, lint_command, tensors_command, generate_command,
    arm_command, task_command, gen_data_command, inspect_command, render_command;

// In the order `ltldiff --help` lists them.
inline constexpr auto commands = std::to_array<const command*>(
    {&parse_command, &check_command, &embed_command, &robustness_command, &monitor_command,
     &dfa_command, &equiv_command, &lint_command, &tensors_command, &generate_command, &arm_command,
     &task_command, &gen_data_command, &inspect_command, &render_command});

}  // namespace ltldiff::cli

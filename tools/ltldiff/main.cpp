// ltldiff — command-line front end of the library. The LTLf commands run here; the others in
// helper executables (command.hpp, helper_commands), so this one starts in about
// 2.4 ms (docs/performance.md).
#include "command.hpp"

namespace ltldiff::cli {

extern const command parse_command, check_command, embed_command, robustness_command,
    monitor_command, dfa_command, equiv_command, lint_command, tensors_command;

// In the order `ltldiff --help` lists them.
inline constexpr auto commands = std::to_array<const command*>(
    {&parse_command, &check_command, &embed_command, &robustness_command, &monitor_command,
     &dfa_command, &equiv_command, &lint_command, &tensors_command});

}  // namespace ltldiff::cli

int main(int argc, char** argv) {
  return ltldiff::cli::run_tool(ltldiff::cli::commands, ltldiff::cli::helper_commands, argc, argv);
}

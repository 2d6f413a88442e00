// ltldiff-arm — the ltldiff commands of the arm world (they need FCL and libccd), run by
// `ltldiff` with its own arguments (command.hpp, helper_commands).
#include "../command.hpp"

namespace ltldiff::cli {

extern const command arm_command, task_command, gen_data_command, inspect_command, render_command,
    experiment_command;

inline constexpr auto arm_commands =
    std::to_array<const command*>({&arm_command, &task_command, &gen_data_command, &inspect_command,
                                   &render_command, &experiment_command});

}  // namespace ltldiff::cli

int main(int argc, char** argv) {
  return ltldiff::cli::run_tool(ltldiff::cli::arm_commands, {}, argc, argv);
}

// tools/ltldiff/command.hpp — one ltldiff subcommand. Each command is defined in
// commands/<name>.cpp (`extern const command <name>_command{...}`), its usage text beside the
// code that reads its flags; the executable that runs it lists it (main.cpp for `ltldiff`
// itself, helpers/*.cpp for the helper executables), so adding one touches no other command.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "args.hpp"

namespace ltldiff::cli {

struct command {
  std::string_view name;
  std::string_view summary;
  std::string_view usage;  // full help text of the command
  int (*run)(args&);       // returns the process exit code
};

// A command that `ltldiff` runs in a helper executable (git-style), so that `ltldiff` itself
// links only the standard library: the commands of the arm world need FCL and libccd, and
// `generate` the HTTP client with OpenSSL and brotli, whose loading and binding made every LTLf
// command start six times slower (docs/performance.md, "Start-up of the command-line tool").
struct helper_command {
  std::string_view name;
  std::string_view summary;
  std::string_view helper;  // the executable: beside ltldiff, or in its libexec folder
};

// In the order `ltldiff --help` lists them, after ltldiff's own commands.
inline constexpr auto helper_commands = std::to_array<helper_command>({
    {"generate", "an LTLf specification from a task description, by a language model",
     "ltldiff-generate"},
    {"arm", "Panda forward and inverse kinematics, one joint vector or TCP pose a line",
     "ltldiff-arm"},
    {"task", "the eleven RoboFactory tasks of the arm world: list, show, run the scripted solution",
     "ltldiff-arm"},
    {"gen-data", "a task's demonstration dataset (LTLf-guided or RoboFactory baseline generator)",
     "ltldiff-arm"},
    {"inspect", "a demonstration dataset: its manifest's summary and one line per episode",
     "ltldiff-arm"},
    {"render", "one state of a recorded demonstration as an SVG picture", "ltldiff-arm"},
    {"experiment", "the paper's experiments: one cell, the grid, the tables; --quick, the demo",
     "ltldiff-arm"},
});

// The summary of helper command `name` (the helper's own definition names it once, here).
consteval std::string_view helper_summary(std::string_view name) {
  for (const helper_command& h : helper_commands)
    if (h.name == name) return h.summary;
  throw "not a helper command";  // a compile error: consteval
}

// The whole command line of `ltldiff` or of a helper: `commands` are run here, `helpers` by
// executing their helper with the same arguments. Errors are printed as "ltldiff CMD: ...".
int run_tool(std::span<const command* const> commands, std::span<const helper_command> helpers,
             int argc, char** argv);

}  // namespace ltldiff::cli

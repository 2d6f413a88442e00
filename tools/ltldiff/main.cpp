// ltldiff — command-line front end of the library.
#include <array>
#include <iostream>
#include <span>
#include <string_view>

#include "command.hpp"

#ifndef LTLDIFF_VERSION
#error "LTLDIFF_VERSION comes from the project version in CMakeLists.txt"
#endif

namespace ltldiff::cli {

extern const command parse_command, check_command, embed_command, robustness_command,
    monitor_command, dfa_command, equiv_command, lint_command, tensors_command, generate_command,
    arm_command, task_command, gen_data_command, inspect_command, render_command,
    experiment_command;

// In the order `ltldiff --help` lists them.
inline constexpr auto commands = std::to_array<const command*>(
    {&parse_command, &check_command, &embed_command, &robustness_command, &monitor_command,
     &dfa_command, &equiv_command, &lint_command, &tensors_command, &generate_command, &arm_command,
     &task_command, &gen_data_command, &inspect_command, &render_command, &experiment_command});

}  // namespace ltldiff::cli

namespace {

void print_help(std::ostream& out) {
  out << "usage: ltldiff <command> [arguments]   (ltldiff <command> --help for details)\n\n"
         "LTLf specifications for robot learning and multi-agent diffusion policies.\n\n"
         "commands:\n";
  for (const ltldiff::cli::command* c : ltldiff::cli::commands)
    out << "  " << ltldiff::cli::padded(c->name, 12) << c->summary << '\n';
  out << "\nExit status: 0 success (or satisfied), 1 violated, 2 error.\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::span<char*> all(argv + 1, static_cast<std::size_t>(argc - 1));
  if (all.empty()) {
    print_help(std::cerr);
    return 2;
  }
  const std::string_view name = all[0];
  if (name == "--help" || name == "-h" || name == "help") {
    print_help(std::cout);
    return 0;
  }
  if (name == "--version") {
    std::cout << "ltldiff " << LTLDIFF_VERSION << '\n';
    return 0;
  }
  for (const ltldiff::cli::command* c : ltldiff::cli::commands) {
    if (c->name != name) continue;
    ltldiff::cli::args a(std::string(name), all.subspan(1));
    if (a.flag("--help") || a.flag("-h")) {
      std::cout << c->usage;
      return 0;
    }
    try {
      return c->run(a);
    } catch (const ltldiff::cli::usage_error& e) {
      std::cerr << "ltldiff " << name << ": " << e.what() << "\n\n" << c->usage;
    } catch (const std::exception& e) {
      std::cerr << "ltldiff " << name << ": " << e.what() << '\n';
    }
    return 2;
  }
  std::cerr << "ltldiff: unknown command '" << name << "'\n\n";
  print_help(std::cerr);
  return 2;
}

// The dispatcher shared by `ltldiff` and its helper executables.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "command.hpp"

#ifndef LTLDIFF_VERSION
#error "LTLDIFF_VERSION comes from the project version in CMakeLists.txt"
#endif
#ifndef LTLDIFF_HELPER_DIR
#error "LTLDIFF_HELPER_DIR: the helpers' folder relative to ltldiff's, from tools/CMakeLists.txt"
#endif

namespace ltldiff::cli {
namespace {

void print_help(std::ostream& out, std::span<const command* const> commands,
                std::span<const helper_command> helpers) {
  out << "usage: ltldiff <command> [arguments]   (ltldiff <command> --help for details)\n\n"
         "LTLf specifications for robot learning and multi-agent diffusion policies.\n\n"
         "commands:\n";
  for (const command* c : commands) out << "  " << padded(c->name, 12) << c->summary << '\n';
  for (const helper_command& h : helpers) out << "  " << padded(h.name, 12) << h.summary << '\n';
  out << "\nExit status: 0 success (or satisfied), 1 violated, 2 error.\n";
}

// Replaces this process with the helper, given the same arguments; returns only on failure.
// The helper lives beside this executable (the build tree) or in LTLDIFF_HELPER_DIR relative to
// it (an installed copy: bin/ltldiff, libexec/ltldiff/ltldiff-arm).
int run_helper(const helper_command& h, int argc, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path dir =
      ec ? std::filesystem::path(argv[0]).parent_path() : self.parent_path();
  const std::filesystem::path candidates[] = {dir / h.helper, dir / LTLDIFF_HELPER_DIR / h.helper};
  std::vector<char*> args(argv, argv + argc);
  args.push_back(nullptr);
  std::string tried;
  for (const std::filesystem::path& p : candidates) {
    const std::string path = p.lexically_normal().string();
    args[0] = const_cast<char*>(path.c_str());
    execv(path.c_str(), args.data());
    tried += (tried.empty() ? "" : ", ") + path + " (" + std::strerror(errno) + ")";
  }
  std::cerr << "ltldiff " << h.name << ": cannot run its helper " << h.helper << ": tried " << tried
            << '\n';
  return 2;
}

}  // namespace

int run_tool(std::span<const command* const> commands, std::span<const helper_command> helpers,
             int argc, char** argv) {
  const std::span<char*> all(argv + 1, static_cast<std::size_t>(argc - 1));
  if (all.empty()) {
    print_help(std::cerr, commands, helpers);
    return 2;
  }
  const std::string_view name = all[0];
  if (name == "--help" || name == "-h" || name == "help") {
    print_help(std::cout, commands, helpers);
    return 0;
  }
  if (name == "--version") {
    std::cout << "ltldiff " << LTLDIFF_VERSION << '\n';
    return 0;
  }
  for (const command* c : commands) {
    if (c->name != name) continue;
    args a(std::string(name), all.subspan(1));
    if (a.flag("--help") || a.flag("-h")) {
      std::cout << c->usage;
      return 0;
    }
    try {
      return c->run(a);
    } catch (const usage_error& e) {
      std::cerr << "ltldiff " << name << ": " << e.what() << "\n\n" << c->usage;
    } catch (const std::exception& e) {
      std::cerr << "ltldiff " << name << ": " << e.what() << '\n';
    }
    return 2;
  }
  for (const helper_command& h : helpers)
    if (h.name == name) return run_helper(h, argc, argv);
  std::cerr << "ltldiff: unknown command '" << name << "'\n\n";
  print_help(std::cerr, commands, helpers);
  return 2;
}

}  // namespace ltldiff::cli

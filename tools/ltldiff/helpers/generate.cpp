// ltldiff-generate — `ltldiff generate` (it links the HTTP model backend: cpp-httplib with
// OpenSSL and brotli), run by `ltldiff` with its own arguments (command.hpp, helper_commands).
#include "../command.hpp"

namespace ltldiff::cli {

extern const command generate_command;

inline constexpr auto generate_commands = std::to_array<const command*>({&generate_command});

}  // namespace ltldiff::cli

int main(int argc, char** argv) {
  return ltldiff::cli::run_tool(ltldiff::cli::generate_commands, {}, argc, argv);
}

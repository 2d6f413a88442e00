// ltldiff parse: a formula in normal form.
#include <iostream>

#include "../command.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/print.hpp"

namespace ltldiff::cli {
namespace parse_command_impl {
namespace {

int run(args& a) {
  const bool full = a.flag("--full-parens");
  const formula_input in(a);
  ltlf::formula_store store;
  const ltlf::formula f = ltlf::parse(store, in.formula());
  std::cout << ltlf::to_string(store, f, {.full_parens = full}) << '\n';
  return 0;
}

}  // namespace
}  // namespace parse_command_impl

extern const command parse_command{
    "parse", "print a formula in normal form",
    "usage: ltldiff parse (FORMULA | -f FILE) [--full-parens]\n"
    "\n"
    "Parses an LTLf formula and prints it with canonical operators and minimal\n"
    "parentheses (every compound operand parenthesised with --full-parens).\n"
    "  -f FILE         read the formula from FILE ('-' for standard input)\n"
    "  --full-parens   parenthesise every compound operand\n"
    "Exit status: 0 parsed, 2 error (the message shows the place with a caret).\n",
    parse_command_impl::run};

}  // namespace ltldiff::cli

// ltldiff equiv: are two formulas equivalent on finite traces?
#include <iostream>

#include "../command.hpp"
#include "ltldiff/ltlf/dfa.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/read_trace.hpp"

namespace ltldiff::cli {
namespace equiv_command_impl {
namespace {

int run(args& a) {
  const std::vector<std::string> pos = a.positionals(2, 2);
  ltlf::formula_store store;
  const ltlf::formula f = ltlf::parse(store, pos[0]), g = ltlf::parse(store, pos[1]);
  const ltlf::equivalence e = ltlf::check_equivalence(store, f, g);
  if (e.equivalent) {
    std::cout << "equivalent\n";
    return 0;
  }
  std::cout << "different\n"
            << ltlf::to_string(*e.witness) << "  (satisfies the "
            << (e.first_accepts ? "first" : "second") << " formula only)\n";
  return 1;
}

}  // namespace
}  // namespace equiv_command_impl

extern const command equiv_command{
    "equiv", "are two formulas equivalent on finite traces?",
    "usage: ltldiff equiv FORMULA1 FORMULA2\n"
    "\n"
    "Prints 'equivalent', or 'different' and a shortest trace that tells them apart.\n"
    "Exit status: 0 equivalent, 1 different, 2 error.\n",
    equiv_command_impl::run};

}  // namespace ltldiff::cli

// ltldiff dfa: the minimal DFA of a formula.
#include <iostream>

#include "../command.hpp"
#include "ltldiff/ltlf/dfa.hpp"
#include "ltldiff/ltlf/parse.hpp"

namespace ltldiff::cli {
namespace {

int run(args& a) {
  const bool dot = a.flag("--dot");
  const formula_input in(a);
  ltlf::formula_store store;
  const ltlf::dfa d = ltlf::to_dfa(store, ltlf::parse(store, in.formula()));
  std::cout << (dot ? d.to_dot() : d.summary());
  return 0;
}

}  // namespace

const command dfa_command{
    "dfa", "the minimal DFA of a formula",
    "usage: ltldiff dfa (FORMULA | -f FILE) [--dot]\n"
    "\n"
    "Prints the states and guarded transitions of the minimal DFA accepting exactly the\n"
    "non-empty finite traces that satisfy the formula; --dot prints Graphviz instead.\n",
    run};

}  // namespace ltldiff::cli

// ltldiff dfa: the minimal DFA of a formula.
#include <iostream>

#include "../command.hpp"
#include "ltldiff/ltlf/dfa.hpp"
#include "ltldiff/ltlf/parse.hpp"

namespace ltldiff::cli {
namespace dfa_command_impl {
namespace {

int run(args& a) {
  const bool dot = a.flag("--dot");
  ltlf::dfa_options options;
  if (const auto n = a.option("--max-states"))
    options.max_states = parse_number<std::size_t>(*n, "--max-states", 1);
  if (const auto n = a.option("--max-nodes"))
    options.max_nodes = parse_number<std::size_t>(*n, "--max-nodes", 1);
  const formula_input in(a);
  ltlf::formula_store store;
  const ltlf::dfa d = ltlf::to_dfa(store, ltlf::parse(store, in.formula()), {}, options);
  std::cout << (dot ? d.to_dot() : d.summary());
  return 0;
}

}  // namespace
}  // namespace dfa_command_impl

extern const command dfa_command{
    "dfa", "the minimal DFA of a formula",
    "usage: ltldiff dfa (FORMULA | -f FILE) [--dot] [--max-states N] [--max-nodes N]\n"
    "\n"
    "Prints the states and guarded transitions of the minimal DFA accepting exactly the\n"
    "non-empty finite traces that satisfy the formula; --dot prints Graphviz instead.\n"
    "The construction stops with an error past N states in any automaton it builds\n"
    "(--max-states, default 1000000) or N nodes in their decision diagrams (--max-nodes,\n"
    "default 16000000).\n",
    dfa_command_impl::run};

}  // namespace ltldiff::cli

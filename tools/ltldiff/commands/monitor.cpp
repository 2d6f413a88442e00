// ltldiff monitor: four-valued verdicts on every prefix of a trace, from the minimal DFA.
#include <iostream>

#include "../command.hpp"
#include "ltldiff/ltlf/dfa.hpp"
#include "ltldiff/ltlf/monitor.hpp"
#include "ltldiff/ltlf/parse.hpp"

namespace ltldiff::cli {
namespace monitor_command_impl {
namespace {

int run(args& a) {
  const formula_input in(a, 1, "trace", "--trace");
  ltlf::formula_store store;
  const ltlf::formula f = ltlf::parse(store, in.formula());
  ltlf::dfa_monitor m(ltlf::to_dfa(store, f));
  const ltlf::trace tr = read_trace(in, m.automaton().atoms());
  std::string out;
  std::size_t t = 0;
  for (ltlf::verdict v : m.run(tr))
    out.append(std::to_string(t++)).append(" ").append(ltlf::to_string(v)).append("\n");
  std::cout << out;
  return 0;
}

}  // namespace
}  // namespace monitor_command_impl

extern const command monitor_command{
    "monitor", "four-valued verdicts of a formula on every prefix of a trace",
    "usage: ltldiff monitor (FORMULA | -f FILE) (TRACE.csv | - | --trace STEPS)\n"
    "\n"
    "Prints '<step> <verdict>' for every step, from the formula's minimal DFA:\n"
    "  satisfied             every continuation (and stopping now) satisfies the formula\n"
    "  violated              no continuation satisfies it\n"
    "  presumably-satisfied  the prefix as it stands satisfies it; a continuation could change it\n"
    "  presumably-violated   the prefix as it stands violates it; a continuation could change it\n"
    "The trace is read as by 'ltldiff check'.\n"
    "Exit status: 0 printed, 2 error.\n",
    monitor_command_impl::run};

}  // namespace ltldiff::cli

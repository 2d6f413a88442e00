// ltldiff check: does a finite trace satisfy a formula?
#include <iostream>

#include "../command.hpp"
#include "ltldiff/ltlf/evaluate.hpp"
#include "ltldiff/ltlf/parse.hpp"

namespace ltldiff::cli {
namespace check_command_impl {
namespace {

int run(args& a) {
  const bool positions = a.flag("--positions");
  const formula_input in(a, 1, "trace", "--trace");
  ltlf::formula_store store;
  const ltlf::formula f = ltlf::parse(store, in.formula());
  ltlf::evaluator ev(store, f);
  const ltlf::trace tr = read_trace(in, ev.code().atoms());
  if (positions) {
    const std::vector<bool> v = ev.holds_at_each_step(tr);
    std::string out;
    for (std::size_t t = 0; t < v.size(); ++t)
      out += std::to_string(t) + (v[t] ? " satisfied\n" : " violated\n");
    std::cout << out;
    return v[0] ? 0 : 1;
  }
  const bool ok = ev.holds(tr);
  std::cout << (ok ? "satisfied" : "violated") << '\n';
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace check_command_impl

extern const command check_command{
    "check", "check a formula on a finite trace",
    "usage: ltldiff check (FORMULA | -f FILE) (TRACE.csv | - | --trace STEPS) [--positions]\n"
    "\n"
    "Prints 'satisfied' or 'violated': does the trace satisfy the formula at step 0?\n"
    "  TRACE.csv       header row of proposition names, one row of 0/1 per step; columns\n"
    "                  the formula does not use are ignored\n"
    "  -               the CSV trace on standard input\n"
    "  --trace STEPS   compact trace: ';' between steps, ',' between true propositions,\n"
    "                  e.g. 'a,b;;c' (a formula proposition never named is false throughout)\n"
    "  -f FILE         read the formula from FILE ('-' for standard input)\n"
    "  --positions     print '<step> <verdict>' for every step instead\n"
    "Exit status: 0 satisfied, 1 violated, 2 error.\n",
    check_command_impl::run};

}  // namespace ltldiff::cli

// ltldiff lint: satisfiable, valid, vacuous, unused — for a formula or a specification.
#include <iostream>

#include "../command.hpp"
#include "ltldiff/ltlf/lint.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/spec/spec.hpp"

namespace ltldiff::cli {
namespace lint_command_impl {
namespace {

int run(args& a) {
  const auto props = a.option("--props");
  const formula_input in(a);
  ltlf::lint_report r;
  const std::string& arg = in.formula();
  if (!in.from_file() && arg.size() > 5 && arg.ends_with(".json")) {
    spec::task_spec s = spec::task_spec::read_file(arg);
    std::cout << s.task() << ": " << s.ltl_formula() << '\n';
    r = ltlf::lint(s.store(), s.formula(), s.atoms());
  } else {
    const std::vector<std::string> declared =
        props ? split_list(*props) : std::vector<std::string>{};
    ltlf::formula_store store;
    r = ltlf::lint(store, ltlf::parse(store, arg), declared);
  }
  std::cout << r.to_string();
  return r.usable() ? 0 : 1;
}

}  // namespace
}  // namespace lint_command_impl

extern const command lint_command{
    "lint", "check a formula or specification: satisfiable, valid, vacuous, unused",
    "usage: ltldiff lint (FORMULA | -f FILE | SPEC.json) [--props P1,P2,...]\n"
    "\n"
    "Reports, from the minimal DFA: unsatisfiable (with a minimal set of conflicting\n"
    "conjuncts, and whether reading X as WX repairs it), valid, a shortest satisfying and\n"
    "violating trace, declared propositions the formula never uses (--props, or a spec's),\n"
    "and vacuous subformula occurrences.\n"
    "Exit status: 0 usable, 1 unsatisfiable or valid, 2 error.\n",
    lint_command_impl::run};

}  // namespace ltldiff::cli

// ltldiff dfa / equiv / monitor / lint.
#include <iostream>

#include "commands.hpp"
#include "ltldiff/ltlf.hpp"
#include "ltldiff/spec/spec.hpp"

namespace ltldiff::cli {

namespace {

ltlf::trace read_trace_argument(const std::vector<std::string>& pos, const std::optional<std::string>& compact,
                                const std::vector<std::string>& atoms) {
  if (compact) return ltlf::parse_trace_string(*compact, atoms, "--trace");
  return ltlf::read_trace_csv_file(pos.at(0));
}

}  // namespace

int run_dfa(args& a) {
  const bool dot = a.flag("--dot");
  const formula_input in(a);
  std::vector<std::string> pos = a.positionals(in.positionals_taken(), in.positionals_taken());
  ltlf::formula_store store;
  const ltlf::dfa d = ltlf::to_dfa(store, ltlf::parse(store, in.take(pos)));
  std::cout << (dot ? d.to_dot() : d.summary());
  return 0;
}

int run_equiv(args& a) {
  std::vector<std::string> pos = a.positionals(2, 2);
  ltlf::formula_store store;
  const ltlf::formula f = ltlf::parse(store, pos[0]), g = ltlf::parse(store, pos[1]);
  const ltlf::equivalence e = ltlf::check_equivalence(store, f, g);
  if (e.equivalent) {
    std::cout << "equivalent\n";
    return 0;
  }
  std::cout << "different\n" << ltlf::to_string(*e.witness) << "  (satisfies the "
            << (e.first_accepts ? "first" : "second") << " formula only)\n";
  return 1;
}

int run_monitor(args& a) {
  const auto compact = a.option("--trace");
  const formula_input in(a);
  const std::size_t want = in.positionals_taken() + (compact ? 0 : 1);
  std::vector<std::string> pos = a.positionals(want, want);
  ltlf::formula_store store;
  const ltlf::formula f = ltlf::parse(store, in.take(pos));
  ltlf::dfa_monitor m(ltlf::to_dfa(store, f));
  const ltlf::trace tr = read_trace_argument(pos, compact, m.automaton().atoms());
  std::string out;
  std::size_t t = 0;
  for (ltlf::verdict v : m.run(tr)) out += std::to_string(t++) + ' ' + std::string(ltlf::to_string(v)) + '\n';
  std::cout << out;
  return 0;
}

int run_lint(args& a) {
  const auto props = a.option("--props");
  const formula_input in(a);
  std::vector<std::string> pos = a.positionals(in.positionals_taken(), in.positionals_taken());
  ltlf::lint_report r;
  const std::string arg = in.file ? std::string() : pos[0];
  if (!in.file && arg.size() > 5 && arg.ends_with(".json")) {
    spec::task_spec s = spec::task_spec::read_file(arg);
    std::cout << s.task() << ": " << s.ltl_formula() << '\n';
    r = ltlf::lint(s.store(), s.formula(), s.atoms());
  } else {
    const std::vector<std::string> declared = props ? split_list(*props) : std::vector<std::string>{};
    ltlf::formula_store store;
    r = ltlf::lint(store, ltlf::parse(store, in.take(pos)), declared);
  }
  std::cout << r.to_string();
  return r.usable() ? 0 : 1;
}

}  // namespace ltldiff::cli

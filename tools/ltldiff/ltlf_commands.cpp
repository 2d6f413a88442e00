// ltldiff parse / check.
#include <iostream>

#include "commands.hpp"
#include "ltldiff/ltlf.hpp"

namespace ltldiff::cli {

namespace {

// Where FORMULA comes from: `-f FILE` (read before the positionals are counted) or the first
// positional.
struct formula_input {
  explicit formula_input(args& a) : file(a.option("-f")) {}
  [[nodiscard]] std::size_t positionals_taken() const { return file ? 0 : 1; }
  [[nodiscard]] bool from_stdin() const { return file && *file == "-"; }
  // Reads the formula, consuming its positional if it is one.
  std::string take(std::vector<std::string>& positionals) const {
    if (file) return read_file(*file);
    std::string text = std::move(positionals.front());
    positionals.erase(positionals.begin());
    return text;
  }
  std::optional<std::string> file;
};

}  // namespace

int run_parse(args& a) {
  const bool full = a.flag("--full-parens");
  const formula_input in(a);
  std::vector<std::string> pos = a.positionals(in.positionals_taken(), in.positionals_taken());
  ltlf::formula_store store;
  const ltlf::formula f = ltlf::parse(store, in.take(pos));
  std::cout << ltlf::to_string(store, f, {.full_parens = full}) << '\n';
  return 0;
}

int run_check(args& a) {
  const bool positions = a.flag("--positions");
  const auto compact = a.option("--trace");
  const formula_input in(a);
  const std::size_t want = in.positionals_taken() + (compact ? 0 : 1);
  std::vector<std::string> pos = a.positionals(want, want);
  if (!compact && pos.back() == "-" && in.from_stdin())
    throw usage_error("the formula and the trace cannot both come from standard input");
  ltlf::formula_store store;
  const ltlf::formula f = ltlf::parse(store, in.take(pos));
  ltlf::evaluator ev(store, f);
  const ltlf::trace tr = compact
                             ? ltlf::parse_trace_string(*compact, ev.code().atoms(), "--trace")
                             : ltlf::read_trace_csv_file(pos[0]);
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

}  // namespace ltldiff::cli

// ltldiff robustness: quantitative satisfaction on real-valued signals, and its gradient.
#include <iostream>

#include "../command.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/robustness.hpp"
#include "ltldiff/ltlf/signals.hpp"

namespace ltldiff::cli {
namespace robustness_command_impl {
namespace {

int run(args& a) {
  const bool grad = a.flag("--grad");
  const auto smooth = a.option("--smooth");
  const auto bottom = a.option("--bottom");
  const formula_input in(a, 1, "signals");
  ltlf::robustness_options<double> o;
  if (smooth) o.temperature = parse_number<double>(*smooth, "--smooth", 0);
  if (bottom) o.bottom = parse_number<double>(*bottom, "--bottom");
  ltlf::formula_store store;
  const ltlf::formula f = ltlf::parse(store, in.formula());
  const ltlf::signal_table<double> table =
      ltlf::parse_signals_csv(in.data_text(), input_name(in.data_path()));
  ltlf::robustness_evaluator<double> r(store, f);
  if (!grad) {
    std::cout << format_number(r.value(table.view(), o)) << '\n';
    return 0;
  }
  const std::size_t width = table.propositions.size();
  std::vector<double> g(table.values.size());
  std::string out = format_number(r.gradient(table.view(), g.data(), o)) + '\n';
  for (std::size_t p = 0; p < width; ++p) {
    if (p) out += ',';
    append_csv_field(out, table.propositions[p]);
  }
  out += '\n';
  for (std::size_t t = 0; t < table.steps(); ++t)
    for (std::size_t p = 0; p < width; ++p)
      out += format_number(g[t * width + p]) + (p + 1 == width ? "\n" : ",");
  std::cout << out;
  return 0;
}

}  // namespace
}  // namespace robustness_command_impl

extern const command robustness_command{
    "robustness", "quantitative satisfaction of a formula on real-valued signals",
    "usage: ltldiff robustness (FORMULA | -f FILE) SIGNALS.csv [--smooth TEMP] [--bottom B] "
    "[--grad]\n"
    "\n"
    "Prints the robustness at step 0 ('inf'/'-inf' where the semantics gives them): > 0 means\n"
    "satisfied, < 0 violated. SIGNALS.csv has a header of proposition names and one row of\n"
    "real predicate values per step ('-' reads standard input).\n"
    "  --smooth TEMP   log-sum-exp soft max/min at this temperature (default: exact min/max)\n"
    "  --bottom B      the value of false and of strong X past the end (default -inf)\n"
    "  --grad          then print d(robustness)/d(value) as CSV, same header and shape\n"
    "  -f FILE         read the formula from FILE\n"
    "Exit status: 0 printed, 2 error.\n",
    robustness_command_impl::run};

}  // namespace ltldiff::cli

// ltldiff parse / check.
#include <charconv>
#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "ltldiff/ltlf.hpp"

namespace ltldiff::cli {

namespace {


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

namespace {
std::string number(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}
double parse_number(const std::string& text, const char* option) {
  double v = 0;
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || p != end || std::isnan(v))
    throw usage_error(std::string(option) + " must be a number, not '" + text + "'");
  return v;
}
}  // namespace

int run_robustness(args& a) {
  const bool grad = a.flag("--grad");
  const auto smooth = a.option("--smooth");
  const auto bottom = a.option("--bottom");
  const formula_input in(a);
  std::vector<std::string> pos = a.positionals(in.positionals_taken() + 1, in.positionals_taken() + 1);
  if (pos.back() == "-" && in.from_stdin())
    throw usage_error("the formula and the signals cannot both come from standard input");
  ltlf::robustness_options<double> o;
  if (smooth) o.temperature = parse_number(*smooth, "--smooth");
  if (o.temperature < 0) throw usage_error("--smooth must be ≥ 0");
  if (bottom) o.bottom = parse_number(*bottom, "--bottom");
  ltlf::formula_store store;
  const ltlf::formula f = ltlf::parse(store, in.take(pos));
  const std::string path = pos[0];
  const ltlf::signal_table<double> table =
      ltlf::parse_signals_csv(read_file(path), path == "-" ? "<stdin>" : path);
  ltlf::robustness_evaluator<double> r(store, f);
  if (!grad) {
    std::cout << number(r.value(table.view(), o)) << '\n';
    return 0;
  }
  std::vector<double> g(table.values.size());
  std::string out = number(r.gradient(table.view(), g.data(), o)) + '\n';
  for (std::size_t p = 0; p < table.propositions.size(); ++p) {
    if (p) out += ',';
    const std::string& name = table.propositions[p];
    if (name.find_first_of(",\"\n") == std::string::npos && name.front() != ' ' && name.back() != ' ') {
      out += name;
    } else {  // CSV quoting: "" inside quotes is a quote
      out += '"';
      for (char c : name) out += c == '"' ? std::string("\"\"") : std::string(1, c);
      out += '"';
    }
  }
  out += '\n';
  for (std::size_t t = 0; t < table.steps(); ++t)
    for (std::size_t p = 0; p < table.propositions.size(); ++p)
      out += number(g[t * table.propositions.size() + p]) + (p + 1 == table.propositions.size() ? "\n" : ",");
  std::cout << out;
  return 0;
}

int run_embed(args& a) {
  const auto props_text = a.option("--props");
  const auto dim_text = a.option("--dim");
  const std::string format = a.option("--format").value_or("csv");
  const formula_input in(a);
  std::vector<std::string> pos = a.positionals(in.positionals_taken(), in.positionals_taken());
  if (!props_text) throw usage_error("missing --props (the task's propositions, comma-separated)");
  if (format != "csv" && format != "json")
    throw usage_error("--format must be csv or json, not '" + format + "'");
  std::size_t dim = ltlf::paper_embedding_dim;
  if (dim_text) {
    const char* end = dim_text->data() + dim_text->size();
    const auto [p, ec] = std::from_chars(dim_text->data(), end, dim);
    if (ec != std::errc() || p != end || dim == 0)
      throw usage_error("--dim must be a positive integer, not '" + *dim_text + "'");
  }
  const std::vector<std::string> props = split_list(*props_text);
  ltlf::formula_store store;
  const std::vector<float> z = ltlf::embed<float>(store, ltlf::parse(store, in.take(pos)), props, dim);
  std::string out = format == "json" ? "[" : "";
  char buf[32];
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (i) out += ',';
    out.append(buf, std::to_chars(buf, buf + sizeof buf, z[i]).ptr);
  }
  out += format == "json" ? "]\n" : "\n";
  std::cout << out;
  return 0;
}

}  // namespace ltldiff::cli

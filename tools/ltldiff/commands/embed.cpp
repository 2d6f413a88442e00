// ltldiff embed: the paper's AST embedding of a formula.
#include <iostream>

#include "../command.hpp"
#include "ltldiff/ltlf/embedding.hpp"
#include "ltldiff/ltlf/parse.hpp"

namespace ltldiff::cli {
namespace embed_command_impl {
namespace {

int run(args& a) {
  const auto props_text = a.option("--props");
  const auto dim_text = a.option("--dim");
  const std::string format = a.option("--format").value_or("csv");
  if (!props_text)
    throw usage_error::create("missing --props (the task's propositions, comma-separated)");
  if (format != "csv" && format != "json")
    throw usage_error::create("--format must be csv or json, not '" + format + "'");
  const std::size_t dim =
      dim_text ? parse_number<std::size_t>(*dim_text, "--dim", 1) : ltlf::paper_embedding_dim;
  const formula_input in(a);  // reads the formula (maybe standard input): after the checks
  const std::vector<std::string> props = split_list(*props_text);
  ltlf::formula_store store;
  const std::vector<float> z =
      ltlf::embed<float>(store, ltlf::parse(store, in.formula()), props, dim);
  std::string out = format == "json" ? "[" : "";
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (i) out += ',';
    out += format_number(z[i]);
  }
  out += format == "json" ? "]\n" : "\n";
  std::cout << out;
  return 0;
}

}  // namespace
}  // namespace embed_command_impl

extern const command embed_command{
    "embed", "the paper's AST embedding of a formula",
    "usage: ltldiff embed (FORMULA | -f FILE) --props P1,P2,... [--dim 128] [--format csv|json]\n"
    "\n"
    "Prints the fixed-length vector z of the paper's Eq. 4-6: leaves one-hot over the\n"
    "propositions in the order given, internal nodes [one-hot(F G X U & | -> !) | mean of\n"
    "children], & and | chains flattened, zero-padded to --dim. Operators outside those\n"
    "eight are rewritten first (docs/embedding.md).\n"
    "  --props LIST    the task's propositions, comma-separated, in declared order\n"
    "  --dim N         length of the vector (default 128)\n"
    "  --format F      csv (one line, default) or json (an array)\n"
    "  -f FILE         read the formula from FILE\n"
    "Exit status: 0 printed, 2 error (e.g. the formula needs more than --dim entries).\n",
    embed_command_impl::run};

}  // namespace ltldiff::cli

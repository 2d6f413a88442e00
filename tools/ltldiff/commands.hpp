// tools/ltldiff/commands.hpp — the ltldiff subcommands. Each returns the process exit code.
#pragma once

#include <string_view>

#include "args.hpp"

namespace ltldiff::cli {

struct command {
  std::string_view name;
  std::string_view summary;
  std::string_view usage;  // full help text of the command
  int (*run)(args&);
};

int run_parse(args&);
int run_check(args&);
int run_embed(args&);
int run_generate(args&);
int run_robustness(args&);
int run_dfa(args&);
int run_equiv(args&);
int run_monitor(args&);
int run_lint(args&);
int run_tensors(args&);

inline constexpr command commands[] = {
    {"parse", "print a formula in normal form",
     "usage: ltldiff parse (FORMULA | -f FILE) [--full-parens]\n"
     "\n"
     "Parses an LTLf formula and prints it with canonical operators and minimal\n"
     "parentheses (every compound operand parenthesised with --full-parens).\n"
     "  -f FILE         read the formula from FILE ('-' for standard input)\n"
     "  --full-parens   parenthesise every compound operand\n"
     "Exit status: 0 parsed, 2 error (the message shows the place with a caret).\n",
     run_parse},
    {"check", "check a formula on a finite trace",
     "usage: ltldiff check (FORMULA | -f FILE) (TRACE.csv | - | --trace STEPS) [--positions]\n"
     "\n"
     "Prints 'satisfied' or 'violated': does the trace satisfy the formula at step 0?\n"
     "  TRACE.csv       header row of proposition names, one row of 0/1 per step\n"
     "  -               the CSV trace on standard input\n"
     "  --trace STEPS   compact trace: ';' between steps, ',' between true propositions,\n"
     "                  e.g. 'a,b;;c' (over the formula's propositions)\n"
     "  -f FILE         read the formula from FILE\n"
     "  --positions     print '<step> <verdict>' for every step instead\n"
     "Exit status: 0 satisfied, 1 violated, 2 error.\n",
     run_check},
    {"embed", "the paper's AST embedding of a formula",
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
     run_embed},
    {"robustness", "quantitative satisfaction of a formula on real-valued signals",
     "usage: ltldiff robustness (FORMULA | -f FILE) SIGNALS.csv [--smooth TEMP] [--bottom B] [--grad]\n"
     "\n"
     "Prints the robustness at step 0 ('inf'/'-inf' where the semantics gives them): > 0 means\n"
     "satisfied, < 0 violated. SIGNALS.csv has a header of proposition names and one row of\n"
     "real predicate values per step ('-' reads standard input).\n"
     "  --smooth TEMP   log-sum-exp soft max/min at this temperature (default: exact min/max)\n"
     "  --bottom B      the value of false and of strong X past the end (default -inf)\n"
     "  --grad          then print d(robustness)/d(value) as CSV, same header and shape\n"
     "  -f FILE         read the formula from FILE\n"
     "Exit status: 0 printed, 2 error.\n",
     run_robustness},
    {"monitor", "four-valued verdicts of a formula on every prefix of a trace",
     "usage: ltldiff monitor (FORMULA | -f FILE) (TRACE.csv | - | --trace STEPS)\n"
     "\n"
     "Prints '<step> <verdict>' for every step, from the formula's minimal DFA:\n"
     "  satisfied             every continuation (and stopping now) satisfies the formula\n"
     "  violated              no continuation satisfies it\n"
     "  presumably-satisfied  the prefix as it stands satisfies it; a continuation could change it\n"
     "  presumably-violated   the prefix as it stands violates it; a continuation could change it\n"
     "Exit status: 0 printed, 2 error.\n",
     run_monitor},
    {"dfa", "the minimal DFA of a formula",
     "usage: ltldiff dfa (FORMULA | -f FILE) [--dot]\n"
     "\n"
     "Prints the states and guarded transitions of the minimal DFA accepting exactly the\n"
     "non-empty finite traces that satisfy the formula; --dot prints Graphviz instead.\n",
     run_dfa},
    {"equiv", "are two formulas equivalent on finite traces?",
     "usage: ltldiff equiv FORMULA1 FORMULA2\n"
     "\n"
     "Prints 'equivalent', or 'different' and a shortest trace that tells them apart.\n"
     "Exit status: 0 equivalent, 1 different, 2 error.\n",
     run_equiv},
    {"lint", "check a formula or specification: satisfiable, valid, vacuous, unused",
     "usage: ltldiff lint (FORMULA | -f FILE | SPEC.json) [--props P1,P2,...]\n"
     "\n"
     "Reports, from the minimal DFA: unsatisfiable (with a minimal set of conflicting\n"
     "conjuncts, and whether reading X as WX repairs it), valid, a shortest satisfying and\n"
     "violating trace, declared propositions the formula never uses (--props, or a spec's),\n"
     "and vacuous subformula occurrences.\n"
     "Exit status: 0 usable, 1 unsatisfiable or valid, 2 error.\n",
     run_lint},
    {"tensors", "list the tensors and metadata of a safetensors weight file",
     "usage: ltldiff tensors FILE.safetensors\n"
     "\n"
     "Prints each metadata entry ('metadata KEY = VALUE'), then each tensor as\n"
     "'NAME DTYPE [SHAPE]' in name order, then the totals. The whole file is checked\n"
     "(docs/safetensors.md); a malformed one is reported with the byte and tensor.\n"
     "Exit status: 0 listed, 2 error.\n",
     run_tensors},
    {"generate", "an LTLf specification from a task description, by a language model",
     "usage: ltldiff generate --task-file T.txt (--endpoint URL --model NAME | --replay FILE)\n"
     "                        [-k 10] [--out spec.json] [--record FILE]\n"
     "\n"
     "Asks the model k times with the paper's prompt, validates each answer, lets the model\n"
     "re-examine the distinct valid ones (or falls back to the largest group of equivalent\n"
     "candidates) and prints the chosen {task, propositions, ltl_formula} JSON. One line per\n"
     "candidate goes to standard error.\n"
     "  --task-file T   the task description (Task:, Agent:, description, Target Condition:)\n"
     "  --endpoint URL  an OpenAI-compatible server (default LTLDIFF_LLM_BASE_URL); the API key\n"
     "                  comes from LTLDIFF_LLM_API_KEY\n"
     "  --model NAME    the model to ask (default LTLDIFF_LLM_MODEL)\n"
     "  --replay FILE   answer from recorded answers (JSON Lines) instead of a server\n"
     "  --record FILE   append every question and answer to FILE, for --replay later\n"
     "  -k N            candidates to ask for (default 10)\n"
     "  --out FILE      write the specification to FILE instead of standard output\n"
     "Exit status: 0 a specification was chosen, 2 none was valid or an error.\n",
     run_generate},
};

}  // namespace ltldiff::cli

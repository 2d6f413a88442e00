// ltldiff/ltlf.hpp — the LTLf module: formulas, transforms, parsing, printing, traces,
// evaluation, automata.
#pragma once

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/dfa.hpp"
#include "ltldiff/ltlf/embedding.hpp"
#include "ltldiff/ltlf/evaluate.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/fwd.hpp"
#include "ltldiff/ltlf/lint.hpp"
#include "ltldiff/ltlf/monitor.hpp"
#include "ltldiff/ltlf/naive.hpp"
#include "ltldiff/ltlf/op.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "ltldiff/ltlf/program.hpp"
#include "ltldiff/ltlf/read_trace.hpp"
#include "ltldiff/ltlf/rewrite.hpp"
#include "ltldiff/ltlf/robustness.hpp"
#include "ltldiff/ltlf/signals.hpp"
#include "ltldiff/ltlf/trace.hpp"
#include "ltldiff/ltlf/transform.hpp"

// ltldiff/ltlf/fwd.hpp — declarations of the LTLf module's main types and their defaults.
#pragma once

#include <cstdint>
#include <string>

namespace ltldiff::ltlf {

enum class op : std::uint8_t;
class formula;
template <class Atom>
struct atom_traits;
template <class Atom = std::string>
class basic_formula_store;
using formula_store = basic_formula_store<>;
class trace;
class trace_batch;
class program;
class evaluator;
class alphabet;
class dfa;

}  // namespace ltldiff::ltlf

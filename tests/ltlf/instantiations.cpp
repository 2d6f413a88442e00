// Explicit instantiations: every member of the module's class templates compiles, once.
#include "ltldiff/ltlf.hpp"

template class ltldiff::ltlf::basic_formula_store<std::string>;
template class ltldiff::ltlf::detail::progression<std::string>;
template class ltldiff::ltlf::robustness_evaluator<double>;
template std::vector<float> ltldiff::ltlf::embed<float, std::string>(
    ltldiff::ltlf::formula_store&, ltldiff::ltlf::formula, const std::vector<std::string>&,
    std::size_t);

// Explicit instantiations: every member of the module's class templates compiles, once.
#include "ltldiff/arm.hpp"

#include <type_traits>

template class ltldiff::arm::serial_chain<double, 7>;
template class ltldiff::arm::serial_chain<float, 7>;
template class ltldiff::arm::serial_chain<double, 2>;
template class ltldiff::arm::ik_solver<double, 7>;
template class ltldiff::arm::ik_solver<float, 7>;
template struct ltldiff::arm::frame<double>;
template struct ltldiff::arm::frame<float>;

// The defaults of arm/fwd.hpp reach every defining header.
static_assert(std::is_same_v<ltldiff::arm::frame<>, ltldiff::arm::frame<double>>);
static_assert(std::is_same_v<ltldiff::arm::ik_options<>, ltldiff::arm::ik_options<double>>);
static_assert(std::is_same_v<ltldiff::arm::panda_chain<>, ltldiff::arm::serial_chain<double, 7>>);
static_assert(ltldiff::arm::panda_chain<float>::dof == 7);

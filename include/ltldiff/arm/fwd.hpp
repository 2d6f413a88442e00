// ltldiff/arm/fwd.hpp — declarations of the arm module's main types, and the one place their
// default template arguments are given (the defining headers include this file).
#pragma once

#include <cstdint>

namespace ltldiff::arm {

template <class Scalar = double>
struct frame;
template <class Scalar = double>
struct mdh_joint;
template <class Scalar, int N>
class serial_chain;
template <class Scalar, int N>
struct chain_frames;
enum class jacobian_point : std::uint8_t;
template <class Scalar = double>
struct ik_options;
template <class Scalar, int N>
struct ik_result;
template <class Scalar, int N>
class ik_solver;

}  // namespace ltldiff::arm

// ltldiff/arm/detail/checks.hpp — the arm module's input checks: sizes of joint vectors, with the
// throwing paths out of line so the kinematics' fast path stays small.
#pragma once

#include <string>
#include <string_view>

#include <Eigen/Core>

#include "ltldiff/error.hpp"

namespace ltldiff::arm::detail {

[[noreturn]] inline void throw_size(std::string_view where, std::string_view what, int expected,
                                    Eigen::Index rows, Eigen::Index cols) {
  if (cols == 1) throw dimension_error::create(where, what, expected, rows);
  throw dimension_error::create(where, what, dimension_error::shape(expected, 1),
                                dimension_error::shape(rows, cols));
}

// A joint vector of compile-time size is checked by the compiler; a dynamic one here.
template <int N, class Derived>
inline void check_size(std::string_view where, const Eigen::MatrixBase<Derived>& v,
                       std::string_view what = "joint vector") {
  static_assert(Derived::ColsAtCompileTime == 1 || Derived::ColsAtCompileTime == Eigen::Dynamic,
                "a joint vector is a column");
  static_assert(Derived::SizeAtCompileTime == Eigen::Dynamic || Derived::SizeAtCompileTime == N,
                "a joint vector has one entry per joint");
  if constexpr (Derived::SizeAtCompileTime == Eigen::Dynamic)
    if (v.size() != N || v.cols() != 1) throw_size(where, what, N, v.rows(), v.cols());
}

}  // namespace ltldiff::arm::detail

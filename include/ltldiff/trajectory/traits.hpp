// ltldiff/trajectory/traits.hpp — trajectory_traits: how generic code (the diffusion sampler,
// predicates, the arm world) sees a trajectory type (a horizon × dim array of scalars in one
// contiguous block), the joint trajectory of N agents, and where each number sits in it.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace ltldiff::trajectory {

// Agent count chosen at run time.
inline constexpr std::size_t dynamic = std::numeric_limits<std::size_t>::max();

// Specialise for your own type: scalar, horizon, dim, size = horizon · dim, index(step, coord)
// into the contiguous data, and view() as an Eigen column vector map of `size` scalars.
template <class T>
struct trajectory_traits;

// Fixed-size Eigen matrices, one row per step: Eigen::Matrix<S, H, D> (either storage order).
template <class S, int H, int D, int Options>
requires(H > 0 && D > 0) struct trajectory_traits<Eigen::Matrix<S, H, D, Options, H, D>> {
  using type = Eigen::Matrix<S, H, D, Options, H, D>;
  using scalar = S;
  static constexpr std::size_t horizon = H;
  static constexpr std::size_t dim = D;
  static constexpr std::size_t size = std::size_t(H) * std::size_t(D);
  static constexpr bool row_major = (Options & Eigen::RowMajor) != 0;
  [[nodiscard]] static constexpr std::size_t index(std::size_t step, std::size_t coord) noexcept {
    return row_major ? step * dim + coord : coord * horizon + step;
  }
  [[nodiscard]] static Eigen::Map<Eigen::Matrix<S, int(size), 1>> view(type& t) noexcept {
    return Eigen::Map<Eigen::Matrix<S, int(size), 1>>(t.data());
  }
  [[nodiscard]] static Eigen::Map<const Eigen::Matrix<S, int(size), 1>> view(
      const type& t) noexcept {
    return Eigen::Map<const Eigen::Matrix<S, int(size), 1>>(t.data());
  }
};

template <class T>
concept trajectory_like = requires(T& t, const T& c) {
  typename trajectory_traits<T>::scalar;
  { trajectory_traits<T>::horizon } -> std::convertible_to<std::size_t>;
  { trajectory_traits<T>::dim } -> std::convertible_to<std::size_t>;
  { trajectory_traits<T>::size } -> std::convertible_to<std::size_t>;
  { trajectory_traits<T>::index(std::size_t{}, std::size_t{}) } -> std::convertible_to<std::size_t>;
  trajectory_traits<T>::view(t);
  trajectory_traits<T>::view(c);
};

// N agents' trajectories: std::array for a fixed count, std::vector for `dynamic`.
template <trajectory_like Traj, std::size_t N>
using joint_trajectory =
    std::conditional_t<N == dynamic, std::vector<Traj>, std::array<Traj, N == dynamic ? 1 : N>>;

// Where agent n's coordinate d at step h sits in a joint vector (agents stacked in order).
struct joint_layout {
  std::size_t agents = 1, horizon = 1, dim = 1;
  bool row_major = false;  // of each agent's block
  [[nodiscard]] std::size_t agent_size() const noexcept { return horizon * dim; }
  [[nodiscard]] std::size_t size() const noexcept { return agents * agent_size(); }
  [[nodiscard]] std::size_t index(std::size_t agent, std::size_t step,
                                  std::size_t coord) const noexcept {
    return agent * agent_size() + (row_major ? step * dim + coord : coord * horizon + step);
  }
  template <trajectory_like Traj>
  [[nodiscard]] static joint_layout of(std::size_t agents) {
    using tr = trajectory_traits<Traj>;
    joint_layout l{agents, tr::horizon, tr::dim, tr::index(0, 1) == 1 && tr::dim > 1};
    return l;
  }
};

}  // namespace ltldiff::trajectory

// ltldiff/trajectory/predicates.hpp — differentiable predicates: each maps a joint trajectory at
// one step to a real value (> 0: the proposition holds) and can add its gradient. Signed
// distances to balls and boxes over any coordinates of any agent are provided.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/trajectory/traits.hpp"

namespace ltldiff::trajectory {

template <class Scalar>
struct predicate {
  std::string name;
  // Value at `step` of `joint`; when grad is non-null, adds seed · ∂value/∂joint to it.
  std::function<Scalar(std::span<const Scalar> joint, std::size_t step, Scalar seed, Scalar* grad)>
      value;
};

namespace detail {

inline void check_region(const joint_layout& l, std::size_t agent, std::size_t first, std::size_t k,
                         const std::string& name) {
  if (agent >= l.agents)
    throw error::create("predicate '" + name + "': agent " + std::to_string(agent) + " of " +
                        std::to_string(l.agents));
  if (k == 0)
    throw dimension_error::create("predicate '" + name + "': no coordinates (an empty region)", 1,
                                  0);
  const std::size_t room = first > l.dim ? 0 : l.dim - first;  // never first + k: it may wrap
  if (k > room)
    throw dimension_error::create("predicate '" + name + "': " + std::to_string(k) +
                                      " coordinates from " + std::to_string(first) +
                                      " past the state's " + std::to_string(l.dim),
                                  k, room);
}

// The joint trajectory a predicate is given must have the layout it was made for.
inline void check_joint(const joint_layout& l, std::size_t size, std::size_t step,
                        const std::string& name) {
  if (size != l.size() || step >= l.horizon) {
    if (size != l.size())
      throw dimension_error::create("predicate '" + name + "'", "joint trajectory entries",
                                    l.size(), size);
    throw dimension_error::create("predicate '" + name + "': step " + std::to_string(step) +
                                      " past the horizon of " + std::to_string(l.horizon),
                                  step + 1, l.horizon);
  }
}

}  // namespace detail

// radius − ‖p − center‖, p the agent's coordinates first … first + k − 1 (k = center.size()).
template <class Scalar>
[[nodiscard]] predicate<Scalar> ball(std::string name, joint_layout l, std::size_t agent,
                                     std::vector<Scalar> center, Scalar radius,
                                     std::size_t first = 0) {
  detail::check_region(l, agent, first, center.size(), name);
  return {name, [=](std::span<const Scalar> x, std::size_t h, Scalar seed, Scalar* grad) {
            detail::check_joint(l, x.size(), h, name);
            Scalar sq = 0;
            for (std::size_t i = 0; i < center.size(); ++i) {
              const Scalar d = x[l.index(agent, h, first + i)] - center[i];
              sq += d * d;
            }
            const Scalar r = std::sqrt(sq);
            if (grad != nullptr && r > 0)
              for (std::size_t i = 0; i < center.size(); ++i) {
                const std::size_t j = l.index(agent, h, first + i);
                grad[j] -= seed * (x[j] - center[i]) / r;
              }
            return radius - r;
          }};
}

// Signed distance to the box [lo, hi] (> 0 inside: the distance to the nearest face; < 0
// outside: minus the Euclidean distance to the box).
template <class Scalar>
[[nodiscard]] predicate<Scalar> box(std::string name, joint_layout l, std::size_t agent,
                                    std::vector<Scalar> lo, std::vector<Scalar> hi,
                                    std::size_t first = 0) {
  if (lo.size() != hi.size())
    throw dimension_error::create("predicate '" + name + "'", "upper bounds (one per lower bound)",
                                  lo.size(), hi.size());
  for (std::size_t i = 0; i < lo.size(); ++i)
    if (!(lo[i] < hi[i]))
      throw error::create("predicate '" + name + "': empty box in coordinate " + std::to_string(i));
  detail::check_region(l, agent, first, lo.size(), name);
  return {name, [=](std::span<const Scalar> x, std::size_t h, Scalar seed, Scalar* grad) {
            detail::check_joint(l, x.size(), h, name);
            Scalar outside = 0, inside = std::numeric_limits<Scalar>::infinity();
            std::size_t nearest = 0;
            Scalar nearest_sign = 0;
            for (std::size_t i = 0; i < lo.size(); ++i) {
              const Scalar p = x[l.index(agent, h, first + i)];
              const Scalar below = lo[i] - p, above = p - hi[i];
              const Scalar o = std::max({below, above, Scalar(0)});
              outside += o * o;
              // Distance to the nearer face in this coordinate (inside the slab).
              const Scalar face = std::min(p - lo[i], hi[i] - p);
              if (face < inside)
                inside = face, nearest = i, nearest_sign = p - lo[i] < hi[i] - p ? 1 : -1;
            }
            if (outside > 0) {
              const Scalar r = std::sqrt(outside);
              if (grad != nullptr)
                for (std::size_t i = 0; i < lo.size(); ++i) {
                  const std::size_t j = l.index(agent, h, first + i);
                  const Scalar p = x[j];
                  const Scalar d = p < lo[i] ? p - lo[i] : p > hi[i] ? p - hi[i] : Scalar(0);
                  grad[j] -= seed * d / r;
                }
              return -r;
            }
            if (grad != nullptr) grad[l.index(agent, h, first + nearest)] += seed * nearest_sign;
            return inside;
          }};
}

}  // namespace ltldiff::trajectory

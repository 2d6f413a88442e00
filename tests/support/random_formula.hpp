// tests/support/random_formula.hpp — seeded random formulas and traces for property tests.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/trace.hpp"

namespace ltldiff::support {

// A random formula of depth ≤ max_depth over `atoms`, using every operator.
template <class Store>
ltlf::formula random_formula(Store& store, std::mt19937_64& rng, int max_depth,
                             const std::vector<std::string>& atoms) {
  using ltlf::op;
  std::uniform_int_distribution<int> pick(0, 99);
  if (max_depth <= 1 || pick(rng) < 15) {
    if (pick(rng) < 8) return store.constant(pick(rng) < 50);
    return store.atom(atoms[std::uniform_int_distribution<std::size_t>(0, atoms.size() - 1)(rng)]);
  }
  static constexpr op ops[] = {op::not_,   op::next,  op::weak_next, op::eventually,
                               op::always, op::until, op::release,   op::weak_until,
                               op::and_,   op::or_,   op::implies,   op::equiv};
  const op k = ops[std::uniform_int_distribution<std::size_t>(0, std::size(ops) - 1)(rng)];
  const ltlf::formula a = random_formula(store, rng, max_depth - 1, atoms);
  if (ltlf::arity(k) == 1) return store.make(k, a);
  return store.make(k, a, random_formula(store, rng, max_depth - 1, atoms));
}

// A random trace; `density` is the probability that a proposition holds at a step.
inline ltlf::trace random_trace(std::mt19937_64& rng, const std::vector<std::string>& props,
                                std::size_t length, double density) {
  ltlf::trace tr(props, length);
  std::bernoulli_distribution bit(density);
  for (std::size_t p = 0; p < props.size(); ++p)
    for (std::size_t t = 0; t < length; ++t)
      if (bit(rng)) tr.set(p, t);
  return tr;
}

}  // namespace ltldiff::support

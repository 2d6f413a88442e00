// ltldiff/ltlf/embedding.hpp — the paper's AST embedding z_φ (Eq. 4–6), d = 128 by default.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <unordered_map>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/program.hpp"
#include "ltldiff/ltlf/rewrite.hpp"
#include "ltldiff/ltlf/trace.hpp"

namespace ltldiff::ltlf {

inline constexpr std::size_t paper_embedding_dim = 128;

namespace detail {

// The formula rewritten into the paper's operators, its nodes bottom-up, and each node's
// embedding length. & and | chains are one n-ary node: `inner` is the longest of the
// flattened operands (a same-operator child contributes its own operands). The chains are
// folded over the DAG (each node's sum and count of flattened operands, memoised), not listed
// with flatten(): a shared chain such as ((x & x) & (x & x)) & ... flattens to 2^k operands,
// and the fold stays linear in the number of unique subformulas.
struct embedding_plan {
  struct lengths {
    std::size_t dim = 0;    // length of h_v
    std::size_t inner = 0;  // longest (flattened) child
  };
  formula root;
  std::vector<formula> nodes;
  std::unordered_map<std::uint32_t, lengths> size;

  [[nodiscard]] static bool flattens(formula parent, formula child) noexcept {
    return (parent.is(op::and_) || parent.is(op::or_)) && child.kind() == parent.kind();
  }
};

template <class Atom>
[[nodiscard]] embedding_plan plan_embedding(basic_formula_store<Atom>& store, formula f,
                                            const std::vector<std::string>& propositions) {
  check_propositions(propositions);
  formula fallback;
  if (!propositions.empty()) fallback = store.atom(atom_traits<Atom>::from_string(propositions[0]));
  embedding_plan plan;
  plan.root = to_paper_operators(store, f, fallback);
  plan.nodes = subformulas(plan.root);
  for (formula x : plan.nodes) {
    auto& n = plan.size[x.id()];
    if (x.is(op::atom)) {
      n.dim = propositions.size();
      continue;
    }
    for (int i = 0; i < x.arity(); ++i) {
      const auto& c = plan.size.at(x[i].id());
      n.inner = std::max(n.inner, embedding_plan::flattens(x, x[i]) ? c.inner : c.dim);
    }
    n.dim = 8 + n.inner;
  }
  return plan;
}

}  // namespace detail

// The embedding of f over `propositions` (the task's list, in declared order), zero-padded to
// `dim` (Eq. 6). A leaf is the one-hot of its proposition (Eq. 4); an internal node is
// [one-hot of its operator in the order F G X U & | -> ! ‖ mean of its children's embeddings,
// each zero-padded at the end to the longest] (Eq. 5); & and | chains are one n-ary node.
// Operators outside those eight are first rewritten (to_paper_operators). Throws
// dimension_error if the formula needs more than `dim` entries (the message says how many),
// proposition_error for an atom not among `propositions`. Iterative: any depth is fine.
template <class Scalar = float, class Atom>
[[nodiscard]] std::vector<Scalar> embed(basic_formula_store<Atom>& store, formula f,
                                        const std::vector<std::string>& propositions,
                                        std::size_t dim = paper_embedding_dim) {
  const detail::embedding_plan plan = detail::plan_embedding(store, f, propositions);
  const std::size_t needed = plan.size.at(plan.root.id()).dim;
  if (needed > dim)
    throw dimension_error::create("embedding: the formula needs " + std::to_string(needed) +
                                      " dimensions, more than the " + std::to_string(dim) +
                                      " available",
                                  needed, dim);
  const auto column = detail::atom_columns(store, plan.root, propositions, "the task's");
  struct vectors {
    std::vector<Scalar> h;    // Eq. 4 / Eq. 5
    std::vector<Scalar> sum;  // & and |: sum of the flattened operands, zero-padded at the end
    double count = 0;         // & and |: number of flattened operands (2^k for shared chains)
  };
  std::unordered_map<std::uint32_t, vectors> out;
  for (formula x : plan.nodes) {
    const auto& len = plan.size.at(x.id());
    auto& n = out[x.id()];
    n.h.assign(len.dim, Scalar(0));
    if (x.is(op::atom)) {
      n.h[column.at(x.atom_index())] = Scalar(1);  // Eq. 4
      continue;
    }
    n.h[static_cast<std::size_t>(paper_operator_index(x.kind()))] = Scalar(1);
    n.sum.assign(len.inner, Scalar(0));
    for (int i = 0; i < x.arity(); ++i) {
      const vectors& c = out.at(x[i].id());
      const bool flat = detail::embedding_plan::flattens(x, x[i]);
      const std::vector<Scalar>& v = flat ? c.sum : c.h;
      for (std::size_t k = 0; k < v.size(); ++k) n.sum[k] += v[k];
      n.count += flat ? c.count : 1;
    }
    for (std::size_t k = 0; k < len.inner; ++k)
      n.h[8 + k] = n.sum[k] / static_cast<Scalar>(n.count);
  }
  std::vector<Scalar> z = std::move(out.at(plan.root.id()).h);
  z.resize(dim, Scalar(0));
  return z;
}

// Entries the embedding of f needs before padding: 8 per operator level on the longest path,
// plus the number of propositions.
template <class Atom>
[[nodiscard]] std::size_t embedding_size(basic_formula_store<Atom>& store, formula f,
                                         const std::vector<std::string>& propositions) {
  const detail::embedding_plan plan = detail::plan_embedding(store, f, propositions);
  return plan.size.at(plan.root.id()).dim;
}

}  // namespace ltldiff::ltlf

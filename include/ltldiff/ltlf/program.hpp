// ltldiff/ltlf/program.hpp — a formula compiled for evaluation: its unique subformulas in
// bottom-up order, with atoms named so they can be bound to any trace's columns.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/trace.hpp"

namespace ltldiff::ltlf {

// One unique subformula. Operands are indices of earlier instructions; for an atom, `a` is
// its index in program::atoms().
struct instruction {
  op kind;
  std::uint32_t a = 0;
  std::uint32_t b = 0;
};

// The column of each name in `propositions` (first match): the one binding of formula atoms to
// named columns, used by program::bind, the DFA's letters, the naive evaluator and the
// embedding. Throws proposition_error for the first name missing from `propositions`, saying
// `whose` list it is missing from.
[[nodiscard]] inline std::vector<std::size_t> bind_columns(
    std::span<const std::string> names, std::span<const std::string> propositions,
    std::string_view whose = "the trace's") {
  std::vector<std::size_t> columns;
  columns.reserve(names.size());
  for (const std::string& a : names) {
    std::size_t c = 0;
    while (c < propositions.size() && propositions[c] != a) ++c;
    if (c == propositions.size()) throw detail::missing_proposition(a, propositions, whose);
    columns.push_back(c);
  }
  return columns;
}

// Invariant: every operand index is smaller than the instruction's own index, and the last
// instruction is the root. Independent of the store once built.
class program {
 public:
  template <class Atom>
  program(const basic_formula_store<Atom>& store, formula f) {
    const std::vector<formula> nodes = subformulas(f);
    std::unordered_map<std::uint32_t, std::uint32_t> index;  // node id → instruction
    std::unordered_map<std::uint32_t, std::uint32_t> atom_slot;
    code_.reserve(nodes.size());
    for (formula g : nodes) {
      instruction ins{g.kind()};
      if (g.is(op::atom)) {
        auto [it, fresh] =
            atom_slot.try_emplace(g.atom_index(), static_cast<std::uint32_t>(atoms_.size()));
        if (fresh) atoms_.push_back(store.atom_name(g));
        ins.a = it->second;
      } else {
        if (g.arity() >= 1) ins.a = index.at(g[0].id());
        if (g.arity() == 2) ins.b = index.at(g[1].id());
      }
      index.emplace(g.id(), static_cast<std::uint32_t>(code_.size()));
      code_.push_back(ins);
    }
  }

  [[nodiscard]] std::span<const instruction> code() const noexcept { return code_; }
  // Number of unique subformulas (the "nodes" in node-steps).
  [[nodiscard]] std::size_t size() const noexcept { return code_.size(); }
  // Names of the propositions the formula mentions, in the order of first use bottom-up.
  [[nodiscard]] const std::vector<std::string>& atoms() const noexcept { return atoms_; }

  // Column of each atom in `propositions`, indexed like atoms() (bind_columns).
  [[nodiscard]] std::vector<std::size_t> bind(const std::vector<std::string>& propositions,
                                              std::string_view whose = "the trace's") const {
    return bind_columns(atoms_, propositions, whose);
  }

 private:
  std::vector<instruction> code_;
  std::vector<std::string> atoms_;
};

namespace detail {

// The column of each atom of f, keyed by its index in the store: bind_columns over f's atoms in
// ascending id (the order of program::atoms()), for code that walks the formula itself.
template <class Atom>
[[nodiscard]] std::unordered_map<std::uint32_t, std::size_t> atom_columns(
    const basic_formula_store<Atom>& store, formula f, std::span<const std::string> propositions,
    std::string_view whose = "the trace's") {
  std::vector<std::uint32_t> atoms;
  std::vector<std::string> names;
  for (formula g : subformulas(f))
    if (g.is(op::atom)) atoms.push_back(g.atom_index()), names.push_back(store.atom_name(g));
  const std::vector<std::size_t> columns = bind_columns(names, propositions, whose);
  std::unordered_map<std::uint32_t, std::size_t> out;
  for (std::size_t i = 0; i < atoms.size(); ++i) out.emplace(atoms[i], columns[i]);
  return out;
}

// program::bind() for the last proposition list seen, so evaluating many traces (or signals)
// over the same propositions costs one comparison of the lists, no name lookups. Keeps its
// state unchanged when binding throws.
class binding_cache {
 public:
  [[nodiscard]] const std::vector<std::size_t>& columns(
      const program& p, const std::vector<std::string>& propositions) {
    if (!bound_ || propositions != propositions_) {
      std::vector<std::size_t> columns = p.bind(propositions);
      std::vector<std::string> names = propositions;
      columns_.swap(columns);  // nothing below throws
      propositions_.swap(names);
      bound_ = true;
    }
    return columns_;
  }

 private:
  bool bound_ = false;
  std::vector<std::string> propositions_;
  std::vector<std::size_t> columns_;
};

}  // namespace detail

}  // namespace ltldiff::ltlf

// ltldiff/ltlf/program.hpp — a formula compiled for evaluation: its unique subformulas in
// bottom-up order, with atoms named so they can be bound to any trace's columns.
#pragma once

#include <cstdint>
#include <span>
#include <string>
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
        auto [it, fresh] = atom_slot.try_emplace(g.atom_index(),
                                                 static_cast<std::uint32_t>(atoms_.size()));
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

  // Column of each atom in `propositions`; throws proposition_error naming a missing one.
  [[nodiscard]] std::vector<std::size_t> bind(
      const std::vector<std::string>& propositions) const {
    std::vector<std::size_t> columns;
    columns.reserve(atoms_.size());
    for (const std::string& a : atoms_) {
      std::size_t c = 0;
      while (c < propositions.size() && propositions[c] != a) ++c;
      if (c == propositions.size()) throw detail::missing_proposition(a, propositions);
      columns.push_back(c);
    }
    return columns;
  }

 private:
  std::vector<instruction> code_;
  std::vector<std::string> atoms_;
};

}  // namespace ltldiff::ltlf

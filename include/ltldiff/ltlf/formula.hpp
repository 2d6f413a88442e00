// ltldiff/ltlf/formula.hpp — hash-consed LTLf formulas: the `formula` handle and its store.
#pragma once

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/fwd.hpp"
#include "ltldiff/ltlf/op.hpp"

namespace ltldiff::ltlf {

namespace detail {

// Private storage of one unique subformula. Invariant: children were created before their
// parent, so `id` orders every DAG topologically (children have smaller ids).
struct node {
  op kind;
  std::uint32_t id;
  std::uint32_t atom;   // index into the store's atom table; only for op::atom
  std::uint32_t depth;  // 1 for atoms and constants
  const node* child[2];
};

struct access;

}  // namespace detail

// A value handle to an immutable formula node. Two formulas from one store are equal exactly
// when they are the same subformula (hash-consing), so == is a pointer comparison.
// A default-constructed formula is null; querying it is a precondition violation.
class formula {
 public:
  formula() noexcept = default;

  [[nodiscard]] op kind() const noexcept { return n_->kind; }
  [[nodiscard]] bool is(op o) const noexcept { return n_->kind == o; }
  [[nodiscard]] int arity() const noexcept { return ltlf::arity(n_->kind); }
  // The i-th operand, 0 ≤ i < arity().
  [[nodiscard]] formula operator[](int i) const noexcept {
    assert(i >= 0 && i < arity());
    return formula(n_->child[i]);
  }
  // Index of the proposition in the store's atom table; only for atoms.
  [[nodiscard]] std::uint32_t atom_index() const noexcept {
    assert(is(op::atom));
    return n_->atom;
  }
  // Dense id inside the store: children always have smaller ids than their parents.
  [[nodiscard]] std::uint32_t id() const noexcept { return n_->id; }
  // Longest root-to-leaf path, counting nodes (an atom has depth 1).
  [[nodiscard]] std::uint32_t depth() const noexcept { return n_->depth; }

  [[nodiscard]] explicit operator bool() const noexcept { return n_ != nullptr; }
  friend bool operator==(formula, formula) noexcept = default;

 private:
  explicit formula(const detail::node* n) noexcept : n_(n) {}
  friend struct detail::access;
  const detail::node* n_ = nullptr;
};

// How a store turns its atom type into names (for printing and for matching trace columns)
// and names into atoms (for parsing). Specialise it for your own atom type.
template <class Atom>
struct atom_traits;

template <>
struct atom_traits<std::string> {
  [[nodiscard]] static const std::string& to_string(const std::string& a) noexcept { return a; }
  [[nodiscard]] static std::string from_string(std::string_view s) { return std::string(s); }
};

namespace detail {

struct access {
  [[nodiscard]] static const node* get(formula f) noexcept { return f.n_; }
  [[nodiscard]] static formula make(const node* n) noexcept { return formula(n); }
};

// The part of the store that does not depend on the atom type: unique nodes, hash-consed.
class node_store {
 public:
  node_store() = default;
  node_store(const node_store&) = delete;
  node_store& operator=(const node_store&) = delete;
  node_store(node_store&&) noexcept = default;  // nodes live in a deque: addresses survive
  node_store& operator=(node_store&&) noexcept = default;

  // Number of unique subformulas created so far.
  [[nodiscard]] std::size_t size() const noexcept { return nodes_.size(); }

 protected:
  [[nodiscard]] formula make_node(op kind, std::uint32_t atom, formula a, formula b) {
    const node* ca = access::get(a);
    const node* cb = access::get(b);
    const key k{kind, atom, ca, cb};
    if (auto it = index_.find(k); it != index_.end()) return access::make(it->second);
    if (nodes_.size() >= UINT32_MAX) throw error::create("ltlf formula store is full (2^32 nodes)");
    std::uint32_t depth = 1;
    if (ca) depth = ca->depth + 1;
    if (cb && cb->depth + 1 > depth) depth = cb->depth + 1;
    nodes_.push_back(node{kind, static_cast<std::uint32_t>(nodes_.size()), atom, depth, {ca, cb}});
    const node& n = nodes_.back();
    index_.emplace(k, &n);
    return access::make(&n);
  }

 private:
  struct key {
    op kind;
    std::uint32_t atom;
    const node* a;
    const node* b;
    friend bool operator==(const key&, const key&) noexcept = default;
  };
  struct key_hash {
    std::size_t operator()(const key& k) const noexcept {
      std::uint64_t h = (static_cast<std::uint64_t>(k.kind) << 32) ^ k.atom;
      h = (h ^ reinterpret_cast<std::uintptr_t>(k.a)) * 0x9E3779B97F4A7C15ull;
      h = (h ^ reinterpret_cast<std::uintptr_t>(k.b)) * 0xC2B2AE3D27D4EB4Full;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  std::deque<node> nodes_;
  std::unordered_map<key, const node*, key_hash> index_;
};

}  // namespace detail

// Owns every formula built from it. Equal subformulas are one node; formulas from different
// stores must not be mixed. Atoms are interned: each distinct Atom value gets a dense index.
// Movable (handles stay valid), not copyable.
template <class Atom>
class basic_formula_store : public detail::node_store {
 public:
  using atom_type = Atom;
  using traits = atom_traits<Atom>;

  [[nodiscard]] formula constant(bool value) {
    return make_node(value ? op::true_ : op::false_, 0, {}, {});
  }

  [[nodiscard]] formula atom(const Atom& a) {
    auto [it, inserted] = atom_index_.try_emplace(a, static_cast<std::uint32_t>(atoms_.size()));
    if (inserted) atoms_.push_back(a);
    return make_node(op::atom, it->second, {}, {});
  }

  // A unary or binary operator applied to operands from this store.
  [[nodiscard]] formula make(op kind, formula a, formula b = {}) {
    const int n = ltlf::arity(kind);
    if (n == 0) throw error::create("ltlf: make() builds operators; use atom() or constant()");
    if (!a || (n == 2) != static_cast<bool>(b))
      throw error::create("ltlf: operator '" + std::string(symbol(kind)) + "' takes " +
                          std::to_string(n) + " operand(s)");
    return make_node(kind, 0, a, b);
  }

  [[nodiscard]] const Atom& atom_of(formula f) const noexcept { return atoms_[f.atom_index()]; }
  [[nodiscard]] std::string atom_name(formula f) const {
    return std::string(traits::to_string(atom_of(f)));
  }
  [[nodiscard]] const std::vector<Atom>& atoms() const noexcept { return atoms_; }
  [[nodiscard]] std::optional<std::uint32_t> find_atom(const Atom& a) const {
    auto it = atom_index_.find(a);
    if (it == atom_index_.end()) return std::nullopt;
    return it->second;
  }

 private:
  std::vector<Atom> atoms_;
  std::unordered_map<Atom, std::uint32_t> atom_index_;
};

// The distinct subformulas of f, children before parents (ascending id), f itself last.
// Iterative: formulas of any depth are fine.
[[nodiscard]] inline std::vector<formula> subformulas(formula f) {
  std::vector<formula> out, stack{f};
  std::unordered_set<std::uint32_t> seen;
  while (!stack.empty()) {
    formula g = stack.back();
    stack.pop_back();
    if (!seen.insert(g.id()).second) continue;
    out.push_back(g);
    for (int i = 0; i < g.arity(); ++i) stack.push_back(g[i]);
  }
  std::sort(out.begin(), out.end(), [](formula a, formula b) { return a.id() < b.id(); });
  return out;
}

}  // namespace ltldiff::ltlf

template <>
struct std::hash<ltldiff::ltlf::formula> {
  std::size_t operator()(ltldiff::ltlf::formula f) const noexcept { return f ? f.id() : 0; }
};

// ltldiff/ltlf/detail/progression.hpp — formula progression for LTLf: negation normal form,
// ACI-normalised Boolean connectives, one-step progression over a concrete letter (for the
// monitor) and over all letters at once with BDD guards (for the DFA).
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/detail/bdd.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/transform.hpp"

namespace ltldiff::ltlf::detail {

// The recursive steps below recurse over the formula; deeper formulas are refused.
inline constexpr std::uint32_t automaton_max_depth = 1000;

inline void check_automaton_depth(formula f) {
  if (f.depth() > automaton_max_depth)
    throw error::create("ltlf: formula depth " + std::to_string(f.depth()) +
                        " exceeds the automaton construction's limit of " +
                        std::to_string(automaton_max_depth));
}

// The BDD variable of each of the store's atoms: its position in `atoms`, or -1.
template <class Atom>
[[nodiscard]] std::vector<int> alphabet_vars(const basic_formula_store<Atom>& store,
                                             const std::vector<std::string>& atoms) {
  std::vector<int> vars(store.atoms().size(), -1);
  for (std::size_t i = 0; i < atoms.size(); ++i)
    if (auto a = store.find_atom(atom_traits<Atom>::from_string(atoms[i])))
      vars[*a] = static_cast<int>(i);
  return vars;
}

template <class Atom>
class progression {
 public:
  // `vars[i]` is the BDD variable of the store's atom i (or -1 if absent from the alphabet).
  progression(basic_formula_store<Atom>& store, std::vector<int> vars)
      : s_(store), vars_(std::move(vars)), tt_(store.constant(true)), ff_(store.constant(false)) {}

  // Negation normal form: ! only on atoms, no ->, <->.
  formula nnf(formula f, bool neg = false) {
    check_automaton_depth(f);
    const std::uint64_t key = std::uint64_t{f.id()} << 1 | neg;
    if (auto it = nnf_memo_.find(key); it != nnf_memo_.end()) return it->second;
    formula r;
    const auto n = [&](int i, bool ng) { return nnf(f[i], ng); };
    switch (f.kind()) {
      case op::true_:
        r = neg ? ff_ : tt_;
        break;
      case op::false_:
        r = neg ? tt_ : ff_;
        break;
      case op::atom:
        r = neg ? s_.make(op::not_, f) : f;
        break;
      case op::not_:
        r = n(0, !neg);
        break;
      case op::and_:
        r = neg ? disj({n(0, true), n(1, true)}) : conj({n(0, false), n(1, false)});
        break;
      case op::or_:
        r = neg ? conj({n(0, true), n(1, true)}) : disj({n(0, false), n(1, false)});
        break;
      case op::implies:
        r = neg ? conj({n(0, false), n(1, true)}) : disj({n(0, true), n(1, false)});
        break;
      case op::equiv:
        r = neg ? disj({conj({n(0, false), n(1, true)}), conj({n(0, true), n(1, false)})})
                : disj({conj({n(0, false), n(1, false)}), conj({n(0, true), n(1, true)})});
        break;
      case op::next:
        r = s_.make(neg ? op::weak_next : op::next, n(0, neg));
        break;
      case op::weak_next:
        r = s_.make(neg ? op::next : op::weak_next, n(0, neg));
        break;
      case op::eventually:
        r = s_.make(neg ? op::always : op::eventually, n(0, neg));
        break;
      case op::always:
        r = s_.make(neg ? op::eventually : op::always, n(0, neg));
        break;
      case op::until:
        r = s_.make(neg ? op::release : op::until, n(0, neg), n(1, neg));
        break;
      case op::release:
        r = s_.make(neg ? op::until : op::release, n(0, neg), n(1, neg));
        break;
      case op::weak_until:  // !(a W b) = !b U (!a & !b)
        r = neg ? s_.make(op::until, n(1, true), conj({n(0, true), n(1, true)}))
                : s_.make(op::weak_until, n(0, false), n(1, false));
        break;
    }
    nnf_memo_.emplace(key, r);
    return r;
  }

  // ACI-normalised conjunction / disjunction: flattened, constants absorbed, operands sorted
  // by id without repeats, p with !p collapsed. Keeps the set of progressed formulas finite.
  formula conj(const std::vector<formula>& xs) { return aci_junction(op::and_, xs); }
  formula disj(const std::vector<formula>& xs) { return aci_junction(op::or_, xs); }

  // A canonical form for a Boolean combination of temporal obligations: the disjunction of
  // its DNF cubes (each a set of non-Boolean leaves), contradictory cubes dropped and cubes
  // absorbed by their subsets. Progressed states are kept in this form, which bounds them by
  // the antichains of subsets of the formula's closure — ACI alone lets x | (y & (x | ...))
  // grow without end.
  formula canonical(formula f) {
    if (auto it = canonical_memo_.find(f.id()); it != canonical_memo_.end()) return it->second;
    const formula r = from_cubes(canonical_cubes(f));
    canonical_memo_.emplace(f.id(), r);
    return r;
  }

  // The form of the DFA construction's states: canonical(), then every leaf of a cube implied
  // by another leaf of it dropped, and every cube that implies another cube (implies() below).
  // Equivalent, and merges obligations that canonical() keeps apart: in the chain
  // p1 U (p2 U (... U pn)) every suffix implies the longer ones, so the n chains' 2^n
  // disjunctions reduce to n formulas. (canonical() itself stays as the monitor and the
  // reference construction use it.)
  formula reduced(formula f) {
    if (auto it = reduced_memo_.find(f.id()); it != reduced_memo_.end()) return it->second;
    std::vector<std::vector<formula>> cubes = canonical_cubes(f);
    for (auto& c : cubes) drop_implied(c, [&](formula x, formula y) { return implies(y, x); });
    drop_implied(cubes, [&](const std::vector<formula>& x, const std::vector<formula>& y) {
      return std::all_of(y.begin(), y.end(), [&](formula b) {
        return std::any_of(x.begin(), x.end(), [&](formula a) { return implies(a, b); });
      });
    });
    const formula r = from_cubes(cubes);
    reduced_memo_.emplace(f.id(), r);
    return r;
  }

  // Does f imply g on every finite trace, at every position, by syntactic rules? (f, g in
  // NNF; false means "not shown".) Rules after Somenzi and Bloem's for LTL, keeping those that
  // hold on finite traces: G a implies a, a R b implies b, a U b and a W b imply a | b, the
  // temporal operators are monotone, b implies F b, a U b, a W b, and a & b implies a R b.
  bool implies(formula f, formula g) {
    if (f == g || g == tt_ || f == ff_) return true;
    if (f == tt_ || g == ff_) return false;
    const std::uint64_t key = std::uint64_t{f.id()} << 32 | g.id();
    if (auto it = implies_memo_.find(key); it != implies_memo_.end()) return it->second;
    const bool r = implies_by_rules(f, g);
    implies_memo_.emplace(key, r);
    return r;
  }

  // One step on a concrete letter (bit vars_[atom] of `letter`): what the rest of the trace
  // must satisfy, and whether the trace may end here. f in NNF.
  formula prog(formula f, std::uint64_t letter) {
    switch (f.kind()) {
      case op::true_:
      case op::false_:
        return f;
      case op::atom:
        return holds_atom(f, letter) ? tt_ : ff_;
      case op::not_:
        return holds_atom(f[0], letter) ? ff_ : tt_;
      case op::and_:
        return conj({prog(f[0], letter), prog(f[1], letter)});
      case op::or_:
        return disj({prog(f[0], letter), prog(f[1], letter)});
      case op::next:
      case op::weak_next:
        return f[0];
      case op::eventually:
        return disj({prog(f[0], letter), f});
      case op::always:
        return conj({prog(f[0], letter), f});
      case op::until:
      case op::weak_until:
        return disj({prog(f[1], letter), conj({prog(f[0], letter), f})});
      case op::release:
        return conj({prog(f[1], letter), disj({prog(f[0], letter), f})});
      case op::implies:
      case op::equiv:
        break;
    }
    throw error::create("ltlf: progression needs negation normal form");
  }
  bool last(formula f, std::uint64_t letter) {
    switch (f.kind()) {
      case op::true_:
        return true;
      case op::false_:
        return false;
      case op::atom:
        return holds_atom(f, letter);
      case op::not_:
        return !holds_atom(f[0], letter);
      case op::and_:
        return last(f[0], letter) && last(f[1], letter);
      case op::or_:
        return last(f[0], letter) || last(f[1], letter);
      case op::next:
        return false;
      case op::weak_next:
        return true;
      case op::eventually:
      case op::always:
        return last(f[0], letter);
      case op::until:
      case op::release:
        return last(f[1], letter);
      case op::weak_until:
        return last(f[1], letter) || last(f[0], letter);
      case op::implies:
      case op::equiv:
        break;
    }
    throw error::create("ltlf: progression needs negation normal form");
  }

  // All letters at once: a partition of the alphabet into guards, each with the formula the
  // rest must satisfy and whether the trace may end here.
  struct branch {
    bdd_manager::id guard;
    formula next;
    bool last;
  };
  const std::vector<branch>& branches(formula f, bdd_manager& bdd) {
    if (auto it = branch_memo_.find(f.id()); it != branch_memo_.end()) return it->second;
    std::vector<branch> r;
    const auto self = [&](bool end) { return std::vector<branch>{{bdd_manager::one, f, end}}; };
    switch (f.kind()) {
      case op::true_:
        r = {{bdd_manager::one, tt_, true}};
        break;
      case op::false_:
        r = {{bdd_manager::one, ff_, false}};
        break;
      case op::atom: {
        const std::uint32_t v = var_of(f);
        r = {{bdd.var(v), tt_, true}, {bdd.nvar(v), ff_, false}};
        break;
      }
      case op::not_: {
        const std::uint32_t v = var_of(f[0]);
        r = {{bdd.nvar(v), tt_, true}, {bdd.var(v), ff_, false}};
        break;
      }
      case op::and_:
        r = combine(branches(f[0], bdd), branches(f[1], bdd), true, bdd);
        break;
      case op::or_:
        r = combine(branches(f[0], bdd), branches(f[1], bdd), false, bdd);
        break;
      case op::next:
        r = {{bdd_manager::one, f[0], false}};
        break;
      case op::weak_next:
        r = {{bdd_manager::one, f[0], true}};
        break;
      case op::eventually:
        r = combine(branches(f[0], bdd), self(false), false, bdd);
        break;
      case op::always:
        r = combine(branches(f[0], bdd), self(true), true, bdd);
        break;
      case op::until:
      case op::weak_until: {
        const auto rest = combine(branches(f[0], bdd), self(f.is(op::weak_until)), true, bdd);
        r = combine(branches(f[1], bdd), rest, false, bdd);
        break;
      }
      case op::release: {
        const auto rest = combine(branches(f[0], bdd), self(true), false, bdd);
        r = combine(branches(f[1], bdd), rest, true, bdd);
        break;
      }
      case op::implies:
      case op::equiv:
        throw error::create("ltlf: progression needs negation normal form");
    }
    return branch_memo_.emplace(f.id(), std::move(r)).first->second;
  }

  [[nodiscard]] formula tt() const noexcept { return tt_; }
  [[nodiscard]] formula ff() const noexcept { return ff_; }

 private:
  // Cubes of f's DNF, each sorted by id without repeats; contradictory cubes dropped and cubes
  // absorbed by their subsets; shorter cubes first.
  std::vector<std::vector<formula>> canonical_cubes(formula f) {
    std::vector<std::vector<formula>> cubes = dnf(f);
    const auto by_id = [](formula a, formula b) { return a.id() < b.id(); };
    for (auto& c : cubes) {
      std::sort(c.begin(), c.end(), by_id);
      c.erase(std::unique(c.begin(), c.end()), c.end());
    }
    std::sort(cubes.begin(), cubes.end(), [&](const auto& x, const auto& y) {
      return x.size() != y.size()
                 ? x.size() < y.size()
                 : std::lexicographical_compare(x.begin(), x.end(), y.begin(), y.end(), by_id);
    });
    std::vector<std::vector<formula>> kept;
    for (const auto& c : cubes) {
      const bool contradictory = std::any_of(c.begin(), c.end(), [&](formula x) {
        return x.is(op::not_) && std::binary_search(c.begin(), c.end(), x[0], by_id);
      });
      if (contradictory) continue;
      const bool absorbed = std::any_of(kept.begin(), kept.end(), [&](const auto& k) {
        return std::includes(c.begin(), c.end(), k.begin(), k.end(), by_id);
      });
      if (!absorbed) kept.push_back(c);
    }
    return kept;
  }

  formula from_cubes(const std::vector<std::vector<formula>>& cubes) {
    std::vector<formula> terms;
    for (const auto& c : cubes) terms.push_back(conj(c));
    return disj(terms);
  }

  // Removes each x of xs for which another remaining y has weaker(x, y) ("x adds nothing next
  // to y"); of two equivalent items the later stays.
  template <class T, class Weaker>
  static void drop_implied(std::vector<T>& xs, Weaker weaker) {
    std::vector<char> gone(xs.size(), 0);
    for (std::size_t i = 0; i < xs.size(); ++i)
      for (std::size_t j = 0; j < xs.size() && !gone[i]; ++j)
        if (j != i && !gone[j] && weaker(xs[i], xs[j])) gone[i] = 1;
    std::size_t k = 0;
    for (std::size_t i = 0; i < xs.size(); ++i)
      if (!gone[i]) {
        if (k != i) xs[k] = std::move(xs[i]);  // not onto itself: that would empty a vector
        ++k;
      }
    xs.resize(k);
  }

  bool implies_by_rules(formula f, formula g) {
    if (f.is(op::or_)) return implies(f[0], g) && implies(f[1], g);
    if (g.is(op::and_)) return implies(f, g[0]) && implies(f, g[1]);
    if (f.is(op::and_) && (implies(f[0], g) || implies(f[1], g))) return true;
    if (g.is(op::or_) && (implies(f, g[0]) || implies(f, g[1]))) return true;
    switch (g.kind()) {
      case op::eventually:
        if (implies(f, g[0])) return true;
        if (f.is(op::eventually) && implies(f[0], g[0])) return true;
        if (f.is(op::until) && implies(f[1], g[0])) return true;
        if (f.is(op::next) && implies(f[0], g)) return true;  // a step later still counts
        break;
      case op::until:
        if (implies(f, g[1])) return true;
        if (f.is(op::until) && implies(f[0], g[0]) && implies(f[1], g[1])) return true;
        break;
      case op::weak_until:
        if (implies(f, g[1])) return true;
        if ((f.is(op::until) || f.is(op::weak_until)) && implies(f[0], g[0]) && implies(f[1], g[1]))
          return true;
        if (f.is(op::always) && implies(f[0], g[0])) return true;
        break;
      case op::always:
        if (f.is(op::always) && implies(f[0], g[0])) return true;
        break;
      case op::release:
        if (implies(f, g[0]) && implies(f, g[1])) return true;
        if (f.is(op::always) && implies(f[0], g[1])) return true;
        if (f.is(op::release) && implies(f[0], g[0]) && implies(f[1], g[1])) return true;
        break;
      case op::next:
        if (f.is(op::next) && implies(f[0], g[0])) return true;
        break;
      case op::weak_next:  // X a implies WX a, not the converse (the last step)
        if ((f.is(op::next) || f.is(op::weak_next)) && implies(f[0], g[0])) return true;
        break;
      default:
        break;
    }
    // What f says about the present position.
    switch (f.kind()) {
      case op::always:
        return implies(f[0], g);
      case op::release:
        return implies(f[1], g);
      case op::until:
      case op::weak_until:
        return implies(f[0], g) && implies(f[1], g);
      default:
        return false;
    }
  }

  [[nodiscard]] std::uint32_t var_of(formula atom) const {
    const int v = vars_.at(atom.atom_index());
    if (v < 0)
      throw error::create("ltlf: atom '" + s_.atom_name(atom) + "' is not in the alphabet");
    return static_cast<std::uint32_t>(v);
  }
  [[nodiscard]] bool holds_atom(formula atom, std::uint64_t letter) const {
    return (letter >> var_of(atom)) & 1u;
  }

  std::vector<branch> combine(const std::vector<branch>& x, const std::vector<branch>& y,
                              bool is_and, bdd_manager& bdd) {
    std::vector<branch> out;
    std::unordered_map<std::uint64_t, std::size_t> where;  // (next, last) → index in out
    for (const branch& a : x)
      for (const branch& b : y) {
        const bdd_manager::id g = bdd.conj(a.guard, b.guard);
        if (g == bdd_manager::zero) continue;
        const formula n = is_and ? conj({a.next, b.next}) : disj({a.next, b.next});
        const bool l = is_and ? a.last && b.last : a.last || b.last;
        auto [it, fresh] = where.try_emplace(std::uint64_t{n.id()} << 1 | l, out.size());
        if (fresh)
          out.push_back({g, n, l});
        else
          out[it->second].guard = bdd.disj(out[it->second].guard, g);
      }
    return out;
  }

  // Cubes of the disjunctive normal form; leaves are everything but &, |, true, false.
  std::vector<std::vector<formula>> dnf(formula f) {
    if (f == tt_) return {{}};
    if (f == ff_) return {};
    if (f.is(op::or_)) {
      auto a = dnf(f[0]), b = dnf(f[1]);
      a.insert(a.end(), b.begin(), b.end());
      return a;
    }
    if (f.is(op::and_)) {
      const auto a = dnf(f[0]), b = dnf(f[1]);
      std::vector<std::vector<formula>> out;
      for (const auto& x : a)
        for (const auto& y : b) {
          out.push_back(x);
          out.back().insert(out.back().end(), y.begin(), y.end());
        }
      return out;
    }
    return {{f}};
  }

  formula aci_junction(op kind, const std::vector<formula>& xs) {
    const formula unit = kind == op::and_ ? tt_ : ff_, zero = kind == op::and_ ? ff_ : tt_;
    const auto by_id = [](formula a, formula b) { return a.id() < b.id(); };
    std::vector<formula> flat;
    for (formula x : xs) flatten_into(kind, x, flat);
    if (std::find(flat.begin(), flat.end(), zero) != flat.end()) return zero;
    std::erase(flat, unit);
    std::sort(flat.begin(), flat.end(), by_id);
    flat.erase(std::unique(flat.begin(), flat.end()), flat.end());
    for (formula x : flat)
      if (x.is(op::not_) && std::binary_search(flat.begin(), flat.end(), x[0], by_id)) return zero;
    return ltlf::junction(s_, kind, std::span<const formula>(flat));
  }

  basic_formula_store<Atom>& s_;
  std::vector<int> vars_;
  formula tt_, ff_;
  std::unordered_map<std::uint64_t, formula> nnf_memo_;
  std::unordered_map<std::uint32_t, std::vector<branch>> branch_memo_;
  std::unordered_map<std::uint32_t, formula> canonical_memo_, reduced_memo_;
  std::unordered_map<std::uint64_t, bool> implies_memo_;
};

}  // namespace ltldiff::ltlf::detail

// ltldiff/ltlf/dfa.hpp — LTLf → minimal DFA with propositional guards over an alphabet, and
// what it decides: acceptance, emptiness, validity, shortest witnesses, equivalence. Method:
// docs/dfa.md.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/detail/bdd.hpp"
#include "ltldiff/ltlf/detail/budget.hpp"
#include "ltldiff/ltlf/detail/compose.hpp"
#include "ltldiff/ltlf/detail/dfa_transitions.hpp"
#include "ltldiff/ltlf/detail/progression.hpp"
#include "ltldiff/ltlf/detail/symbolic_dfa.hpp"
#include "ltldiff/ltlf/formula.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "ltldiff/ltlf/program.hpp"
#include "ltldiff/ltlf/trace.hpp"

namespace ltldiff::ltlf {

class alphabet;

namespace detail {
struct alphabet_access;
struct dfa_access;
}  // namespace detail

// What automata read: an ordered list of at most 64 atom names (bit i of a letter is
// atoms()[i]) and the store of the guards over them — the propositional functions DFA edges
// carry (reduced ordered BDDs). A handle: copies share one guard store, and only automata
// built over one alphabet (this handle or a copy) can be compared. Building an automaton adds
// guards to the shared store, so an alphabet and its automata belong to one thread at a time.
class alphabet {
 public:
  // Names one guard of this alphabet; equal functions are equal guards.
  using guard = std::uint32_t;

  // Throws ltldiff::error for more than 64 atoms, or for empty or duplicate names.
  explicit alphabet(std::vector<std::string> atoms) {
    if (atoms.size() > 64) throw error::create("ltlf: a DFA alphabet has at most 64 propositions");
    detail::check_propositions(atoms);
    shared_ = std::make_shared<shared>();
    shared_->atoms = std::move(atoms);
  }

  [[nodiscard]] const std::vector<std::string>& atoms() const noexcept { return shared_->atoms; }
  [[nodiscard]] std::size_t size() const noexcept { return shared_->atoms.size(); }
  // Does the letter satisfy the guard?
  [[nodiscard]] bool holds(guard g, std::uint64_t letter) const noexcept {
    return shared_->bdd.eval(g, letter);
  }
  // A letter satisfying g (g must not be false), with as few atoms true as its BDD path allows.
  [[nodiscard]] std::uint64_t example(guard g) const noexcept { return shared_->bdd.any_sat(g); }
  // Disjunction of cubes over the atom names, e.g. "a & !b | c"; "true", "false".
  [[nodiscard]] std::string to_string(guard g) const {
    return shared_->bdd.to_string(g, shared_->atoms);
  }
  // Guard-store nodes so far (grows with every automaton built over the alphabet).
  [[nodiscard]] std::size_t guard_nodes() const noexcept { return shared_->bdd.size(); }

  // The same alphabet: copies of one handle (equal atom lists alone are not enough).
  friend bool operator==(const alphabet& a, const alphabet& b) noexcept {
    return a.shared_ == b.shared_;
  }

 private:
  friend struct detail::alphabet_access;
  struct shared {
    std::vector<std::string> atoms;
    detail::bdd_manager bdd;
  };
  std::shared_ptr<shared> shared_;
};

namespace detail {
struct alphabet_access {
  // The guard store is shared by every copy of the handle, hence mutable through a const one.
  [[nodiscard]] static bdd_manager& bdd(const alphabet& a) noexcept { return a.shared_->bdd; }
};
}  // namespace detail

// A complete DFA over the letters of its alphabet. Invariants: state 0 is initial and not
// accepting (an empty trace has no verdict); the guards leaving a state partition the alphabet;
// the automaton is minimal and every state reachable; states are numbered breadth-first from
// state 0, each state's successors in the order of their first letters (letters read as words
// over atoms()[0], atoms()[1], ..., false before true), so the numbering depends on the
// language alone. It accepts exactly the non-empty finite traces that satisfy its formula.
// Built by to_dfa(). A state's guarded edges are written out the first time they are asked
// for (copies share them): next() and accepting() need none, and a 2^n-state automaton can
// have far more edges than the construction's diagrams.
class dfa {
 public:
  using guard = ltlf::alphabet::guard;
  // A guard and the state it leads to: { guard on; std::size_t target; }.
  using edge = detail::guarded_edge;

  [[nodiscard]] std::size_t size() const noexcept { return accepting_.size(); }
  [[nodiscard]] bool accepting(std::size_t s) const noexcept { return accepting_[s]; }
  // One edge per successor of s, by target.
  [[nodiscard]] const std::vector<edge>& edges(std::size_t s) const {
    return transitions_->edges(s, detail::alphabet_access::bdd(sigma_));
  }
  [[nodiscard]] const std::vector<std::string>& atoms() const noexcept { return sigma_.atoms(); }
  // Edges summed over the states (counted without writing them out).
  [[nodiscard]] std::size_t edge_count() const { return transitions_->edge_count(); }
  // The alphabet the automaton reads and its guards live in.
  [[nodiscard]] const ltlf::alphabet& alphabet() const noexcept { return sigma_; }
  [[nodiscard]] std::string guard_string(guard g) const { return sigma_.to_string(g); }

  [[nodiscard]] std::size_t next(std::size_t s, std::uint64_t letter) const noexcept {
    return transitions_->next(s, letter, detail::alphabet_access::bdd(sigma_));
  }

  // The letter of step t of a trace (columns matched by name; a missing atom is an error).
  [[nodiscard]] std::vector<std::uint64_t> letters(const trace& tr) const {
    const std::vector<std::size_t> columns = bind_columns(atoms(), tr.propositions());
    std::vector<std::uint64_t> out(tr.length(), 0);
    for (std::size_t i = 0; i < columns.size(); ++i)
      for (std::size_t t = 0; t < tr.length(); ++t)
        if (tr.get(columns[i], t)) out[t] |= std::uint64_t{1} << i;
    return out;
  }

  [[nodiscard]] bool accepts(const trace& tr) const {
    std::size_t s = 0;
    for (std::uint64_t l : letters(tr)) s = next(s, l);
    return accepting_[s];
  }

  // Shortest non-empty trace ending in an accepting (or, with `want` false, rejecting) state.
  [[nodiscard]] std::optional<trace> shortest(bool want = true) const {
    std::vector<std::size_t> parent(size(), SIZE_MAX);
    std::vector<std::uint64_t> via(size(), 0);
    std::deque<std::size_t> queue{0};
    std::vector<bool> seen(size(), false);
    seen[0] = true;
    // The initial state is reached by the empty trace only; look one step further from it.
    std::optional<std::size_t> found;
    std::size_t found_parent = 0;
    std::uint64_t found_letter = 0;
    while (!queue.empty() && !found) {
      const std::size_t s = queue.front();
      queue.pop_front();
      for (const edge& e : edges(s)) {
        if (accepting_[e.target] == want) {
          found = e.target, found_parent = s, found_letter = sigma_.example(e.on);
          break;
        }
        if (!seen[e.target]) {
          seen[e.target] = true;
          parent[e.target] = s, via[e.target] = sigma_.example(e.on);
          queue.push_back(e.target);
        }
      }
    }
    if (!found) return std::nullopt;
    std::vector<std::uint64_t> word{found_letter};
    for (std::size_t s = found_parent; s != 0; s = parent[s]) word.push_back(via[s]);
    std::reverse(word.begin(), word.end());
    return make_trace(word);
  }

  [[nodiscard]] bool empty() const { return !shortest(true); }
  [[nodiscard]] bool universal() const { return !shortest(false); }

  // Graphviz: accepting states double circles, edges labelled with their guards.
  [[nodiscard]] std::string to_dot() const {
    std::string s = "digraph dfa {\n  rankdir=LR;\n  init [shape=point];\n  init -> s0;\n";
    for (std::size_t i = 0; i < size(); ++i)
      s += "  s" + std::to_string(i) + " [shape=" + (accepting_[i] ? "doublecircle" : "circle") +
           ", label=\"" + std::to_string(i) + "\"];\n";
    for (std::size_t i = 0; i < size(); ++i)
      for (const edge& e : edges(i)) {
        std::string label = guard_string(e.on);
        std::string escaped;
        for (char c : label) escaped += c == '"' ? std::string("\\\"") : std::string(1, c);
        s += "  s" + std::to_string(i) + " -> s" + std::to_string(e.target) + " [label=\"" +
             escaped + "\"];\n";
      }
    return s + "}\n";
  }

  // One line per state: "0 (initial): p1 -> 1; !p1 -> 2", accepting states marked.
  [[nodiscard]] std::string summary() const {
    std::size_t acc = 0;
    for (bool a : accepting_) acc += a;
    std::string s = std::to_string(size()) + " states (" + std::to_string(acc) + " accepting), " +
                    std::to_string(edge_count()) + " edges over " + std::to_string(atoms().size()) +
                    " propositions\n";
    for (std::size_t i = 0; i < size(); ++i) {
      s += std::to_string(i) + (i == 0 ? " (initial)" : "") +
           (accepting_[i] ? " (accepting)" : "") + ":";
      const std::vector<edge>& es = edges(i);
      for (std::size_t k = 0; k < es.size(); ++k)
        s += (k ? "; " : " ") + guard_string(es[k].on) + " -> " + std::to_string(es[k].target);
      s += '\n';
    }
    return s;
  }

  [[nodiscard]] trace make_trace(const std::vector<std::uint64_t>& word) const {
    trace tr(atoms(), word.size());
    for (std::size_t t = 0; t < word.size(); ++t)
      for (std::size_t i = 0; i < atoms().size(); ++i)
        if ((word[t] >> i) & 1u) tr.set(i, t);
    return tr;
  }

 private:
  friend struct detail::dfa_access;
  dfa(ltlf::alphabet sigma, std::vector<bool> accepting, std::vector<std::vector<edge>> edges)
      : sigma_(std::move(sigma)),
        accepting_(std::move(accepting)),
        transitions_(std::make_shared<detail::dfa_transitions>(std::move(edges))) {}
  dfa(ltlf::alphabet sigma, detail::symbolic_dfa a)
      : sigma_(std::move(sigma)), accepting_(a.accepting.begin(), a.accepting.end()) {
    transitions_ = std::make_shared<detail::dfa_transitions>(std::move(a));
  }

  ltlf::alphabet sigma_;
  std::vector<bool> accepting_;
  // Shared by copies: edges written out for one serve all.
  std::shared_ptr<detail::dfa_transitions> transitions_;
};

namespace detail {

struct dfa_access {
  [[nodiscard]] static dfa make(alphabet sigma, std::vector<bool> accepting,
                                std::vector<std::vector<dfa::edge>> edges) {
    return dfa(std::move(sigma), std::move(accepting), std::move(edges));
  }
  [[nodiscard]] static dfa make(alphabet sigma, symbolic_dfa a) {
    return dfa(std::move(sigma), std::move(a));
  }
};

// Hopcroft's algorithm on the explicit alphabet of guard minterms, then guards rebuilt.
inline dfa minimise(alphabet sigma, const std::vector<bool>& accepting,
                    const std::vector<std::vector<dfa::edge>>& edges) {
  bdd_manager* const bdd = &alphabet_access::bdd(sigma);
  const std::size_t n = accepting.size();
  // The coarsest partition of the alphabet that refines every guard.
  std::vector<bdd_manager::id> minterms{bdd_manager::one};
  {
    std::vector<bdd_manager::id> distinct;
    for (const auto& es : edges)
      for (const auto& e : es) distinct.push_back(e.on);
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    for (bdd_manager::id g : distinct) {
      std::vector<bdd_manager::id> refined;
      for (bdd_manager::id c : minterms) {
        const bdd_manager::id in = bdd->conj(c, g), out = bdd->conj(c, bdd->negate(g));
        if (in != bdd_manager::zero) refined.push_back(in);
        if (out != bdd_manager::zero) refined.push_back(out);
      }
      minterms = std::move(refined);
    }
  }
  const std::size_t k = minterms.size();
  // Every guard is a union of minterms, so one letter of a minterm decides its edge.
  std::vector<std::uint64_t> letter(k);
  for (std::size_t m = 0; m < k; ++m) letter[m] = bdd->any_sat(minterms[m]);
  std::vector<std::size_t> delta(n * k);
  for (std::size_t s = 0; s < n; ++s)
    for (std::size_t m = 0; m < k; ++m)
      for (const auto& e : edges[s])
        if (bdd->eval(e.on, letter[m])) {
          delta[s * k + m] = e.target;
          break;
        }
  // inverse[m][t]: the states that go to t on minterm m.
  std::vector<std::vector<std::vector<std::size_t>>> inverse(
      k, std::vector<std::vector<std::size_t>>(n));
  for (std::size_t s = 0; s < n; ++s)
    for (std::size_t m = 0; m < k; ++m) inverse[m][delta[s * k + m]].push_back(s);

  std::vector<std::vector<std::size_t>> blocks;
  std::vector<std::size_t> block_of(n);
  for (bool want : {false, true}) {
    std::vector<std::size_t> b;
    for (std::size_t s = 0; s < n; ++s)
      if (accepting[s] == want) b.push_back(s);
    if (b.empty()) continue;
    for (std::size_t s : b) block_of[s] = blocks.size();
    blocks.push_back(std::move(b));
  }
  std::vector<std::vector<char>> waiting(blocks.size(), std::vector<char>(k, 1));
  std::deque<std::pair<std::size_t, std::size_t>> work;
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (std::size_t m = 0; m < k; ++m) work.emplace_back(b, m);
  std::vector<char> marked(n, 0);
  std::vector<std::size_t> touched_count;
  while (!work.empty()) {
    const auto [a, m] = work.front();
    work.pop_front();
    waiting[a][m] = 0;
    std::vector<std::size_t> x;
    for (std::size_t t : blocks[a])
      for (std::size_t s : inverse[m][t]) x.push_back(s);
    touched_count.assign(blocks.size(), 0);
    std::vector<std::size_t> touched;
    for (std::size_t s : x) {
      if (marked[s]) continue;
      marked[s] = 1;
      if (touched_count[block_of[s]]++ == 0) touched.push_back(block_of[s]);
    }
    for (std::size_t y : touched) {
      if (touched_count[y] == blocks[y].size()) continue;
      std::vector<std::size_t> in, out;
      for (std::size_t s : blocks[y]) (marked[s] ? in : out).push_back(s);
      const std::size_t z = blocks.size();
      blocks[y] = std::move(out);
      for (std::size_t s : in) block_of[s] = z;
      blocks.push_back(std::move(in));
      waiting.emplace_back(k, 0);
      for (std::size_t mm = 0; mm < k; ++mm) {
        if (waiting[y][mm] || blocks[z].size() <= blocks[y].size()) {
          waiting[z][mm] = 1;
          work.emplace_back(z, mm);
        } else {
          waiting[y][mm] = 1;
          work.emplace_back(y, mm);
        }
      }
    }
    for (std::size_t s : x) marked[s] = 0;
  }
  // Renumber blocks breadth-first from the initial state's block.
  std::vector<std::size_t> number(blocks.size(), SIZE_MAX);
  std::vector<std::size_t> order{block_of[0]};
  number[block_of[0]] = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::size_t rep = blocks[order[i]][0];
    for (std::size_t m = 0; m < k; ++m) {
      const std::size_t b = block_of[delta[rep * k + m]];
      if (number[b] == SIZE_MAX) number[b] = order.size(), order.push_back(b);
    }
  }
  std::vector<bool> acc(order.size());
  std::vector<std::vector<dfa::edge>> out(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::size_t rep = blocks[order[i]][0];
    acc[i] = accepting[rep];
    std::map<std::size_t, bdd_manager::id> by_target;
    for (std::size_t m = 0; m < k; ++m) {
      const std::size_t t = number[block_of[delta[rep * k + m]]];
      auto [it, fresh] = by_target.try_emplace(t, minterms[m]);
      if (!fresh) it->second = bdd->disj(it->second, minterms[m]);
    }
    for (const auto& [t, g] : by_target) out[i].push_back({g, t});
  }
  return dfa_access::make(std::move(sigma), std::move(acc), std::move(out));
}

}  // namespace detail

namespace detail {

inline void check_alphabet(const alphabet& sigma, const std::vector<std::string>& used) {
  const std::vector<std::string>& atoms = sigma.atoms();
  for (const std::string& u : used)
    if (std::find(atoms.begin(), atoms.end(), u) == atoms.end())
      throw missing_proposition(u, atoms, "the alphabet's");
}

// The first construction: progression of the whole formula, then Hopcroft over the guard
// minterms. Exponential in pending obligations and, through the minterms, in propositions; kept
// as the reference the tests and benchmarks compare with. `used` are f's atoms; depth checked.
template <class Atom>
[[nodiscard]] dfa build_dfa_progression(basic_formula_store<Atom>& store, formula f,
                                        const alphabet& sigma,
                                        const std::vector<std::string>& used) {
  check_alphabet(sigma, used);
  const std::vector<std::string>& atoms = sigma.atoms();
  bdd_manager* const bdd = &alphabet_access::bdd(sigma);
  progression<Atom> prog(store, alphabet_vars(store, atoms));
  // States: (what the rest must satisfy, may the trace end here).
  std::map<std::pair<std::uint32_t, bool>, std::size_t> index;
  std::vector<std::pair<formula, bool>> states{{prog.canonical(prog.nnf(f)), false}};
  index.emplace(std::make_pair(states[0].first.id(), false), 0);
  std::vector<std::vector<dfa::edge>> edges;
  for (std::size_t s = 0; s < states.size(); ++s) {
    const formula psi = states[s].first;
    std::vector<dfa::edge> out;
    for (const auto& br : prog.branches(psi, *bdd)) {
      const formula next = prog.canonical(br.next);
      auto [it, fresh] = index.try_emplace(std::make_pair(next.id(), br.last), states.size());
      if (fresh) states.emplace_back(next, br.last);
      out.push_back({br.guard, it->second});
    }
    edges.push_back(std::move(out));
  }
  std::vector<bool> accepting;
  for (const auto& st : states) accepting.push_back(st.second);
  return minimise(sigma, accepting, edges);
}

// to_dfa's construction (detail/compose.hpp); `used` are f's atoms, depth already checked.
template <class Atom>
[[nodiscard]] dfa build_dfa(basic_formula_store<Atom>& store, formula f, const alphabet& sigma,
                            const std::vector<std::string>& used, dfa_options options) {
  check_alphabet(sigma, used);
  options.max_states = std::min<std::size_t>(options.max_states, max_symbolic_states);
  const budget limits(options, [&store, f] { return to_string(store, f); });
  return dfa_access::make(sigma, build_dfa_compositional(store, f, sigma.atoms(), limits));
}

}  // namespace detail

// The minimal DFA of f over `sigma`, which must contain every atom of f. Build the automata you
// want to compare over one alphabet. Throws ltldiff::error for a formula deeper than 1000,
// proposition_error for an atom of f missing from sigma, budget_error when the construction
// would exceed a limit of `options`.
template <class Atom>
[[nodiscard]] dfa to_dfa(basic_formula_store<Atom>& store, formula f, const alphabet& sigma,
                         dfa_options options = {}) {
  detail::check_automaton_depth(f);
  return detail::build_dfa(store, f, sigma, program(store, f).atoms(), options);
}

// The minimal DFA of f over a fresh alphabet of `atoms` (empty: f's atoms, sorted), which must
// contain every atom of f, at most 64. Throws as the overload above, and ltldiff::error for
// too many atoms.
template <class Atom>
[[nodiscard]] dfa to_dfa(basic_formula_store<Atom>& store, formula f,
                         std::vector<std::string> atoms = {}, dfa_options options = {}) {
  detail::check_automaton_depth(f);
  const std::vector<std::string> used = program(store, f).atoms();
  if (atoms.empty()) {
    atoms = used;
    std::sort(atoms.begin(), atoms.end());
  }
  return detail::build_dfa(store, f, alphabet(std::move(atoms)), used, options);
}

struct equivalence {
  bool equivalent = true;
  std::optional<trace> witness;  // when different: a shortest trace exactly one accepts
  bool first_accepts = false;    // ... and whether it is the first formula
};

// Compares two automata over one alphabet (to_dfa with the same `alphabet`) by a
// breadth-first search of their product.
[[nodiscard]] inline equivalence compare(const dfa& a, const dfa& b) {
  if (a.alphabet() != b.alphabet())
    throw error::create("ltlf: compare() needs automata built over one alphabet and guard manager");
  detail::bdd_manager* const bdd = &detail::alphabet_access::bdd(a.alphabet());
  std::map<std::pair<std::size_t, std::size_t>,
           std::pair<std::pair<std::size_t, std::size_t>, std::uint64_t>>
      parent;
  std::deque<std::pair<std::size_t, std::size_t>> queue{{0, 0}};
  parent[{0, 0}] = {{SIZE_MAX, SIZE_MAX}, 0};
  while (!queue.empty()) {
    const auto here = queue.front();
    queue.pop_front();
    for (const auto& ea : a.edges(here.first))
      for (const auto& eb : b.edges(here.second)) {
        const auto both = bdd->conj(ea.on, eb.on);
        if (both == detail::bdd_manager::zero) continue;
        const std::pair<std::size_t, std::size_t> there{ea.target, eb.target};
        if (parent.count(there)) continue;
        parent[there] = {here, bdd->any_sat(both)};
        if (a.accepting(there.first) != b.accepting(there.second)) {
          std::vector<std::uint64_t> word;
          for (auto p = there; p.first != SIZE_MAX; p = parent[p].first)
            if (p != std::make_pair(std::size_t{0}, std::size_t{0}))
              word.push_back(parent[p].second);
          std::reverse(word.begin(), word.end());
          return {false, a.make_trace(word), a.accepting(there.first)};
        }
        queue.push_back(there);
      }
  }
  return {};
}

// Decides f ≡ g on non-empty finite traces: their minimal DFAs over the union of their atoms,
// compared.
template <class Atom>
[[nodiscard]] equivalence check_equivalence(basic_formula_store<Atom>& store, formula f,
                                            formula g) {
  std::vector<std::string> atoms = program(store, f).atoms();
  const std::vector<std::string> more = program(store, g).atoms();
  atoms.insert(atoms.end(), more.begin(), more.end());
  std::sort(atoms.begin(), atoms.end());
  atoms.erase(std::unique(atoms.begin(), atoms.end()), atoms.end());
  detail::check_automaton_depth(f);  // both before the alphabet's own check, as to_dfa orders them
  detail::check_automaton_depth(g);
  const alphabet sigma(std::move(atoms));
  return compare(to_dfa(store, f, sigma), to_dfa(store, g, sigma));
}

}  // namespace ltldiff::ltlf

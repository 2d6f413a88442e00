// tests/support/formula_families.hpp — parametrised LTLf formula families for the DFA
// construction's tests and benchmarks: robot-task patterns, the LTLf synthesis benchmarks'
// counters and Until chains, and Rozier and Vardi's scalable patterns. Each takes n ≥ 2.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace ltldiff::support {

namespace families_detail {
inline std::string name(const char* stem, int i) {
  std::string s(stem);  // not stem + to_string(i): GCC 12 warns (-Wrestrict) at -O3
  s += std::to_string(i);
  return s;
}
// f(1) sep f(2) sep ... f(n)
inline std::string joined(int n, const char* sep, const std::function<std::string(int)>& f) {
  std::string s;
  for (int i = 1; i <= n; ++i) s += (i > 1 ? sep : "") + f(i);
  return s;
}
}  // namespace families_detail

// Sequential tasks: F p1 & G(p1 -> F p2) & ... & G(p(n-1) -> F pn). Minimal DFA: n + 1 states.
inline std::string sequence_family(int n) {
  using namespace families_detail;
  std::string f = "F p1";
  for (int i = 1; i < n; ++i) f += " & G(" + name("p", i) + " -> F " + name("p", i + 1) + ")";
  return f;
}

// Ordered visits with avoidance: F(p1 & F(p2 & ... F pn)) & (!p2 U p1) & ... & (!pn U p(n-1))
// — visit p1 ... pn in this order, none before its predecessor. Minimal DFA: n + 2 states.
inline std::string ordered_visits_family(int n) {
  using namespace families_detail;
  // Appended piece by piece, not "(" + ...: GCC 12 at -O3 warns of a memcpy overlap inside
  // operator+(const char*, string&&) here (a false -Wrestrict, beside the DFA tests).
  std::string inner = name("p", n);
  for (int i = n - 1; i >= 1; --i) {
    std::string outer = "(";
    outer += name("p", i);
    outer += " & F ";
    outer += inner;
    outer += ")";
    inner = std::move(outer);
  }
  std::string f = "F";
  f += inner;
  for (int i = 1; i < n; ++i) f += " & (!" + name("p", i + 1) + " U " + name("p", i) + ")";
  return f;
}

// Response conjunctions: G(a1 -> F b1) & ... & G(an -> F bn). Minimal DFA: 2^n + 1 states
// (every set of pending requests, and the initial state).
inline std::string response_family(int n) {
  using namespace families_detail;
  return joined(n, " & ",
                [](int i) { return "G(" + name("a", i) + " -> F " + name("b", i) + ")"; });
}

// Bounded response: G(a -> (X b | X X b | ... | X^n b)), b within n steps of every a.
// Minimal DFA: n + 3 states.
inline std::string bounded_response_family(int n) {
  using namespace families_detail;
  return "G(a -> (" +
         joined(n, " | ",
                [](int i) {
                  std::string x = "b";
                  for (int k = 0; k < i; ++k) x = "X " + x;
                  return x;
                }) +
         "))";
}

// The n-bit binary counter of the LTLf synthesis benchmarks (Tabajara and Vardi's "counter"):
// bits c_i start at init_i, inc adds one through the carries, and if inc holds at least every
// other step the counter reaches zero. 3n + 1 propositions; minimal DFA 3 · 2^n states.
inline std::string counter_family(int n) {
  using namespace families_detail;
  std::vector<std::string> parts;
  for (int i = 0; i < n; ++i) parts.push_back("(" + name("c", i) + " <-> " + name("init", i) + ")");
  parts.push_back("G(carry0 <-> inc)");
  for (int i = 0; i < n; ++i) {
    const std::string c = name("c", i), carry = name("carry", i);
    parts.push_back("G((X " + c + " -> !(" + c + " <-> " + carry + ")) & (X !" + c + " -> (" + c +
                    " <-> " + carry + ")))");
  }
  for (int i = 1; i < n; ++i)
    parts.push_back("G(" + name("carry", i) + " <-> (" + name("c", i - 1) + " & " +
                    name("carry", i - 1) + "))");
  std::string zero;
  for (int i = 0; i < n; ++i) zero += (i ? " & !" : "!") + name("c", i);
  parts.push_back("(G(!inc -> X inc) -> F(" + zero + "))");
  std::string f;
  for (const std::string& p : parts) f += (f.empty() ? "" : " & ") + p;
  return f;
}

// Right-nested Until chain p1 U (p2 U (... U pn)) (Rozier and Vardi's U2). Minimal DFA: n + 1.
inline std::string until_chain_family(int n) {
  using namespace families_detail;
  std::string f = name("p", n);
  for (int i = n - 1; i >= 1; --i) f = name("p", i) + " U (" + f + ")";
  return f;
}

// Left-nested Until chain ((p1 U p2) U p3) ... U pn (their U). Minimal DFA: 2^(n-1) + 1.
inline std::string left_until_chain_family(int n) {
  using namespace families_detail;
  std::string f = "p1";
  for (int i = 2; i <= n; ++i) f = "(" + f + ") U " + name("p", i);
  return f;
}

// Rozier and Vardi's E: F p1 & ... & F pn. Minimal DFA: 2^n states.
inline std::string eventually_conjunction_family(int n) {
  using namespace families_detail;
  return joined(n, " & ", [](int i) { return "F " + name("p", i); });
}

// Their C1: G F p1 | ... | G F pn — on finite traces, some p_i at the last step. 2 states.
inline std::string last_step_disjunction_family(int n) {
  using namespace families_detail;
  return joined(n, " | ", [](int i) { return "G F " + name("p", i); });
}

// Their R: (G F p1 | F G p2) & ... & (G F p(n-1) | F G pn). 2 states.
inline std::string recurrence_family(int n) {
  using namespace families_detail;
  return joined(n - 1, " & ",
                [](int i) { return "(G F " + name("p", i) + " | F G " + name("p", i + 1) + ")"; });
}

// Their Q: (F p1 | G p2) & ... & (F p(n-1) | G pn). Minimal DFA exponential in n.
inline std::string persistence_family(int n) {
  using namespace families_detail;
  return joined(n - 1, " & ",
                [](int i) { return "(F " + name("p", i) + " | G " + name("p", i + 1) + ")"; });
}

// Random Declare specifications, as in the LTLf synthesis benchmarks' random conjunctions:
// n constraints drawn from fourteen Declare templates (existence, absence2, init, responded
// existence, coexistence, response, precedence, succession, alternate response, chain
// response and precedence, not coexistence, not succession, not chain succession) over the
// propositions q1 ... qn, drawn with a fixed generator seeded by n (splitmix64, so every
// platform draws the same formula).
inline std::string declare_family(int n) {
  using namespace families_detail;
  std::uint64_t state =
      0xD1B54A32D192ED03ull * static_cast<std::uint64_t>(n) ^ 0x5851F42D4C957F2Dull;
  const auto draw = [&](std::uint64_t bound) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return (z ^ (z >> 31)) % bound;
  };
  const auto prop = [&] { return name("q", static_cast<int>(draw(n)) + 1); };
  std::string f;
  for (int k = 0; k < n; ++k) {
    const std::string a = prop();
    std::string b = prop();
    while (b == a) b = prop();
    std::string c;
    switch (draw(14)) {
      case 0:
        c = "F " + a;
        break;
      case 1:
        c = "!F(" + a + " & X F " + a + ")";
        break;
      case 2:
        c = a;
        break;
      case 3:
        c = "(F " + a + " -> F " + b + ")";
        break;
      case 4:
        c = "((F " + a + " -> F " + b + ") & (F " + b + " -> F " + a + "))";
        break;
      case 5:
        c = "G(" + a + " -> F " + b + ")";
        break;
      case 6:
        c = "((!" + b + " U " + a + ") | G !" + b + ")";
        break;
      case 7:
        c = "(G(" + a + " -> F " + b + ") & ((!" + b + " U " + a + ") | G !" + b + "))";
        break;
      case 8:
        c = "G(" + a + " -> X(!" + a + " U " + b + "))";
        break;
      case 9:
        c = "G(" + a + " -> X " + b + ")";
        break;
      case 10:
        c = "G(X " + b + " -> " + a + ")";
        break;
      case 11:
        c = "!(F " + a + " & F " + b + ")";
        break;
      case 12:
        c = "G(" + a + " -> !F " + b + ")";
        break;
      default:
        c = "G(" + a + " -> !X " + b + ")";
        break;
    }
    f += (f.empty() ? "" : " & ") + c;
  }
  return f;
}

}  // namespace ltldiff::support

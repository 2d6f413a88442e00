#include "ltldiff/ltlf/monitor.hpp"

#include <random>

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/evaluate.hpp"
#include "ltldiff/ltlf/parse.hpp"
#include "ltldiff/ltlf/print.hpp"
#include "ltldiff/ltlf/read_trace.hpp"
#include "random_formula.hpp"

using namespace ltldiff::ltlf;

namespace {
const std::vector<std::string> monitor_props{"a", "b", "c"};

std::string verdicts(std::string_view f, std::string_view tr) {
  formula_store s;
  dfa_monitor m(to_dfa(s, parse(s, f), {"a", "b"}));
  std::string out;
  for (verdict v : m.run(parse_trace_string(tr, {"a", "b"})))
    out += std::string(to_string(v)) + " ";
  return out;
}

// Every continuation of `prefix` up to `extra` more steps: does any (all) satisfy f?
std::pair<bool, bool> continuations(evaluator& ev, const trace& prefix, std::size_t extra) {
  bool any = ev.holds(prefix), all = any;
  const std::size_t P = prefix.propositions().size();
  for (std::size_t k = 1; k <= extra; ++k)
    for (std::size_t code = 0; code < (std::size_t{1} << (P * k)); ++code) {
      trace t(prefix.propositions(), prefix.length() + k);
      for (std::size_t s = 0; s < prefix.length(); ++s)
        for (std::size_t p = 0; p < P; ++p)
          if (prefix.get(p, s)) t.set(p, s);
      for (std::size_t bit = 0; bit < P * k; ++bit)
        if ((code >> bit) & 1u) t.set(bit % P, prefix.length() + bit / P);
      const bool h = ev.holds(t);
      any |= h, all &= h;
    }
  return {any, all};
}
}  // namespace

TEST_CASE("four-valued verdicts on hand-written prefixes", "[ltlf][monitor]") {
  CHECK(verdicts("F a", ";;a;") == "presumably-violated presumably-violated satisfied satisfied ");
  CHECK(verdicts("G a", "a;a;") == "presumably-satisfied presumably-satisfied violated ");
  CHECK(verdicts("a U b", "a;a;b") == "presumably-violated presumably-violated satisfied ");
  CHECK(verdicts("a U b", "a;") == "presumably-violated violated ");
  CHECK(verdicts("X a", "b;a") == "presumably-violated satisfied ");
  CHECK(verdicts("G(a -> X b)", "a;b;a") ==
        "presumably-violated presumably-satisfied presumably-violated ");
}

TEST_CASE("DFA verdicts are exact: permanence means every continuation agrees",
          "[ltlf][monitor][property]") {
  std::mt19937_64 rng(21);
  formula_store s;
  const std::vector<std::string> two{"a", "b"};
  for (int i = 0; i < 150; ++i) {
    const formula f = ltldiff::support::random_formula(s, rng, 4, two);
    dfa_monitor m(to_dfa(s, f, two));
    evaluator ev(s, f);
    const trace tr = ltldiff::support::random_trace(rng, two, 4, 0.5);
    const std::vector<verdict> v = m.run(tr);
    INFO(to_string(s, f) << " on " << to_string(tr));
    for (std::size_t t = 0; t < tr.length(); ++t) {
      trace prefix(two, t + 1);
      for (std::size_t k = 0; k <= t; ++k)
        for (std::size_t p = 0; p < 2; ++p)
          if (tr.get(p, k)) prefix.set(p, k);
      const auto [any, all] = continuations(ev, prefix, 3);
      const bool now = ev.holds(prefix);
      REQUIRE((v[t] == verdict::satisfied || v[t] == verdict::presumably_satisfied) == now);
      if (v[t] == verdict::satisfied) REQUIRE(all);
      if (v[t] == verdict::violated) REQUIRE_FALSE(any);
    }
  }
}

TEST_CASE("the progression monitor agrees with the DFA monitor", "[ltlf][monitor][property]") {
  std::mt19937_64 rng(22);
  formula_store s;
  int permanent = 0;
  for (int i = 0; i < 400; ++i) {
    const formula f = ltldiff::support::random_formula(s, rng, 5, monitor_props);
    dfa_monitor dm(to_dfa(s, f, monitor_props));
    progression_monitor<std::string> pm(s, f, monitor_props);
    const trace tr = ltldiff::support::random_trace(rng, monitor_props, 12, 0.5);
    const auto letters = dm.automaton().letters(tr);
    INFO(to_string(s, f) << " on " << to_string(tr));
    for (std::uint64_t l : letters) {
      const verdict d = dm.step(l), p = pm.step(l);
      // The same verdict on the prefix as it stands...
      const auto ok = [](verdict v) {
        return v == verdict::satisfied || v == verdict::presumably_satisfied;
      };
      REQUIRE(ok(d) == ok(p));
      // ...and whenever progression proves permanence, the DFA proves the same.
      if (p == verdict::satisfied || p == verdict::violated) {
        REQUIRE(d == p);
        ++permanent;
      }
    }
  }
  CHECK(permanent > 500);
}

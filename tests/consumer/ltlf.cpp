// Uses the LTLf core from outside. The unused variable below would fail the build if ltldiff
// pushed its own -Wall -Werror onto consumers.
#include <ltldiff/ltlf.hpp>

#include <iostream>

int main() {
  int unused_on_purpose;
  namespace lf = ltldiff::ltlf;
  lf::formula_store store;
  const lf::formula phi =
      lf::parse(store, "G(!p3 -> (!p3 U p1)) & G(p1 -> X(F p2)) & G(p2 -> F p3)");
  const lf::trace good = lf::parse_trace_string("{};p1;p1,p2;p2,p3", {"p1", "p2", "p3"});
  const lf::trace bad = lf::parse_trace_string("{};p2;p2,p3", {"p1", "p2", "p3"});
  const bool ok = lf::holds(store, phi, good) && !lf::holds(store, phi, bad);
  std::cout << (ok ? "consumer ok" : "consumer FAILED") << '\n';
  return ok ? 0 : 1;
}

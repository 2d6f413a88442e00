// The main demo: the paper's Pick Meat specification — checked on two executions of the task,
// and embedded as the 128-dimensional vector z_φ that conditions the networks.
#include <iostream>

#include "ltldiff/ltlf.hpp"

int main() {
  namespace lf = ltldiff::ltlf;
  // Appendix table of the paper: p1 meat grasped, p2 meat lifted, p3 meat reaches target height.
  const char* spec = "G(!p3 -> (!p3 U p1)) & G(p1 -> X(F p2)) & G(p2 -> F p3)";
  const std::vector<std::string> props{"p1", "p2", "p3"};
  lf::formula_store store;
  const lf::formula phi = lf::parse(store, spec);
  lf::evaluator check(store, phi);
  std::cout << "Pick Meat: " << lf::to_string(store, phi) << "\n  (" << check.code().size()
            << " unique subformulas over " << check.code().atoms().size() << " propositions)\n";

  // The compact trace notation lists, step by step, the propositions true at that step.
  const char* runs[][2] = {
      {"grasp, lift, reach the height", "{};p1;p1,p2;p2,p3"},
      {"lift without a grasp", "{};p2;p2,p3"},
  };
  for (const auto& [what, steps] : runs) {
    const lf::trace tr = lf::parse_trace_string(steps, props);
    std::cout << "  " << what << " " << lf::to_string(tr) << ": "
              << (check.holds(tr) ? "satisfied" : "violated") << "\n    per step:";
    for (bool v : check.holds_at_each_step(tr)) std::cout << ' ' << (v ? 'T' : 'F');
    std::cout << '\n';
  }

  // Eq. 4-6: leaves one-hot over the propositions, nodes [one-hot(operator) | mean(children)].
  const std::vector<float> z = lf::embed<float>(store, phi, props);
  std::cout << "  z_phi: " << z.size() << " entries, " << lf::embedding_size(store, phi, props)
            << " used; non-zero at";
  for (std::size_t i = 0; i < z.size(); ++i)
    if (z[i] != 0) std::cout << ' ' << i << '=' << z[i];
  std::cout << '\n';
}

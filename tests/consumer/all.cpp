// Uses everything from outside, through the umbrella header and ltldiff::ltldiff.
#include <ltldiff/ltldiff.hpp>

#include <iostream>

int main() {
  namespace lf = ltldiff::ltlf;
  lf::formula_store store;
  const lf::formula phi = lf::parse(store, "F a");
  const std::vector<float> z = lf::embed<float>(store, phi, {"a"});
  const auto spec = ltldiff::spec::task_spec::parse(
      R"({"task": "t", "propositions": ["a"], "ltl_formula": "F p1"})");
  // The arm world links FCL: a collision query through it.
  namespace arm = ltldiff::arm;
  const arm::world w(arm::scene{{arm::arm_base{}}, {}, {}});
  const bool ok = z.size() == ltldiff::ltlf::paper_embedding_dim && spec.atoms().size() == 1 &&
                  ltldiff::diffusion::noise_schedule::linear(10).steps() == 10 &&
                  w.collisions().empty();
  std::cout << (ok ? "consumer ok" : "consumer FAILED") << '\n';
  return ok ? 0 : 1;
}

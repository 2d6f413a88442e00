#include "ltldiff/diffusion/io.hpp"

#include <filesystem>
#include <random>

#include <catch2/catch.hpp>

using namespace ltldiff::diffusion;
namespace nn = ltldiff::nn;

TEST_CASE("denoisers and regressors are rebuilt from a file alone", "[diffusion][io]") {
  std::mt19937_64 rng(8);
  const denoiser<float> pi({6, 4, 2, 8, {16, 12}, nn::activation::silu}, rng);
  const regressor<float> g({12, 4, 8, {10}, nn::activation::tanh, true}, rng);
  nn::safetensors st;
  put(st, pi, "pi0.");
  put(st, g, "g.");
  const auto file =
      std::filesystem::temp_directory_path() / "ltldiff_diffusion_io_test.safetensors";
  nn::write_safetensors(file, st);
  const nn::safetensors back = nn::read_safetensors(file);
  std::filesystem::remove(file);

  const denoiser<float> pi2 = get_denoiser<float>(back, "pi0.");
  CHECK(pi2.config().trajectory_size == 6);
  CHECK(pi2.config().embedding_size == 4);
  CHECK(pi2.config().observation_size == 2);
  CHECK(pi2.config().hidden == std::vector<std::size_t>{16, 12});
  CHECK(pi2.config().act == nn::activation::silu);
  CHECK(pi2.network().mlp().parameters() == pi.network().mlp().parameters());
  const regressor<float> g2 = get_regressor<float>(back, "g.");
  CHECK(g2.config().joint_size == 12);
  CHECK(g2.config().predict_satisfaction);
  CHECK(g2.network().mlp().parameters() == g.network().mlp().parameters());
}

TEST_CASE("reading the wrong kind of model or inconsistent sizes is an error", "[diffusion][io]") {
  std::mt19937_64 rng(8);
  nn::safetensors st;
  put(st, denoiser<float>({6, 0, 0, 8, {16}, nn::activation::relu}, rng), "pi.");
  CHECK_THROWS_WITH(get_regressor<float>(st, "pi."),
                    "<memory>: 'pi.' holds a denoiser, not a regressor");
  CHECK_THROWS_WITH(get_denoiser<float>(st, "q."),
                    "<memory>: no metadata 'q.kind' (not an ltldiff model?)");
  st.metadata()["pi.observation_size"] = "3";
  CHECK_THROWS_WITH(
      get_denoiser<float>(st, "pi."),
      "<memory>: the denoiser 'pi.' sizes do not add up to its MLP's input and output widths");
  st.metadata()["pi.observation_size"] = "x";
  CHECK_THROWS_WITH(get_denoiser<float>(st, "pi."),
                    "<memory>: metadata 'pi.observation_size' has a bad entry 'x'");
}

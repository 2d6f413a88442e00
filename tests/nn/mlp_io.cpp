#include "ltldiff/nn/mlp_io.hpp"

#include <cstring>
#include <filesystem>
#include <random>

#include <catch2/catch.hpp>

using namespace ltldiff::nn;

TEST_CASE("an MLP survives a safetensors round trip through a file", "[nn][mlp_io]") {
  std::mt19937 rng(12);
  const mlp<float> net({{5, 7, 3}, activation::mish, 2}, rng);
  const auto file = std::filesystem::temp_directory_path() / "ltldiff_mlp_io_test.safetensors";
  save(net, file);
  const mlp<float> back = load_mlp<float>(file);
  std::filesystem::remove(file);
  CHECK(back.config().widths == net.config().widths);
  CHECK(back.config().hidden == activation::mish);
  CHECK(back.config().film_dim == 2);
  CHECK(back.parameters() == net.parameters());
}

TEST_CASE("MLP tensors use PyTorch nn.Linear names and layouts", "[nn][mlp_io]") {
  std::mt19937 rng(12);
  const mlp<double> net({{3, 2}, activation::relu, 0}, rng);
  safetensors st;
  put(st, net, "pi.");
  const tensor* w = st.find("pi.layers.0.weight");
  REQUIRE(w != nullptr);
  CHECK(w->shape == std::vector<std::int64_t>{2, 3});  // [out, in]
  CHECK(w->type == dtype::f64);
  // Row-major: the second stored value is W(0, 1).
  double second = 0;
  std::memcpy(&second, w->bytes.data() + sizeof(double), sizeof(double));
  CHECK(second == net.weight(0)(0, 1));
  CHECK(st.metadata().at("pi.widths") == "3,2");
}

TEST_CASE("loading into the wrong architecture names the tensor", "[nn][mlp_io]") {
  std::mt19937 rng(12);
  safetensors st;
  put(st, mlp<float>({{3, 4, 2}, activation::relu, 0}, rng));
  // Without the architecture metadata (a file from PyTorch), the tensors themselves are checked.
  const auto metadata = st.metadata();
  st.metadata().clear();
  mlp<float> other(mlp_config{{3, 5, 2}, activation::relu, 0});
  CHECK_THROWS_WITH(get(st, other),
                    "<memory>: tensor 'layers.0.weight': has shape [4, 3], expected [5, 3]");
  mlp<double> wide(mlp_config{{3, 4, 2}, activation::relu, 0});
  CHECK_THROWS_WITH(get(st, wide),
                    "<memory>: tensor 'layers.0.weight': has dtype F32, expected F64");
  st.metadata() = metadata;
  CHECK_THROWS_WITH(
      get(st, other),
      "<memory>: the MLP '' in the file has another architecture (widths, activation or film_dim)");
  for (const char* bad : {"3,x", "3,-1", "3,+4", "3, 4", "3,", "3,99999999999999999999"}) {
    st.metadata()["widths"] = bad;
    CHECK_THROWS_WITH(read_mlp_config(st),
                      Catch::Contains("<memory>: metadata 'widths' has a bad entry '"));
  }
  st.metadata()["widths"] = "3,4,2";
  st.metadata()["film_dim"] = "";
  CHECK_THROWS_WITH(read_mlp_config(st), "<memory>: metadata 'film_dim' has a bad entry ''");
  CHECK_THROWS_WITH(read_mlp_config(safetensors{}),
                    "<memory>: no metadata 'widths' (not an ltldiff MLP?)");
  mlp<float> tanh_net(mlp_config{{3, 4, 2}, activation::tanh, 0});
  st.metadata()["film_dim"] = "0";
  CHECK_THROWS_WITH(
      get(st, tanh_net),
      "<memory>: the MLP '' in the file has another architecture (widths, activation or film_dim)");
}

TEST_CASE("a file that declares a huge network but holds no tensors is refused before allocating",
          "[nn][mlp_io]") {
  safetensors st("huge.safetensors");
  st.metadata()["widths"] = "100000,100000,100000";
  st.metadata()["activation"] = "relu";
  st.metadata()["film_dim"] = "0";
  const auto file = std::filesystem::temp_directory_path() / "ltldiff_mlp_io_huge.safetensors";
  write_safetensors(file, st);
  CHECK_THROWS_WITH(load_mlp<float>(file),
                    Catch::Contains("tensor 'layers.0.weight': no such tensor"));
  std::filesystem::remove(file);
}

#include "ltldiff/nn/safetensors.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

using namespace ltldiff::nn;
using ltldiff::format_error;
using bytes = std::vector<unsigned char>;

namespace {

// A file: the 8-byte little-endian length `n`, then `rest`.
bytes file_with_length(std::uint64_t n, std::string_view rest) {
  bytes b;
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<unsigned char>(n >> (8 * i)));
  b.insert(b.end(), rest.begin(), rest.end());
  return b;
}

// A file holding `header` (its true length) and then `data`.
bytes file_of(std::string_view header, std::string_view data = {}) {
  return file_with_length(header.size(), std::string(header) + std::string(data));
}

safetensors parse(const bytes& b) {
  return parse_safetensors(b, "t.st");
}

// One F32 [2] tensor "x" at [0, 8], the entry most error cases start from.
constexpr std::string_view x_entry = R"({"dtype":"F32","shape":[2],"data_offsets":[0,8]})";
const std::string eight_bytes(8, '\0');

// A scratch directory named after the test, empty at the start.
std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("ltldiff-safetensors-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The little-endian bytes of some floats.
std::string f32_bytes(std::initializer_list<float> values) {
  std::string s;
  for (const float v : values) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    for (int i = 0; i < 4; ++i) s += static_cast<char>(u >> (8 * i));
  }
  return s;
}

bytes as_bytes(std::string_view s) {
  return bytes(s.begin(), s.end());
}

}  // namespace

TEST_CASE("a hand-built file reads as the spec says and is written back byte for byte",
          "[nn][safetensors]") {
  // 54 bytes of JSON, padded with 2 spaces so that the data starts at 8 + 56.
  const std::string header =
      R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})" + std::string(2, ' ');
  REQUIRE(header.size() == 56);
  const std::string raw = std::string("\x38\0\0\0\0\0\0\0", 8) + header +
                          std::string("\x00\x00\x80\x3F\x00\x00\x00\xC0", 8);  // 1.0f, -2.0f
  const bytes file(raw.begin(), raw.end());

  const safetensors st = parse(file);
  REQUIRE(st.tensors().size() == 1);
  const tensor* x = st.find("x");
  REQUIRE(x != nullptr);
  CHECK(x->type == dtype::f32);
  CHECK(x->shape == std::vector<std::int64_t>{2});
  CHECK(st.get_vector<float>("x", 2) == Eigen::Vector2f(1.0f, -2.0f));
  CHECK(st.metadata().empty());
  CHECK(st.source() == "t.st");
  CHECK(to_bytes(st) == file);
}

TEST_CASE("the writer reproduces the reference implementation's own test vectors",
          "[nn][safetensors]") {
  // From the safetensors crate's tests: one F32 tensor whose 64-byte header needs no padding,
  // the same with a shorter name padded by 7 spaces, an empty file, and metadata alone.
  const std::string values = f32_bytes({0, 1, 2, 3, 4, 5});
  const float data[] = {0, 1, 2, 3, 4, 5};
  safetensors a;
  a.put("attn.0", {1, 2, 3}, data);
  CHECK(to_bytes(a) ==
        file_of(R"({"attn.0":{"dtype":"F32","shape":[1,2,3],"data_offsets":[0,24]}})", values));
  CHECK(file_of(R"({"attn.0":{"dtype":"F32","shape":[1,2,3],"data_offsets":[0,24]}})")[0] == 64);
  safetensors b;
  b.put("attn0", {1, 1, 2, 3}, data);
  CHECK(to_bytes(b) ==
        file_of(R"({"attn0":{"dtype":"F32","shape":[1,1,2,3],"data_offsets":[0,24]}})" +
                    std::string(7, ' '),
                values));
  CHECK(to_bytes(safetensors{}) == file_of("{}      "));
  safetensors m;
  m.metadata()["framework"] = "pt";
  CHECK(to_bytes(m) == file_of(R"({"__metadata__":{"framework":"pt"}})" + std::string(5, ' ')));
  CHECK(parse(to_bytes(m)).metadata() == m.metadata());
}

TEST_CASE("matrices are stored row-major whatever Eigen's storage order", "[nn][safetensors]") {
  Eigen::Matrix<float, 2, 3> m;
  m << 1, 2, 3, 4, 5, 6;
  safetensors st;
  st.put_matrix("m", m);
  st.put_matrix("t", m.transpose());
  const Eigen::Matrix<float, 2, 3, Eigen::RowMajor> r = m;
  st.put_matrix("r", r);
  CHECK(st.find("m")->shape == std::vector<std::int64_t>{2, 3});
  CHECK(st.find("m")->bytes == as_bytes(f32_bytes({1, 2, 3, 4, 5, 6})));
  // Element (0, 1) comes second.
  CHECK(std::string(st.find("m")->bytes.begin() + 4, st.find("m")->bytes.begin() + 8) ==
        f32_bytes({2}));
  CHECK(st.find("r")->bytes == st.find("m")->bytes);
  CHECK(st.find("t")->shape == std::vector<std::int64_t>{3, 2});
  CHECK(st.find("t")->bytes == as_bytes(f32_bytes({1, 4, 2, 5, 3, 6})));
  CHECK(st.get_matrix<float>("m", 2, 3) == m);
  CHECK(st.get_matrix<float>("t", 3, 2) == m.transpose());
}

TEST_CASE("put_vector stores shape [n]; put_matrix stores a vector as [n, 1]",
          "[nn][safetensors]") {
  const Eigen::Vector3d v(1.5, -2.5, 3.25);
  safetensors st;
  st.put_vector("v", v);
  st.put_vector("row", v.transpose());
  st.put_matrix("column", v);
  st.put_vector("empty", Eigen::VectorXf());
  CHECK(st.find("v")->shape == std::vector<std::int64_t>{3});
  CHECK(st.find("v")->type == dtype::f64);
  CHECK(st.find("row")->bytes == st.find("v")->bytes);
  CHECK(st.find("column")->shape == std::vector<std::int64_t>{3, 1});
  CHECK(st.find("empty")->shape == std::vector<std::int64_t>{0});
  CHECK(st.get_vector<double>("v", 3) == v);
  CHECK(st.get_matrix<double>("column", 3, 1) == v);
  CHECK(st.get_vector<float>("empty", 0).size() == 0);
  CHECK_THROWS_WITH(st.put_vector("m", Eigen::MatrixXd(2, 3)),
                    "safetensors put_vector 'm': a vector (one row or one column): expected 6×1, "
                    "got 2×3");
}

TEST_CASE("float and double tensors and metadata survive bytes and files", "[nn][safetensors]") {
  Eigen::MatrixXf wf(3, 4);
  Eigen::MatrixXd wd(2, 5);
  for (Eigen::Index i = 0; i < wf.size(); ++i) wf(i) = 0.25f * static_cast<float>(i) - 1.0f;
  for (Eigen::Index i = 0; i < wd.size(); ++i) wd(i) = 1.0 / static_cast<double>(i + 3);
  const Eigen::VectorXf bf = Eigen::VectorXf::LinSpaced(7, -3, 3);
  const Eigen::VectorXd bd = Eigen::VectorXd::LinSpaced(4, 0.1, 0.4);
  safetensors st;
  st.put_matrix("layers.0.weight", wf);
  st.put_matrix("layers.1.weight", wd);
  st.put_vector("layers.0.bias", bf);
  st.put_vector("layers.1.bias", bd);
  st.add("half", tensor{dtype::f16, {2}, {0x00, 0x3C, 0x00, 0xC0}});  // 1, -2
  st.add("brain", tensor{dtype::bf16, {1}, {0x80, 0x3F}});            // 1
  st.add("scalar", tensor{dtype::f64, {}, bytes(8, 0)});
  st.add("nothing", tensor{dtype::f32, {0, 3}, {}});
  st.metadata()["format"] = "pt";
  st.metadata()["note"] = "quote \" backslash \\ newline \n tab \t nul " + std::string(1, '\0') +
                          " snowman \u2603 clef \U0001D11E";
  st.metadata()["\x01 odd key"] = "";

  const auto check = [&](const safetensors& back) {
    CHECK(back.tensors() == st.tensors());
    CHECK(back.metadata() == st.metadata());
    CHECK(back.get_matrix<float>("layers.0.weight", 3, 4) == wf);
    CHECK(back.get_matrix<double>("layers.1.weight", 2, 5) == wd);
    CHECK(back.get_vector<float>("layers.0.bias", 7) == bf);
    CHECK(back.get_vector<double>("layers.1.bias", 4) == bd);
  };
  SECTION("through bytes") {
    const bytes b = to_bytes(st);
    check(parse_safetensors(b));
    CHECK(to_bytes(parse_safetensors(b)) == b);
    CHECK(parse_safetensors(b).source() == "<memory>");
  }
  SECTION("through a file, replacing the one there") {
    const auto dir = scratch("round-trip");
    const auto path = dir / "model.safetensors";
    std::ofstream(path) << "old contents";
    write_safetensors(path, st);
    const safetensors back = read_safetensors(path);
    check(back);
    CHECK(back.source() == path.string());
    CHECK(!std::filesystem::exists(dir / "model.safetensors.tmp"));
    std::filesystem::remove_all(dir);
  }
}

TEST_CASE("the writer orders tensors widest dtype first, then by name, each aligned",
          "[nn][safetensors]") {
  const float f[] = {1, 2, 3};
  const double d[] = {4};
  safetensors st;
  st.put("a", {3}, f);
  st.put("b", {1}, d);
  st.add("c", tensor{dtype::f16, {1}, {0, 0}});
  st.add("d", tensor{dtype::bf16, {1}, {0, 0}});
  const bytes b = to_bytes(st);
  const std::string header(b.begin() + 8, b.begin() + 8 + static_cast<std::ptrdiff_t>(b[0]));
  CHECK(header == R"({"b":{"dtype":"F64","shape":[1],"data_offsets":[0,8]},)"
                  R"("a":{"dtype":"F32","shape":[3],"data_offsets":[8,20]},)"
                  R"("d":{"dtype":"BF16","shape":[1],"data_offsets":[20,22]},)"
                  R"("c":{"dtype":"F16","shape":[1],"data_offsets":[22,24]}})"
                  "     ");
  CHECK((8 + header.size()) % 8 == 0);
}

TEST_CASE("a file too short, with a huge or truncated header length, or not an object, is refused",
          "[nn][safetensors]") {
  CHECK_THROWS_WITH(parse(bytes{1, 2, 3}),
                    "t.st: byte 0: file has 3 bytes, too short for the 8-byte header length");
  CHECK_THROWS_WITH(parse(file_with_length(100'000'001, "{}")),
                    "t.st: byte 0: header length 100000001 exceeds the limit of 100000000 bytes");
  CHECK_THROWS_WITH(parse(file_with_length(~std::uint64_t{0}, "{}")),
                    "t.st: byte 0: header length 18446744073709551615 exceeds the limit of "
                    "100000000 bytes");
  CHECK_THROWS_WITH(parse(file_with_length(100, "{}        ")),
                    "t.st: byte 0: truncated: header says 100 bytes, file has 10 after the 8-byte "
                    "length");
  CHECK_THROWS_WITH(parse(file_of("[]      ")), "t.st: byte 8: header is not a JSON object");
  CHECK_THROWS_WITH(parse(file_of(" {}     ")), "t.st: byte 8: header is not a JSON object");
  CHECK_THROWS_WITH(parse(file_of("")), "t.st: byte 8: header is not a JSON object");
  CHECK_THROWS_WITH(parse(file_of("\"x\"")), "t.st: byte 8: header is not a JSON object");
}

TEST_CASE("JSON errors give the byte offset into the file", "[nn][safetensors]") {
  CHECK_THROWS_WITH(parse(file_of(R"({"x" 1})")),
                    "t.st: byte 13: expected ':' after the key, found a number");
  CHECK_THROWS_WITH(parse(file_of(R"({"x":)" + std::string(x_entry), eight_bytes)),
                    "t.st: byte 61: expected ',' or '}', found the end of the header");
  CHECK_THROWS_WITH(parse(file_of("{,}")),
                    "t.st: byte 9: expected a string key or '}', found character ','");
  CHECK_THROWS_WITH(parse(file_of(R"({"__metadata__":{"k":"v",}})")),
                    "t.st: byte 33: expected a string key, found character '}'");
  CHECK_THROWS_WITH(parse(file_of(R"({"abc)")), "t.st: byte 9: unterminated string");
  CHECK_THROWS_WITH(parse(file_of(R"({"ab\)")), "t.st: byte 12: unterminated string");
  CHECK_THROWS_WITH(parse(file_of(R"({"a\q":1})")),
                    "t.st: byte 11: invalid escape '\\' followed by character 'q'");
  CHECK_THROWS_WITH(parse(file_of(R"({"\ud800":1})")),
                    "t.st: byte 10: unpaired high surrogate in a \\u escape");
  CHECK_THROWS_WITH(parse(file_of(R"({"\ud800\u0041":1})")),
                    "t.st: byte 10: unpaired high surrogate in a \\u escape");
  CHECK_THROWS_WITH(parse(file_of(R"({"\udc00":1})")),
                    "t.st: byte 10: unpaired low surrogate in a \\u escape");
  CHECK_THROWS_WITH(parse(file_of(R"({"\u12g4":1})")),
                    "t.st: byte 10: expected 4 hex digits after \\u");
  CHECK_THROWS_WITH(parse(file_of("{\"\xFF\":1}")), "t.st: byte 10: invalid UTF-8 in a string");
  CHECK_THROWS_WITH(parse(file_of("{\"\xC0\x80\":1}")),
                    "t.st: byte 10: invalid UTF-8 in a string");  // overlong NUL
  CHECK_THROWS_WITH(parse(file_of("{\"\xED\xA0\x80\":1}")),
                    "t.st: byte 10: invalid UTF-8 in a string");  // a surrogate
  CHECK_THROWS_WITH(parse(file_of("{\"a\nb\":1}")),
                    "t.st: byte 11: unescaped control character 0x0A in a string");
  CHECK_THROWS_WITH(parse(file_of(R"({"x":{"dtype":"F32","shape":[02],"data_offsets":[0,8]}})")),
                    "t.st: byte 37: leading zeros are not allowed in JSON numbers");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":[2.0],"data_offsets":[0,8]}})")),
      "t.st: byte 37: expected an integer, found a number with a fraction or exponent");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":[2e0],"data_offsets":[0,8]}})")),
      "t.st: byte 37: expected an integer, found a number with a fraction or exponent");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":[9223372036854775808],"data_offsets":[0,8]}})")),
      "t.st: byte 37: integer out of range");
  CHECK_THROWS_WITH(parse(file_of(R"({"x":{"dtype":"F32","shape":[-],"data_offsets":[0,8]}})")),
                    "t.st: byte 38: expected a digit, found character ']'");
  CHECK_THROWS_WITH(parse(file_of("{}x")),
                    "t.st: byte 10: expected only spaces after the header object, found "
                    "character 'x'");
  CHECK_THROWS_WITH(parse(file_of(std::string("{}\0\0\0\0\0\0", 8))),
                    "t.st: byte 10: expected only spaces after the header object, found byte 0x00");
  CHECK_NOTHROW(parse(file_of("{ }\t\r\n  ")));
}

TEST_CASE("a tensor entry must have exactly dtype, shape and data_offsets, well typed",
          "[nn][safetensors]") {
  CHECK_THROWS_WITH(parse(file_of(R"({"x":true})")),
                    "t.st: byte 13: tensor 'x': tensor entry must be an object, found a boolean");
  CHECK_THROWS_WITH(parse(file_of(R"({"x":{"shape":[2],"data_offsets":[0,8]}})", eight_bytes)),
                    "t.st: byte 13: tensor 'x': missing 'dtype'");
  CHECK_THROWS_WITH(parse(file_of(R"({"x":{"dtype":"F32","data_offsets":[0,8]}})", eight_bytes)),
                    "t.st: byte 13: tensor 'x': missing 'shape'");
  CHECK_THROWS_WITH(parse(file_of(R"({"x":{"dtype":"F32","shape":[2]}})", eight_bytes)),
                    "t.st: byte 13: tensor 'x': missing 'data_offsets'");
  CHECK_THROWS_WITH(parse(file_of(R"({"x":{"dtype":32,"shape":[2],"data_offsets":[0,8]}})")),
                    "t.st: byte 22: tensor 'x': 'dtype' must be a string, found a number");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":"2","data_offsets":[0,8]}})")),
      "t.st: byte 36: tensor 'x': 'shape' must be an array of integers, found a string");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":[2,"3"],"data_offsets":[0,8]}})")),
      "t.st: byte 39: tensor 'x': 'shape' must be an array of integers, found a string");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":[2,],"data_offsets":[0,8]}})")),
      "t.st: byte 39: tensor 'x': 'shape' must be an array of integers, found character ']'");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[0]}})")),
      "t.st: byte 55: tensor 'x': 'data_offsets' must be [begin, end], found 1 integer");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[0,4,8]}})")),
      "t.st: byte 60: tensor 'x': 'data_offsets' must be [begin, end], found more than 2 integers");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":{"b":0}}})")),
      "t.st: byte 55: tensor 'x': 'data_offsets' must be [begin, end], found an object");
  CHECK_THROWS_WITH(parse(file_of(R"({"x":{"dtype":"F32","shape":[-2],"data_offsets":[0,8]}})")),
                    "t.st: byte 37: tensor 'x': negative dimension -2 in 'shape'");
  CHECK_THROWS_WITH(parse(file_of(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[-8,0]}})")),
                    "t.st: byte 56: tensor 'x': negative offset -8 in 'data_offsets'");
  CHECK_THROWS_WITH(parse(file_of(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[8,0]}})")),
                    "t.st: byte 55: tensor 'x': data_offsets [8, 0] end before they begin");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":[2],"offsets":[0,8]}})")),
      "t.st: byte 40: tensor 'x': unknown key 'offsets' (a tensor entry has dtype, shape and "
      "data_offsets)");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","dtype":"F32","shape":[2],"data_offsets":[0,8]}})")),
      "t.st: byte 28: tensor 'x': duplicate key 'dtype'");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"I64","shape":[1],"data_offsets":[0,8]}})", eight_bytes)),
      "t.st: byte 22: tensor 'x': unsupported dtype 'I64' (supported: F16, BF16, F32, F64)");
}

TEST_CASE("names and metadata keys are unique; metadata values are strings", "[nn][safetensors]") {
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":)" + std::string(x_entry) + R"(,"x":)" + std::string(x_entry) + "}")),
      "t.st: byte 62: tensor 'x': duplicate tensor name");
  // "\u0078" is "x": names compare decoded.
  CHECK_THROWS_WITH(parse(file_of(R"({"x":)" + std::string(x_entry) + R"(,"\u0078":)" +
                                  std::string(x_entry) + "}")),
                    "t.st: byte 62: tensor 'x': duplicate tensor name");
  CHECK_THROWS_WITH(parse(file_of(R"({"__metadata__":{},"__metadata__":{}})")),
                    "t.st: byte 27: duplicate '__metadata__'");
  CHECK_THROWS_WITH(parse(file_of(R"({"__metadata__":{"k":"a","k":"b"}})")),
                    "t.st: byte 33: duplicate metadata key 'k'");
  CHECK_THROWS_WITH(parse(file_of(R"({"__metadata__":{"k":1}})")),
                    "t.st: byte 29: metadata value for 'k' must be a string, found a number");
  CHECK_THROWS_WITH(parse(file_of(R"({"__metadata__":["k"]})")),
                    "t.st: byte 24: '__metadata__' must be an object of strings, found an array");
}

TEST_CASE("byte counts must match dtype and shape, without overflow, inside the buffer",
          "[nn][safetensors]") {
  CHECK_THROWS_WITH(
      parse(
          file_of(R"({"x":{"dtype":"F32","shape":[4611686018427387904,4],"data_offsets":[0,8]}})")),
      "t.st: byte 36: tensor 'x': F32 [4611686018427387904, 4] is too large: its byte count "
      "overflows 64-bit integers");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[0,12]}})",
                    std::string(12, '\0'))),
      "t.st: byte 55: tensor 'x': data_offsets [0, 12] hold 12 bytes, but F32 [2] needs 8");
  CHECK_THROWS_WITH(
      parse(file_of(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})",
                    std::string(4, '\0'))),
      "t.st: byte 55: tensor 'x': data_offsets [0, 8] run past the end of the 4-byte buffer");
  // A zero makes an empty tensor, but the other dimensions must still multiply out.
  CHECK(parse(file_of(R"({"x":{"dtype":"F64","shape":[3,0],"data_offsets":[0,0]}})"))
            .find("x")
            ->bytes.empty());
  CHECK_THROWS_WITH(
      parse(
          file_of(R"({"x":{"dtype":"F64","shape":[0,1152921504606846976],"data_offsets":[0,0]}})")),
      "t.st: byte 36: tensor 'x': F64 [0, 1152921504606846976] is too large: its byte count "
      "overflows 64-bit integers");
}

TEST_CASE("the tensors must tile the buffer: no overlap, no hole, no trailing bytes",
          "[nn][safetensors]") {
  CHECK_THROWS_WITH(
      parse(file_of(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                    R"("b":{"dtype":"F32","shape":[2],"data_offsets":[4,12]}})",
                    std::string(12, '\0'))),
      "t.st: byte 108: tensor 'b': data_offsets [4, 12] overlap tensor 'a' at [0, 8]");
  CHECK_THROWS_WITH(parse(file_of(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                                  R"("b":{"dtype":"F32","shape":[2],"data_offsets":[12,20]}})",
                                  std::string(20, '\0'))),
                    "t.st: byte 125: buffer bytes 8 to 12 belong to no tensor");
  CHECK_THROWS_WITH(parse(file_of(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})",
                                  std::string(12, '\0'))),
                    "t.st: byte 70: 4 trailing bytes belong to no tensor");
  CHECK_THROWS_WITH(parse(file_of("{}", "abc")),
                    "t.st: byte 10: 3 trailing bytes belong to no tensor");
  // Any order in the header; empty tensors may sit anywhere on the tiling.
  const safetensors st = parse(file_of(R"({"b":{"dtype":"F32","shape":[1],"data_offsets":[4,8]},)"
                                       R"("e":{"dtype":"F32","shape":[0],"data_offsets":[4,4]},)"
                                       R"("a":{"dtype":"F32","shape":[1],"data_offsets":[0,4]}})",
                                       f32_bytes({1, 2})));
  CHECK(st.get_vector<float>("a", 1)(0) == 1.0f);
  CHECK(st.get_vector<float>("b", 1)(0) == 2.0f);
}

TEST_CASE("every truncation of a valid file is a format_error", "[nn][safetensors]") {
  safetensors st;
  const double d[] = {1, 2, 3, 4};
  const float f[] = {5, 6};
  st.put("w", {2, 2}, d);
  st.put("b", {2}, f);
  st.add("h", tensor{dtype::f16, {1}, {0x00, 0x3C}});
  st.metadata()["k"] = "v";
  const bytes full = to_bytes(st);
  REQUIRE(parse(full).tensors() == st.tensors());
  for (std::size_t n = 0; n < full.size(); ++n) {
    INFO("prefix of " << n << " of " << full.size() << " bytes");
    CHECK_THROWS_AS(parse(bytes(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n))),
                    format_error);
  }
}

TEST_CASE("any one corrupted header byte is accepted or is a format_error, never worse",
          "[nn][safetensors]") {
  safetensors st;
  const float f[] = {1, 2, 3};
  st.put("a", {3}, f);
  st.add("b", tensor{dtype::bf16, {1, 1}, {1, 2}});
  st.metadata()["\u00e9"] = "\\";
  const bytes full = to_bytes(st);
  std::size_t refused = 0;
  for (std::size_t i = 0; i < full.size(); ++i)
    for (const unsigned char c : {0x00, 0x20, 0x22, 0x2C, 0x2D, 0x30, 0x39, 0x3A, 0x5B, 0x5C, 0x5D,
                                  0x7B, 0x7D, 0x80, 0xFF}) {
      bytes b = full;
      b[i] = c;
      try {
        const safetensors back = parse(b);
        CHECK(parse(to_bytes(back)).tensors() == back.tensors());
      } catch (const format_error&) {
        ++refused;
      }
    }
  CHECK(refused > 0);
}

TEST_CASE("format_error carries source, byte and tensor", "[nn][safetensors]") {
  try {
    (void)parse(file_of(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})"));
    FAIL("no error");
  } catch (const format_error& e) {
    CHECK(e.source() == "t.st");
    CHECK(e.byte() == 55);
    CHECK(e.tensor() == "x");
  }
  const format_error e = format_error::create("f", "a\nb", "why");
  CHECK(e.byte() == format_error::npos);
  CHECK(e.tensor() == "a\nb");
  CHECK(std::string(e.what()) == "f: tensor 'a\\x0Ab': why");
  CHECK(std::string(format_error::create("f", 3, "", "why").what()) == "f: byte 3: why");
  const ltldiff::error& base = e;
  CHECK(std::string(base.what()) == e.what());
}

TEST_CASE("get_matrix and get_vector check presence, dtype and shape", "[nn][safetensors]") {
  safetensors st;
  st.put_matrix("layers.0.weight", Eigen::MatrixXd::Zero(256, 352));
  st.put_vector("b", Eigen::VectorXf::Zero(4));
  CHECK_THROWS_WITH(st.get_matrix<double>("x", 1, 1), "<memory>: tensor 'x': no such tensor");
  CHECK_THROWS_WITH(st.get_matrix<float>("layers.0.weight", 256, 352),
                    "<memory>: tensor 'layers.0.weight': has dtype F64, expected F32");
  CHECK_THROWS_WITH(
      st.get_matrix<double>("layers.0.weight", 256, 128),
      "<memory>: tensor 'layers.0.weight': has shape [256, 352], expected [256, 128]");
  CHECK_THROWS_WITH(st.get_vector<float>("b", 5),
                    "<memory>: tensor 'b': has shape [4], expected [5]");
  CHECK_THROWS_WITH(st.get_matrix<float>("b", 4, 1),
                    "<memory>: tensor 'b': has shape [4], expected [4, 1]");
  CHECK_THROWS_WITH(st.get_vector<double>("b", 4),
                    "<memory>: tensor 'b': has dtype F32, expected F64");
  const safetensors from_file = parse(to_bytes(st));
  CHECK_THROWS_WITH(from_file.get_vector<float>("c", 4), "t.st: tensor 'c': no such tensor");
  CHECK(st.find("c") == nullptr);
}

TEST_CASE("add refuses duplicates, wrong byte counts and bad names", "[nn][safetensors]") {
  safetensors st;
  st.add("x", tensor{dtype::f32, {2}, bytes(8)});
  CHECK_THROWS_WITH(st.add("x", tensor{dtype::f32, {2}, bytes(8)}),
                    "<memory>: tensor 'x': duplicate tensor name");
  CHECK_THROWS_WITH(st.add("y", tensor{dtype::f32, {2}, bytes(12)}),
                    "<memory>: tensor 'y': has 12 bytes, but F32 [2] needs 8");
  CHECK_THROWS_WITH(st.add("y", tensor{dtype::bf16, {2, -1}, {}}),
                    "<memory>: tensor 'y': negative dimension -1 in shape [2, -1]");
  CHECK_THROWS_WITH(st.add("y", tensor{dtype::f64, {1LL << 62, 2}, {}}),
                    "<memory>: tensor 'y': F64 [4611686018427387904, 2] is too large: its byte "
                    "count overflows 64-bit integers");
  CHECK_THROWS_WITH(st.add("__metadata__", tensor{dtype::f32, {}, bytes(4)}),
                    "<memory>: tensor '__metadata__': the name '__metadata__' is reserved for "
                    "metadata");
  CHECK_THROWS_WITH(st.add("\xC3", tensor{dtype::f32, {}, bytes(4)}),
                    "<memory>: tensor '\xC3': tensor name is not valid UTF-8");
  const double one = 1;
  CHECK_THROWS_WITH(st.put("x", {}, &one), "<memory>: tensor 'x': duplicate tensor name");
  CHECK(st.tensors().size() == 1);
  st.metadata()["\xFF"] = "v";
  CHECK_THROWS_WITH(to_bytes(st), "<memory>: metadata key '\xFF' is not valid UTF-8");
}

TEST_CASE("files that cannot be read or written are errors naming them", "[nn][safetensors]") {
  CHECK_THROWS_WITH(read_safetensors("/nonexistent/m.safetensors"),
                    "cannot open safetensors file '/nonexistent/m.safetensors': No such file or "
                    "directory");
  const auto dir = scratch("io-errors");
  CHECK_THROWS_WITH(read_safetensors(dir),
                    "cannot open safetensors file '" + dir.string() + "': Is a directory");
  std::ofstream(dir / "bad.safetensors") << "abc";
  CHECK_THROWS_WITH(read_safetensors(dir / "bad.safetensors"),
                    (dir / "bad.safetensors").string() +
                        ": byte 0: file has 3 bytes, too short for the 8-byte header length");

  safetensors st;
  st.put_vector("v", Eigen::Vector2f(1, 2));
  CHECK_THROWS_WITH(write_safetensors("/nonexistent/m.safetensors", st),
                    "cannot write safetensors file '/nonexistent/m.safetensors': cannot create "
                    "'/nonexistent/m.safetensors.tmp': No such file or directory");
  // The target is a directory: the rename fails and the temporary file goes away.
  std::filesystem::create_directory(dir / "sub");
  std::ofstream(dir / "sub" / "keep") << "x";
  CHECK_THROWS_WITH(write_safetensors(dir / "sub", st),
                    "cannot write safetensors file '" + (dir / "sub").string() +
                        "': cannot rename '" + (dir / "sub").string() +
                        ".tmp' to it: Is a directory");
  CHECK(!std::filesystem::exists(dir / "sub.tmp"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("a failed write leaves the existing file untouched", "[nn][safetensors]") {
  const auto dir = scratch("failed-write");
  const auto path = dir / "model.safetensors";
  safetensors old_st;
  old_st.put_vector("v", Eigen::Vector2f(1, 2));
  write_safetensors(path, old_st);
  const std::string before = slurp(path);
  safetensors new_st;
  new_st.put_vector("v", Eigen::Vector3f(3, 4, 5));

  SECTION("the temporary file cannot be created") {
    std::filesystem::create_directory(dir / "model.safetensors.tmp");
    CHECK_THROWS_WITH(write_safetensors(path, new_st), "cannot write safetensors file '" +
                                                           path.string() + "': cannot create '" +
                                                           path.string() + ".tmp': Is a directory");
    CHECK(slurp(path) == before);
  }
  SECTION("the directory is not writable") {
    namespace fs = std::filesystem;
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    const bool can_still_write = std::ofstream(dir / "probe").is_open();  // root ignores modes
    if (can_still_write) {
      fs::remove(dir / "probe");
      WARN("running with permission checks off (root?): the read-only directory case is skipped");
    } else {
      CHECK_THROWS_AS(write_safetensors(path, new_st), ltldiff::error);
      CHECK(slurp(path) == before);
    }
    fs::permissions(dir, fs::perms::owner_all);
  }
  CHECK(read_safetensors(path).tensors() == old_st.tensors());
  std::filesystem::remove_all(dir);
}

TEST_CASE("byte order, UTF-8 and size helpers", "[nn][safetensors]") {
  bytes b = {1, 2, 3, 4, 5, 6, 7, 8};
  detail::swap_bytes(b, 4);
  CHECK(b == bytes{4, 3, 2, 1, 8, 7, 6, 5});
  detail::swap_bytes(b, 8);
  CHECK(b == bytes{5, 6, 7, 8, 1, 2, 3, 4});
  const unsigned char le[] = {0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01};
  CHECK(detail::load_u64_le(le) == 0x0102030405060708u);

  CHECK(detail::is_valid_utf8("plain \u00e9 \u2603 \U0001F600"));
  CHECK_FALSE(detail::is_valid_utf8("\x80"));
  CHECK_FALSE(detail::is_valid_utf8("\xC3"));
  CHECK_FALSE(detail::is_valid_utf8("\xE0\x80\x80"));      // overlong
  CHECK_FALSE(detail::is_valid_utf8("\xF4\x90\x80\x80"));  // above U+10FFFF
  CHECK_FALSE(detail::is_valid_utf8("\xF5\x80\x80\x80"));

  const std::int64_t big[] = {std::int64_t{1} << 31, std::int64_t{1} << 30};
  CHECK_FALSE(detail::byte_count(big, 4).has_value());  // 2^63 does not fit std::int64_t
  const std::int64_t fits[] = {std::int64_t{1} << 30, std::int64_t{1} << 30};
  CHECK(detail::byte_count(fits, 4) == std::uint64_t{1} << 62);
  const std::int64_t empty[] = {0, 3};
  CHECK(detail::byte_count(empty, 8) == 0u);
  CHECK(detail::byte_count({}, 8) == 8u);

  static_assert(to_string(dtype::bf16) == "BF16");
  static_assert(parse_dtype("F64") == dtype::f64);
  static_assert(!parse_dtype("f64"));
  static_assert(element_size(dtype::f16) == 2);
}

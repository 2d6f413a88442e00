#include "ltldiff/ltlf/trace.hpp"

#include <catch2/catch.hpp>

using namespace ltldiff::ltlf;

TEST_CASE("a trace stores one bit per proposition and step", "[ltlf][trace]") {
  const std::size_t T = GENERATE(1u, 63u, 64u, 65u, 200u);
  trace tr({"a", "b"}, T);
  CHECK(tr.length() == T);
  for (std::size_t t = 0; t < T; t += 3) tr.set(1, t);
  for (std::size_t t = 0; t < T; ++t) {
    CHECK_FALSE(tr.get(0, t));
    CHECK(tr.get(1, t) == (t % 3 == 0));
  }
  tr.set(1, 0, false);
  CHECK_FALSE(tr.get(1, 0));
  CHECK(tr.find("b") == 1u);
  CHECK_FALSE(tr.find("c"));
}

TEST_CASE("padding bits past the end stay zero", "[ltlf][trace]") {
  trace tr({"a"}, 70);
  for (std::size_t t = 0; t < 70; ++t) tr.set(0, t);
  CHECK(tr.row(0)[0] == ~std::uint64_t{0});
  CHECK(tr.row(0)[1] == detail::last_word_mask(70));
}

TEST_CASE("an empty trace or a bad proposition list is an error", "[ltlf][trace]") {
  CHECK_THROWS_WITH(trace({"a"}, 0), "trace: an empty trace has no verdict (need at least 1 step)");
  CHECK_THROWS_WITH(trace({"a", "a"}, 1), "trace: duplicate proposition 'a'");
  CHECK_THROWS_WITH(trace({""}, 1), "trace: empty proposition name");
  CHECK_THROWS_WITH(trace_batch({"a"}, {3, 0}),
                    "trace batch: trace 1 is empty (an empty trace has no verdict)");
}

TEST_CASE("a batch stores each lane's bits whatever its length", "[ltlf][trace]") {
  std::vector<std::size_t> lengths;
  for (std::size_t i = 0; i < 150; ++i) lengths.push_back(1 + (i * 37) % 90);
  trace_batch batch({"a", "b"}, lengths);
  REQUIRE(batch.size() == 150);
  for (std::size_t lane = 0; lane < 150; ++lane)
    for (std::size_t t = 0; t < lengths[lane]; ++t)
      if ((lane + t) % 4 == 0) batch.set(lane, 1, t);
  for (std::size_t lane = 0; lane < 150; ++lane) {
    CHECK(batch.length(lane) == lengths[lane]);
    for (std::size_t t = 0; t < lengths[lane]; ++t) {
      CHECK_FALSE(batch.get(lane, 0, t));
      CHECK(batch.get(lane, 1, t) == ((lane + t) % 4 == 0));
    }
  }
}

TEST_CASE("a batch copies traces that share a proposition list", "[ltlf][trace]") {
  trace x({"a", "b"}, 3), y({"a", "b"}, 5);
  x.set(0, 2);
  y.set(1, 4);
  const std::vector<trace> both{x, y};
  const trace_batch batch(both);
  CHECK(batch.get(0, 0, 2));
  CHECK(batch.get(1, 1, 4));
  CHECK_FALSE(batch.get(1, 0, 2));
  const std::vector<trace> mixed{x, trace({"b", "a"}, 2)};
  CHECK_THROWS_WITH(trace_batch(mixed),
                    "trace batch: trace 1 has propositions [b, a], trace 0 has [a, b]");
}

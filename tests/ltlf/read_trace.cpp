#include "ltldiff/ltlf/read_trace.hpp"

#include <cstdio>
#include <fstream>

#include <catch2/catch.hpp>

using namespace ltldiff::ltlf;

namespace {
// The trace as rows of 0/1, one string per step, for compact comparisons.
std::vector<std::string> rows(const trace& tr) {
  std::vector<std::string> out;
  for (std::size_t t = 0; t < tr.length(); ++t) {
    std::string r;
    for (std::size_t p = 0; p < tr.propositions().size(); ++p) r += tr.get(p, t) ? '1' : '0';
    out.push_back(r);
  }
  return out;
}
}  // namespace

TEST_CASE("CSV: header of names, rows of 0/1 or true/false", "[ltlf][read_trace]") {
  const trace tr = parse_trace_csv(
      "# pick meat\r\n"
      "p1, \"meat lifted\" ,p3\r\n"
      "0,0,0\r\n"
      "\r\n"
      "1,TRUE,false\n"
      "  true , 0 , 1  \n");
  CHECK(tr.propositions() == std::vector<std::string>{"p1", "meat lifted", "p3"});
  CHECK(rows(tr) == std::vector<std::string>{"000", "110", "101"});
  CHECK(parse_trace_csv("\"a \"\"q\"\"\"\n1").propositions()[0] == "a \"q\"");
}

TEST_CASE("CSV errors name source, line and column", "[ltlf][read_trace]") {
  CHECK_THROWS_WITH(parse_trace_csv("a,b\n0,1\n1,x\n", "t.csv"),
                    "t.csv:3:3: expected 0, 1, true or false for 'b', found 'x'");
  CHECK_THROWS_WITH(parse_trace_csv("a,b\n0\n", "t.csv"), "t.csv:2:2: expected 2 values, found 1");
  CHECK_THROWS_WITH(parse_trace_csv("a,b\n0,1,1\n", "t.csv"),
                    "t.csv:2:5: expected 2 values, found 3");
  CHECK_THROWS_WITH(parse_trace_csv("a,b,a\n", "t.csv"),
                    "t.csv:1:5: duplicate proposition 'a' (also column 1)");
  CHECK_THROWS_WITH(parse_trace_csv("a,,b\n", "t.csv"),
                    "t.csv:1:3: empty proposition name in the header");
  CHECK_THROWS_WITH(parse_trace_csv("a,b\n", "t.csv"),
                    "t.csv:2:1: no steps after the header (an empty trace has no verdict)");
  CHECK_THROWS_WITH(parse_trace_csv("", "t.csv"), "t.csv:1:1: missing header row");
  CHECK_THROWS_WITH(parse_trace_csv("# only\n\n", "t.csv"), "t.csv:1:1: missing header row");
  CHECK_THROWS_WITH(parse_trace_csv("\"a,b\n", "t.csv"), "t.csv:1:1: unterminated quoted field");
  CHECK_THROWS_WITH(parse_trace_csv("\"a\" x,b\n", "t.csv"),
                    "t.csv:1:5: expected ',' after a quoted field");
  CHECK_THROWS_AS(parse_trace_csv("a\n2\n"), ltldiff::trace_error);
}

TEST_CASE("a trace file that cannot be opened is an error naming it", "[ltlf][read_trace]") {
  CHECK_THROWS_WITH(read_trace_csv_file("/nonexistent/t.csv"),
                    "cannot open trace file '/nonexistent/t.csv': No such file or directory");
  CHECK_THROWS_WITH(read_trace_csv_file("/"), "cannot open trace file '/': Is a directory");
}

TEST_CASE("a trace file is read whole, past any buffer size", "[ltlf][read_trace]") {
  // 200,000 steps: larger than the reader's 64 kB chunk, so several reads are joined.
  const std::string path = "ltldiff_read_trace_test.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << "a,b\n";
    for (int t = 0; t < 200000; ++t) out << (t % 3 == 0 ? "1,0\n" : "0,1\n");
  }
  const trace tr = read_trace_csv_file(path);
  std::remove(path.c_str());
  REQUIRE(tr.length() == 200000);
  CHECK(tr.get(0, 199998));
  CHECK(tr.get(1, 199999));
  CHECK_FALSE(tr.get(0, 199999));
}

TEST_CASE("compact notation: ';' between steps, ',' between true atoms", "[ltlf][read_trace]") {
  const trace tr = parse_trace_string("a,b;;c");
  CHECK(tr.propositions() == std::vector<std::string>{"a", "b", "c"});
  CHECK(rows(tr) == std::vector<std::string>{"110", "000", "001"});
  CHECK(rows(parse_trace_string(" { a } ; {} ; \"x y\" ")) ==
        std::vector<std::string>{"10", "00", "01"});
  CHECK(rows(parse_trace_string("{}")) == std::vector<std::string>{""});
  CHECK(rows(parse_trace_string(";")) == std::vector<std::string>{"", ""});
  const trace fixed = parse_trace_string("b;a", {"a", "b", "c"});
  CHECK(rows(fixed) == std::vector<std::string>{"010", "100"});
  CHECK(rows(parse_trace_string("isUp;door_2Open", {})) == std::vector<std::string>{"10", "01"});
}

TEST_CASE("compact notation over given propositions: the alphabet is the union",
          "[ltlf][read_trace]") {
  // A run may carry signals the formula does not read; the given ones exist even unnamed.
  const trace tr = parse_trace_string("a;x,b", {"b", "c"});
  CHECK(tr.propositions() == std::vector<std::string>{"b", "c", "a", "x"});
  CHECK(rows(tr) == std::vector<std::string>{"0010", "1001"});
  CHECK(parse_trace_string("a", {}).propositions() == std::vector<std::string>{"a"});
  CHECK_THROWS_WITH(parse_trace_string("a", {"b", "b"}), "trace: duplicate proposition 'b'");
}

TEST_CASE("quoted names read as in formulas", "[ltlf][read_trace]") {
  CHECK(parse_trace_string(R"("say \"hi\" \\ bye")").propositions()[0] == R"(say "hi" \ bye)");
  CHECK(parse_trace_string("\"two\nlines\";b").propositions()[0] == "two\nlines");
  CHECK_THROWS_WITH(
      parse_trace_string(R"(b;"a\q")"),
      R"(<trace>:1:5: unknown escape in quoted proposition (only \" and \\ are allowed))");
  CHECK_THROWS_WITH(parse_trace_string("\"\""), "<trace>:1:1: empty quoted proposition");
  // Line and column count from the last line break before the place, inside quotes too.
  CHECK_THROWS_WITH(parse_trace_string("\"a\nb\" c"),
                    "<trace>:2:4: expected ',' or ';', found character 'c'");
}

TEST_CASE("compact notation errors name line and column", "[ltlf][read_trace]") {
  CHECK_THROWS_WITH(parse_trace_string(""),
                    "<trace>:1:1: empty trace (an empty trace has no verdict)");
  CHECK_THROWS_WITH(parse_trace_string("  \n "),
                    "<trace>:2:2: empty trace (an empty trace has no verdict)");
  CHECK_THROWS_WITH(parse_trace_string("a,;b"), "<trace>:1:3: expected a proposition after ','");
  CHECK_THROWS_WITH(parse_trace_string("a;B"),
                    "<trace>:1:3: expected a proposition name, found character 'B'");
  CHECK_THROWS_WITH(parse_trace_string("a b"),
                    "<trace>:1:3: expected ',' or ';', found character 'b'");
  CHECK_THROWS_WITH(parse_trace_string("{a;b"), "<trace>:1:3: expected '}'");
  CHECK_THROWS_WITH(parse_trace_string("a}"), "<trace>:1:2: unmatched '}'");
  CHECK_THROWS_WITH(parse_trace_string("a;false"),
                    "<trace>:1:3: 'false' is a constant; write "
                    "\"false\" for a proposition of that name");
  CHECK(parse_trace_string("\"true\"").propositions()[0] == "true");
  CHECK_THROWS_WITH(parse_trace_string("\"ab"), "<trace>:1:1: unterminated quoted proposition");
  CHECK_THROWS_WITH(parse_trace_string("a;\nb,%", {"a", "b", "p1"}),
                    "<trace>:2:3: expected a proposition name, found character '%'");
}

TEST_CASE("to_string(trace) reads back as the same trace", "[ltlf][read_trace]") {
  const trace tr = parse_trace_string("a,\"x \\\" y\";;b,a;{}", {"a", "b", "x \" y"});
  CHECK(to_string(tr) == "{a,\"x \\\" y\"};{};{a,b};{}");
  CHECK(parse_trace_string(to_string(tr), tr.propositions()) == tr);
}

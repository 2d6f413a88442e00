#include "ltldiff/ltlf/parse.hpp"

#include <catch2/catch.hpp>

#include "ltldiff/ltlf/print.hpp"

using namespace ltldiff::ltlf;

namespace {
// The parse printed with full parentheses: shows exactly how the input grouped.
std::string grouped(std::string_view text) {
  formula_store s;
  return to_string(s, parse(s, text), {.full_parens = true});
}
}  // namespace

TEST_CASE("operators bind as the precedence table says", "[ltlf][parse]") {
  CHECK(grouped("a | b & c") == "a | (b & c)");
  CHECK(grouped("a & b | c") == "(a & b) | c");
  CHECK(grouped("a -> b | c") == "a -> (b | c)");
  CHECK(grouped("a <-> b -> c") == "a <-> (b -> c)");
  CHECK(grouped("a U b & c") == "(a U b) & c");
  CHECK(grouped("!a U b") == "(!a) U b");
  CHECK(grouped("F a U b") == "(F a) U b");
  CHECK(grouped("X a & b") == "(X a) & b");
  CHECK(grouped("!(a U b)") == "!(a U b)");
}

TEST_CASE("associativity: U R W and -> group right, & | <-> group left", "[ltlf][parse]") {
  CHECK(grouped("a U b U c") == "a U (b U c)");
  CHECK(grouped("a U b R c W d") == "a U (b R (c W d))");
  CHECK(grouped("a -> b -> c") == "a -> (b -> c)");
  CHECK(grouped("a & b & c") == "(a & b) & c");
  CHECK(grouped("a | b | c") == "(a | b) | c");
  CHECK(grouped("a <-> b <-> c") == "(a <-> b) <-> c");
}

TEST_CASE("alternative spellings read as the canonical operators", "[ltlf][parse]") {
  formula_store s;
  CHECK(parse(s, "~a") == parse(s, "!a"));
  CHECK(parse(s, "a && b") == parse(s, "a & b"));
  CHECK(parse(s, "a || b") == parse(s, "a | b"));
  CHECK(parse(s, "a => b") == parse(s, "a -> b"));
  CHECK(parse(s, "a <=> b") == parse(s, "a <-> b"));
  CHECK(parse(s, "N a") == parse(s, "WX a"));
  CHECK(parse(s, "WX a").is(op::weak_next));
  CHECK(parse(s, "a W X b") == s.make(op::weak_until, s.atom("a"), s.make(op::next, s.atom("b"))));
}

TEST_CASE("a word that starts lowercase is one atom, camelCase and operator letters included",
          "[ltlf][parse]") {
  formula_store s;
  CHECK(s.atom_name(parse(s, "isUp")) == "isUp");
  CHECK(s.atom_name(parse(s, "isWet")) == "isWet");
  CHECK(s.atom_name(parse(s, "aUb")) == "aUb");
  CHECK(s.atom_name(parse(s, "doorOpen")) == "doorOpen");
  CHECK(s.atom_name(parse(s, "meat_grasped_2")) == "meat_grasped_2");
  CHECK(s.atom_name(parse(s, "_xFGU")) == "_xFGU");
  CHECK(parse(s, "p1Uq").is(op::atom));
  CHECK(parse(s, "p1 U q") == s.make(op::until, s.atom("p1"), s.atom("q")));
  CHECK(parse(s, "isUp U isWet") == s.make(op::until, s.atom("isUp"), s.atom("isWet")));
  CHECK(parse(s, "trueValue").is(op::atom));
}

TEST_CASE("a word that starts uppercase is unary operator letters and an optional atom",
          "[ltlf][parse]") {
  formula_store s;
  CHECK(parse(s, "GFp") == parse(s, "G(F(p))"));
  CHECK(parse(s, "Fp2") == parse(s, "F(p2)"));
  CHECK(parse(s, "XFa") == parse(s, "X(F(a))"));
  CHECK(parse(s, "WXp") == parse(s, "WX p"));
  CHECK(parse(s, "XWXa") == parse(s, "X WX a"));
  CHECK(parse(s, "NGa") == parse(s, "WX G a"));
  CHECK(parse(s, "GFisUp") == parse(s, "G F isUp"));
  CHECK(parse(s, "Ftrue") == parse(s, "F true"));
  CHECK(parse(s, "FG(a)") == parse(s, "F G a"));
  CHECK(parse(s, "G(p1->XFp2)") == parse(s, "G(p1 -> X(F p2))"));
  // U, R and W are the binary operators as words of their own.
  CHECK(parse(s, "a U b") == s.make(op::until, s.atom("a"), s.atom("b")));
  CHECK(parse(s, "a R(b)") == s.make(op::release, s.atom("a"), s.atom("b")));
  CHECK(parse(s, "a W!b") == s.make(op::weak_until, s.atom("a"), s.make(op::not_, s.atom("b"))));
}

TEST_CASE("atoms are lowercase identifiers or quoted strings", "[ltlf][parse]") {
  formula_store s;
  const formula q = parse(s, "\"meat grasped\" U _x9");
  CHECK(s.atom_name(q[0]) == "meat grasped");
  CHECK(s.atom_name(q[1]) == "_x9");
  CHECK(s.atom_name(parse(s, R"("say \"hi\" \\ bye")")) == R"(say "hi" \ bye)");
  CHECK(parse(s, "\"true\"").is(op::atom));
  CHECK(parse(s, "true").is(op::true_));
  CHECK(parse(s, "false").is(op::false_));
  CHECK(parse(s, " \t\n a \r\n") == s.atom("a"));
}

TEST_CASE("errors carry the byte offset and a caret line", "[ltlf][parse]") {
  formula_store s;
  const auto message = [&](std::string_view text) -> std::string {
    try {
      (void)parse(s, text);
    } catch (const ltldiff::parse_error& e) {
      return e.what();
    }
    return "no error";
  };
  CHECK(message("G(a -> (b U c)") ==
        "ltlf parse error at byte 14: expected ')' to close the '(' at byte 1, found end of "
        "input\n  G(a -> (b U c)\n                ^");
  CHECK(message("a b") ==
        "ltlf parse error at byte 2: expected an operator or ')', found proposition 'b'\n"
        "  a b\n    ^");
  CHECK(message("") ==
        "ltlf parse error at byte 0: expected a formula, found end of input\n"
        "  \n  ^");
  CHECK(message("a & ) b") ==
        "ltlf parse error at byte 4: expected a formula, found ')'\n  a & ) b\n      ^");
  CHECK(message("a)") == "ltlf parse error at byte 1: unmatched ')'\n  a)\n   ^");
  CHECK(message("M a") == "ltlf parse error at byte 0: unknown operator 'M'\n  M a\n  ^");
  CHECK(message("FQa") == "ltlf parse error at byte 1: unknown operator 'Q'\n  FQa\n   ^");
  CHECK(message("XU a") ==
        "ltlf parse error at byte 1: binary operator 'U' must stand apart "
        "from the letters next to it\n  XU a\n   ^");
  CHECK(message("a UX b") ==
        "ltlf parse error at byte 2: binary operator 'U' must stand apart "
        "from the letters next to it\n  a UX b\n    ^");
  CHECK(message("F2") == "ltlf parse error at byte 1: unexpected character '2'\n  F2\n   ^");
  CHECK(message("aU(b)") ==
        "ltlf parse error at byte 2: expected an operator or ')', found '('\n  aU(b)\n    ^");
  CHECK(message(R"("a\q")") ==
        "ltlf parse error at byte 2: unknown escape in quoted proposition "
        "(only \\\" and \\\\ are allowed)\n  \"a\\q\"\n    ^");
  CHECK(message("a @ b") == "ltlf parse error at byte 2: unexpected character '@'\n  a @ b\n    ^");
  CHECK(message("F \"meat") ==
        "ltlf parse error at byte 2: unterminated quoted proposition\n  F \"meat\n    ^");
  CHECK(message("F \"\"") ==
        "ltlf parse error at byte 2: empty quoted proposition\n  F \"\"\n    ^");
  CHECK(message("a U\n  1") ==
        "ltlf parse error at byte 6: unexpected character '1'\n    1\n    ^");
  CHECK(message("p\xC3\xA9") ==
        "ltlf parse error at byte 1: unexpected byte 0xC3\n  p\xC3\xA9\n   ^");
  CHECK(message("\"\xC3\xA9\" ! b") ==
        "ltlf parse error at byte 5: expected an operator or ')', found '!'\n"
        "  \"\xC3\xA9\" ! b\n      ^");
}

TEST_CASE("parse_error is an ltldiff::error and knows its offset", "[ltlf][parse]") {
  formula_store s;
  try {
    (void)parse(s, "F (a |");
    FAIL("no exception");
  } catch (const ltldiff::error& e) {
    const auto* pe = dynamic_cast<const ltldiff::parse_error*>(&e);
    REQUIRE(pe != nullptr);
    CHECK(pe->byte() == 6);
  }
}

TEST_CASE("very long lines are shown as a window around the error", "[ltlf][parse]") {
  formula_store s;
  std::string text;
  for (int i = 0; i < 200; ++i) text += "a & ";
  text += "& b";
  try {
    (void)parse(s, text);
    FAIL("no exception");
  } catch (const ltldiff::parse_error& e) {
    CHECK(e.byte() == 800);
    const std::string w = e.what();
    CHECK(w.find("\n  ...") != std::string::npos);
    CHECK(w.size() < 300);
    // The caret sits under the offending '&'.
    const std::string line = w.substr(w.find('\n') + 1, w.rfind('\n') - w.find('\n') - 1);
    const std::string caret = w.substr(w.rfind('\n') + 1);
    CHECK(line[caret.size() - 1] == '&');
  }
}

TEST_CASE("nesting 100,000 deep parses without recursion", "[ltlf][parse]") {
  formula_store s;
  constexpr std::size_t depth = 100'000;
  SECTION("parentheses") {
    const std::string text = std::string(depth, '(') + "a" + std::string(depth, ')');
    CHECK(parse(s, text) == s.atom("a"));
    CHECK_THROWS_AS(parse(s, std::string(depth, '(') + "a"), ltldiff::parse_error);
  }
  SECTION("unary chains") {
    std::string text;
    for (std::size_t i = 0; i < depth; ++i) text += "X !";
    const formula f = parse(s, text + "a");
    CHECK(f.depth() == 2 * depth + 1);
    CHECK(parse(s, to_string(s, f)) == f);
  }
  SECTION("right-nested binary operators") {
    std::string text;
    for (std::size_t i = 0; i < depth; ++i) text += "a U ";
    const formula f = parse(s, text + "b");
    CHECK(f.depth() == depth + 1);
    CHECK(parse(s, to_string(s, f, {.full_parens = true})) == f);
  }
}

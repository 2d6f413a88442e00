// ltldiff/ltlf/detail/lexer.hpp — tokens of the LTLf surface syntax (see docs/ltlf.md).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "ltldiff/error.hpp"
#include "ltldiff/ltlf/op.hpp"

namespace ltldiff::ltlf::detail {

enum class tok : unsigned char { end, lparen, rparen, unary, binary, constant, atom };

struct token {
  tok kind;
  op oper;            // for unary, binary, constant
  std::size_t begin;  // byte offset in the input
  std::size_t end;
  std::string name;   // for atoms: the unquoted, unescaped name
};

[[nodiscard]] constexpr bool is_atom_start(char c) noexcept {
  return (c >= 'a' && c <= 'z') || c == '_';
}
[[nodiscard]] constexpr bool is_atom_char(char c) noexcept {
  return is_atom_start(c) || (c >= '0' && c <= '9');
}

// True when `name` can be written bare (without quotes) and reads back as the same atom.
[[nodiscard]] inline bool is_bare_atom(std::string_view name) noexcept {
  if (name.empty() || !is_atom_start(name[0]) || name == "true" || name == "false") return false;
  for (char c : name)
    if (!is_atom_char(c)) return false;
  return true;
}

// Appends `name` as the parser reads it back: bare when possible, else quoted and escaped.
inline void append_atom(std::string& out, std::string_view name) {
  if (is_bare_atom(name)) {
    out += name;
    return;
  }
  out += '"';
  for (char c : name) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
}

[[nodiscard]] inline std::string describe_byte(unsigned char c) {
  if (c >= 0x20 && c < 0x7F) return std::string("character '") + static_cast<char>(c) + "'";
  constexpr char hex[] = "0123456789ABCDEF";
  return std::string("byte 0x") + hex[c >> 4] + hex[c & 15];
}

// Splits the whole input into tokens. Operator letters glued to each other or to an atom
// read as Spot does: "GFp2" is G, F, p2 ("WX" inside such a run is weak next).
[[nodiscard]] inline std::vector<token> tokenize(std::string_view in) {
  std::vector<token> out;
  std::size_t i = 0;
  const auto fail = [&](std::size_t at, std::string_view why) {
    throw parse_error::create(in, at, why);
  };
  const auto sym = [&](tok k, op o, std::size_t len) {
    out.push_back(token{k, o, i, i + len, {}});
    i += len;
  };
  while (i < in.size()) {
    const char c = in[i];
    const std::string_view rest = in.substr(i);
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++i;
    } else if (c == '(') {
      sym(tok::lparen, op::true_, 1);
    } else if (c == ')') {
      sym(tok::rparen, op::true_, 1);
    } else if (c == '!' || c == '~') {
      sym(tok::unary, op::not_, 1);
    } else if (c == '&') {
      sym(tok::binary, op::and_, rest.starts_with("&&") ? 2 : 1);
    } else if (c == '|') {
      sym(tok::binary, op::or_, rest.starts_with("||") ? 2 : 1);
    } else if (rest.starts_with("->") || rest.starts_with("=>")) {
      sym(tok::binary, op::implies, 2);
    } else if (rest.starts_with("<->") || rest.starts_with("<=>")) {
      sym(tok::binary, op::equiv, 3);
    } else if (c >= 'A' && c <= 'Z') {
      switch (c) {
        case 'F': sym(tok::unary, op::eventually, 1); break;
        case 'G': sym(tok::unary, op::always, 1); break;
        case 'X': sym(tok::unary, op::next, 1); break;
        case 'N': sym(tok::unary, op::weak_next, 1); break;
        case 'U': sym(tok::binary, op::until, 1); break;
        case 'R': sym(tok::binary, op::release, 1); break;
        case 'W':
          if (rest.starts_with("WX")) sym(tok::unary, op::weak_next, 2);
          else sym(tok::binary, op::weak_until, 1);
          break;
        default: fail(i, std::string("unknown operator '") + c + "'");
      }
    } else if (is_atom_start(c)) {
      std::size_t j = i + 1;
      while (j < in.size() && is_atom_char(in[j])) ++j;
      const std::string_view word = in.substr(i, j - i);
      if (word == "true" || word == "false")
        out.push_back(token{tok::constant, word == "true" ? op::true_ : op::false_, i, j, {}});
      else
        out.push_back(token{tok::atom, op::atom, i, j, std::string(word)});
      i = j;
    } else if (c == '"') {
      std::string name;
      std::size_t j = i + 1;
      for (;; ++j) {
        if (j >= in.size()) fail(i, "unterminated quoted proposition");
        if (in[j] == '"') break;
        if (in[j] == '\\') {
          if (j + 1 >= in.size()) fail(i, "unterminated quoted proposition");
          if (in[j + 1] != '"' && in[j + 1] != '\\')
            fail(j, "unknown escape in quoted proposition (only \\\" and \\\\ are allowed)");
          ++j;
        }
        name += in[j];
      }
      if (name.empty()) fail(i, "empty quoted proposition");
      out.push_back(token{tok::atom, op::atom, i, j + 1, std::move(name)});
      i = j + 1;
    } else {
      fail(i, "unexpected " + describe_byte(static_cast<unsigned char>(c)));
    }
  }
  out.push_back(token{tok::end, op::true_, in.size(), in.size(), {}});
  return out;
}

}  // namespace ltldiff::ltlf::detail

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
  std::string name;  // for atoms: the unquoted, unescaped name
};

// Bare atoms (docs/ltlf.md, "Propositions"): a word that starts with a lowercase letter or '_'
// and runs over letters of either case, digits and '_' — `isUp`, `aUb`, `p1Uq` are one atom each.
[[nodiscard]] constexpr bool is_atom_start(char c) noexcept {
  return (c >= 'a' && c <= 'z') || c == '_';
}
[[nodiscard]] constexpr bool is_upper(char c) noexcept {
  return c >= 'A' && c <= 'Z';
}
[[nodiscard]] constexpr bool is_word_char(char c) noexcept {
  return is_atom_start(c) || is_upper(c) || (c >= '0' && c <= '9');
}

// End of the bare atom that starts at `at` (is_atom_start(in[at])).
[[nodiscard]] constexpr std::size_t bare_atom_end(std::string_view in, std::size_t at) noexcept {
  std::size_t j = at + 1;
  while (j < in.size() && is_word_char(in[j])) ++j;
  return j;
}

// `true` and `false` are constants wherever a bare atom could stand (formulas and traces).
[[nodiscard]] constexpr bool is_constant_word(std::string_view word) noexcept {
  return word == "true" || word == "false";
}

// True when `name` can be written bare (without quotes) and reads back as the same atom.
[[nodiscard]] constexpr bool is_bare_atom(std::string_view name) noexcept {
  return !name.empty() && is_atom_start(name[0]) && bare_atom_end(name, 0) == name.size() &&
         !is_constant_word(name);
}

// A double-quoted name, the one reader for formulas and traces: `\"` and `\\` are the only
// escapes; the name may not be empty. On failure `error` says why and `error_at` where.
struct quoted_name {
  std::string name;
  std::size_t end = 0;  // one past the closing quote
  std::string_view error;
  std::size_t error_at = 0;
};

[[nodiscard]] inline quoted_name read_quoted_name(std::string_view in, std::size_t at) {
  quoted_name q;
  const auto fail = [&](std::size_t where, std::string_view why) {
    q.error = why;
    q.error_at = where;
    return q;
  };
  for (std::size_t j = at + 1;; ++j) {
    if (j >= in.size()) return fail(at, "unterminated quoted proposition");
    if (in[j] == '"') {
      if (q.name.empty()) return fail(at, "empty quoted proposition");
      q.end = j + 1;
      return q;
    }
    if (in[j] == '\\') {
      if (j + 1 >= in.size()) return fail(at, "unterminated quoted proposition");
      if (in[j + 1] != '"' && in[j + 1] != '\\')
        return fail(j, "unknown escape in quoted proposition (only \\\" and \\\\ are allowed)");
      ++j;
    }
    q.name += in[j];
  }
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

// Splits the whole input into tokens. A word that starts with an uppercase letter is a run of
// unary operator letters (X, WX, N, F, G) and an optional atom: "GFp2" is G, F, p2, "WXa" is
// WX, a. U, R and W are the binary operators only as words of their own.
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
  const auto read_atom = [&] {
    const std::size_t j = bare_atom_end(in, i);
    const std::string_view word = in.substr(i, j - i);
    if (is_constant_word(word))
      out.push_back(token{tok::constant, word == "true" ? op::true_ : op::false_, i, j, {}});
    else
      out.push_back(token{tok::atom, op::atom, i, j, std::string(word)});
    i = j;
  };
  const auto read_operator_word = [&] {
    const std::size_t word_begin = i;
    while (i < in.size()) {
      const char c = in[i];
      const bool alone = i == word_begin && (i + 1 == in.size() || !is_word_char(in[i + 1]));
      if (is_atom_start(c)) return read_atom();
      if (c == 'W' && i + 1 < in.size() && in[i + 1] == 'X') {
        sym(tok::unary, op::weak_next, 2);
        continue;
      }
      switch (c) {
        case 'X':
          sym(tok::unary, op::next, 1);
          continue;
        case 'N':
          sym(tok::unary, op::weak_next, 1);
          continue;
        case 'F':
          sym(tok::unary, op::eventually, 1);
          continue;
        case 'G':
          sym(tok::unary, op::always, 1);
          continue;
        case 'U':
        case 'R':
        case 'W':
          if (!alone)
            fail(i, std::string("binary operator '") + c +
                        "' must stand apart from the letters next to it");
          sym(tok::binary, c == 'U' ? op::until : c == 'R' ? op::release : op::weak_until, 1);
          return;
        default:
          if (is_upper(c)) fail(i, std::string("unknown operator '") + c + "'");
          return;  // a digit or a non-word character: the main loop reports or reads it
      }
    }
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
    } else if (is_upper(c)) {
      read_operator_word();
    } else if (is_atom_start(c)) {
      read_atom();
    } else if (c == '"') {
      quoted_name q = read_quoted_name(in, i);
      if (!q.error.empty()) fail(q.error_at, q.error);
      out.push_back(token{tok::atom, op::atom, i, q.end, std::move(q.name)});
      i = q.end;
    } else {
      fail(i, "unexpected " + describe_byte(static_cast<unsigned char>(c)));
    }
  }
  out.push_back(token{tok::end, op::true_, in.size(), in.size(), {}});
  return out;
}

}  // namespace ltldiff::ltlf::detail

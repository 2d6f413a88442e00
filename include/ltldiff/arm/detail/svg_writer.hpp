// ltldiff/arm/detail/svg_writer.hpp — the text side of the arm world's SVG renderer:
// locale-independent numbers, XML escaping, attributes and point lists.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace ltldiff::arm::detail {

// Appends x with two decimals ("12.35", "-0.50"). std::to_chars ignores the locale, unlike
// iostreams and printf, so a German locale still writes a point. Rounding to zero from below
// prints "0.00", not "-0.00". A non-finite x (callers filter them out first) prints "0".
inline void append_number(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += '0';
    return;
  }
  // The longest fixed form of a finite double: 309 integer digits, sign, point, two decimals.
  char buffer[320];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::fixed, 2);
  const std::string_view text(buffer, static_cast<std::size_t>(result.ptr - buffer));
  out += text == "-0.00" ? std::string_view("0.00") : text;
}

[[nodiscard]] inline std::string number(double x) {
  std::string s;
  append_number(s, x);
  return s;
}

// Text or an attribute value made safe for XML. Control characters other than tab, newline and
// carriage return are not allowed in XML 1.0 at all, so they become spaces.
inline void append_escaped(std::string& out, std::string_view text) {
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out +=
            (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') ? ' ' : c;
    }
  }
}

[[nodiscard]] inline std::string escape_xml(std::string_view text) {
  std::string s;
  append_escaped(s, text);
  return s;
}

//  name="value", with a leading space; the value is escaped.
inline void attribute(std::string& out, std::string_view name, std::string_view value) {
  out += ' ';
  out += name;
  out += "=\"";
  append_escaped(out, value);
  out += '"';
}
inline void attribute(std::string& out, std::string_view name, double value) {
  out += ' ';
  out += name;
  out += "=\"";
  append_number(out, value);
  out += '"';
}

// An SVG points list, "x,y x,y ...", in pixels.
inline void append_points(std::string& out, const std::vector<Eigen::Vector2d>& points) {
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (k > 0) out += ' ';
    append_number(out, points[k].x());
    out += ',';
    append_number(out, points[k].y());
  }
}

}  // namespace ltldiff::arm::detail

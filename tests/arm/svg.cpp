#include "ltldiff/arm/svg.hpp"

#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <catch2/catch.hpp>

using namespace ltldiff::arm;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

// One arm at rest facing +x, its TCP above the origin; a 4 cm cube at the origin; one goal.
world small_world(std::string object_name = "cubeA", std::string goal_name = "goal") {
  return world(scene{
      {arm_base{-0.615, 0, 0, panda_rest_pose()}},
      {object_spec{
          std::move(object_name), {shape::box(0.04, 0.04, 0.04)}, frame<>::offset(0, 0, 0.02)}},
      {goal_disc{std::move(goal_name), {0.1, 0.1}, 0.1}}});
}

std::size_t count(std::string_view text, std::string_view what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string_view::npos;
       at = text.find(what, at + what.size()))
    ++n;
  return n;
}

// The group of one view: from its opening tag to the next view's (or the document's end).
std::string_view view_group(std::string_view svg, std::string_view id) {
  const std::size_t begin = svg.find("<g id=\"" + std::string(id) + "\"");
  if (begin == std::string_view::npos) return {};
  const std::size_t end = svg.find("<g id=", begin + 1);
  return svg.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin);
}

// The pixel points of the first `points="..."` after the first occurrence of `marker`.
std::vector<Vector2d> points_after(std::string_view text, std::string_view marker) {
  const std::size_t at = text.find(marker);
  REQUIRE(at != std::string_view::npos);
  const std::size_t begin = text.find("points=\"", at) + 8;
  const std::size_t end = text.find('"', begin);
  const std::string list(text.substr(begin, end - begin));
  std::vector<Vector2d> points;
  const char* p = list.c_str();
  while (*p != '\0') {
    char* next = nullptr;
    const double x = std::strtod(p, &next);
    REQUIRE(*next == ',');
    const double y = std::strtod(next + 1, &next);
    points.emplace_back(x, y);
    p = next;
    while (*p == ' ') ++p;
  }
  return points;
}

double width_of(std::string_view svg) {
  const std::size_t at = svg.find("width=\"") + 7;
  return std::strtod(std::string(svg.substr(at, 16)).c_str(), nullptr);
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

TEST_CASE("render_svg writes one svg element with a group per view", "[arm][svg]") {
  const world w = small_world();
  const std::string svg = render_svg(w);
  CHECK(trimmed(svg).starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  CHECK(trimmed(svg).ends_with("</svg>"));
  CHECK(count(svg, "<svg") == 1);
  CHECK(count(svg, "<g id=\"top\"") == 1);
  CHECK(count(svg, "<g id=\"side\"") == 1);
  CHECK(svg.find("top view (x right, y up)") != std::string::npos);
  CHECK(svg.find("side view (x right, z up)") != std::string::npos);
  CHECK(svg.find("viewBox=\"0 0 ") != std::string::npos);

  SECTION("the top view comes first, the side view to its right") {
    CHECK(svg.find("<g id=\"top\"") < svg.find("<g id=\"side\""));
    const auto views = detail::layout(w, {}, {});
    REQUIRE(views.size() == 2);
    CHECK(views[1].transform.left > views[0].transform.left + views[0].transform.width());
  }
  SECTION("a switched-off view is left out") {
    svg_options top_only;
    top_only.side_view = false;
    const std::string one = render_svg(w, {}, top_only);
    CHECK(count(one, "<g id=\"top\"") == 1);
    CHECK(count(one, "<g id=") == 1);
    svg_options side_only;
    side_only.top_view = false;
    const std::string other = render_svg(w, {}, side_only);
    CHECK(count(other, "<g id=\"side\"") == 1);
    CHECK(count(other, "<g id=") == 1);
  }
}

TEST_CASE("render_svg names the objects and goals, escaped for XML", "[arm][svg]") {
  const std::string svg = render_svg(small_world());
  CHECK(svg.find(">cubeA<") != std::string::npos);
  CHECK(svg.find(">goal<") != std::string::npos);
  CHECK(svg.find(">panda-0<") != std::string::npos);

  const std::string odd = render_svg(small_world("a<&>\"'b", "g<1>"));
  CHECK(odd.find("a&lt;&amp;&gt;&quot;&apos;b") != std::string::npos);
  CHECK(odd.find("g&lt;1&gt;") != std::string::npos);
  CHECK(odd.find("a<&") == std::string::npos);
  CHECK(odd.find("g<1") == std::string::npos);
  CHECK(detail::escape_xml("x\x01y") == "x y");
}

TEST_CASE("render_svg draws each arm as a line through base, links, flange and TCP", "[arm][svg]") {
  const world w = small_world();
  const std::string svg = render_svg(w);
  const std::string_view top = view_group(svg, "top");
  CHECK(points_after(top, "class=\"links\"").size() == 10);
  CHECK(points_after(view_group(svg, "side"), "class=\"links\"").size() == 10);
  // The hand and both fingers.
  CHECK(count(top, "class=\"gripper\"") == 3);

  SECTION("the line starts at the base and ends at the TCP") {
    const detail::view_transform t = detail::layout(w, {}, {})[0].transform;
    const std::vector<Vector2d> px = points_after(top, "class=\"links\"");
    const Vector2d base = t.to_world(px.front()), tcp = t.to_world(px.back());
    const double tolerance = 1 / t.scale;  // 1 px
    CHECK(base.x() == Approx(-0.615).margin(tolerance));
    CHECK(base.y() == Approx(0).margin(tolerance));
    CHECK(tcp.x() == Approx(w.arm(0).tcp.translation.x()).margin(tolerance));
    CHECK(tcp.y() == Approx(w.arm(0).tcp.translation.y()).margin(tolerance));
  }
}

TEST_CASE("render_svg draws a TCP path per agent and skips points that are not finite",
          "[arm][svg]") {
  const world w = small_world();
  const std::vector<std::vector<Vector3d>> paths{
      {Vector3d(0, 0, 0.3), Vector3d(0.05, 0.02, 0.2), Vector3d(0.1, 0.1, 0.1)}};
  const std::string svg = render_svg(w, paths);
  CHECK(points_after(view_group(svg, "top"), "class=\"tcp-path\"").size() == 3);
  CHECK(points_after(view_group(svg, "side"), "class=\"tcp-path\"").size() == 3);
  CHECK(count(svg, "class=\"start\"") == 2);
  CHECK(count(svg, "class=\"end\"") == 2);

  SECTION("a NaN or infinite point is left out, never written") {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    constexpr double inf = std::numeric_limits<double>::infinity();
    const std::vector<std::vector<Vector3d>> bad{{Vector3d(0, 0, 0.3), Vector3d(nan, 0, 0.2),
                                                  Vector3d(0, inf, 0.2), Vector3d(0.1, 0.1, 0.1)}};
    const std::string s = render_svg(w, bad);
    CHECK(points_after(view_group(s, "top"), "class=\"tcp-path\"").size() == 2);
    CHECK(s.find("nan") == std::string::npos);
    CHECK(s.find("inf") == std::string::npos);
    // The bad points do not stretch the view either.
    CHECK(width_of(s) ==
          width_of(render_svg(w, std::vector<std::vector<Vector3d>>{
                                     {Vector3d(0, 0, 0.3), Vector3d(0.1, 0.1, 0.1)}})));
  }
  SECTION("fewer paths than arms, or empty ones, are fine") {
    const std::vector<std::vector<Vector3d>> none{{}};
    CHECK(render_svg(w, none).find("tcp-path") == std::string::npos);
  }
}

TEST_CASE("render_svg is deterministic", "[arm][svg]") {
  const std::vector<std::vector<Vector3d>> paths{{Vector3d(0, 0, 0.3), Vector3d(0.1, 0.1, 0.1)}};
  CHECK(render_svg(small_world(), paths) == render_svg(small_world(), paths));
}

TEST_CASE("render_svg places the cube where it is in the top view", "[arm][svg]") {
  const world w = small_world();
  const std::string svg = render_svg(w);
  const std::vector<detail::view> views = detail::layout(w, {}, {});
  REQUIRE(views[0].kind == detail::view_kind::top);
  const detail::view_transform& t = views[0].transform;
  const std::vector<Vector2d> px = points_after(view_group(svg, "top"), "class=\"object\"");
  REQUIRE(px.size() == 4);
  const double tolerance = 1 / t.scale;  // 1 px in metres
  for (const Vector2d& p : px) {
    const Vector2d xy = t.to_world(p);
    CHECK(std::abs(xy.x()) == Approx(0.02).margin(tolerance));
    CHECK(std::abs(xy.y()) == Approx(0.02).margin(tolerance));
  }
  SECTION("and +y is up: the cube's vertex with the larger y has the smaller pixel row") {
    CHECK(t.to_pixels(Vector2d(0, 0.02)).y() < t.to_pixels(Vector2d(0, -0.02)).y());
  }
}

TEST_CASE("render_svg's views fit the content plus the margin", "[arm][svg]") {
  const world w = small_world();
  const detail::view_transform top = detail::layout(w, {}, {})[0].transform;
  // Base at x = −0.615 with the link's round cap not counted; the goal disc reaches x = 0.2.
  CHECK(top.u_min == Approx(-0.715).margin(1e-9));
  CHECK(top.u_max == Approx(0.3).margin(1e-9));
  CHECK(top.v_max == Approx(0.3).margin(1e-9));
}

TEST_CASE("render_svg's image grows with pixels_per_metre", "[arm][svg]") {
  const world w = small_world();
  svg_options small, large;
  small.pixels_per_metre = 200;
  large.pixels_per_metre = 800;
  CHECK(width_of(render_svg(w, {}, large)) > width_of(render_svg(w, {}, small)));
  svg_options bad;
  bad.pixels_per_metre = 0;
  CHECK_THROWS_AS(render_svg(w, {}, bad), ltldiff::error);
  CHECK_THROWS_WITH(render_svg(w, {}, bad),
                    "ltldiff::arm::render_svg: pixels_per_metre must be finite and > 0");
  bad = {};
  bad.margin = -1;
  CHECK_THROWS_WITH(render_svg(w, {}, bad),
                    "ltldiff::arm::render_svg: margin must be finite and >= 0");
}

TEST_CASE("the SVG writer's numbers have two decimals and no negative zero", "[arm][svg]") {
  CHECK(detail::number(12.346) == "12.35");
  CHECK(detail::number(-0.5) == "-0.50");
  CHECK(detail::number(-0.001) == "0.00");
  CHECK(detail::number(3) == "3.00");
}

// ltldiff/arm/svg.hpp — a picture of the arm world as one SVG document: the top view (x right,
// y up) and the side view (x right, z up) side by side, each showing the table, the goal discs,
// the objects' proxy shapes, every arm's links and gripper, and optional TCP paths.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "ltldiff/arm/detail/svg_writer.hpp"
#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/shape.hpp"
#include "ltldiff/arm/world.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

struct svg_options {
  double pixels_per_metre = 400;  // finite, > 0
  bool top_view = true;           // looking down −z: x to the right, y up
  bool side_view = true;          // looking along +y: x to the right, z up; right of the top view
  double margin = 0.1;            // m of padding around the content of each view; finite, ≥ 0
};

// A labelled point drawn over the scene in both views (where a phase of an episode began, say),
// in the colour of `agent` if it names one.
struct svg_mark {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // world
  std::string label;
  std::optional<std::size_t> agent;
};

namespace detail {

enum class view_kind : std::uint8_t { top, side };

// World (u, v) coordinates (m) to pixels for one view: the view's extent [u_min, u_max] ×
// [v_min, v_max] drawn at `scale` px/m with its corner (u_min, v_max) at pixel (left, top). SVG's
// y grows downwards, so v is flipped to make +v up.
struct view_transform {
  double u_min = 0, u_max = 1, v_min = 0, v_max = 1;
  double scale = 1;
  double left = 0, top = 0;

  [[nodiscard]] double width() const noexcept { return (u_max - u_min) * scale; }
  [[nodiscard]] double height() const noexcept { return (v_max - v_min) * scale; }
  [[nodiscard]] Eigen::Vector2d to_pixels(const Eigen::Vector2d& uv) const {
    return {left + (uv.x() - u_min) * scale, top + (v_max - uv.y()) * scale};
  }
  [[nodiscard]] Eigen::Vector2d to_world(const Eigen::Vector2d& px) const {
    return {u_min + (px.x() - left) / scale, v_max - (px.y() - top) / scale};
  }
};

using polygon = std::vector<Eigen::Vector2d>;

// What one view draws, in its (u, v) coordinates (m). Non-finite points are left out of lines,
// and shapes with a non-finite vertex are left out altogether.
struct view_content {
  struct arm_drawing {
    Eigen::Vector2d base = Eigen::Vector2d::Zero();
    polygon links;                 // base, link frame origins 1..7, flange, TCP
    std::vector<polygon> gripper;  // the hand and finger proxies
  };
  struct object_drawing {
    std::vector<polygon> shapes;
    Eigen::Vector2d label = Eigen::Vector2d::Zero();  // the first shape's centre
  };
  struct goal_drawing {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double radius = 0;
  };
  std::vector<arm_drawing> arms;
  std::vector<object_drawing> objects;
  std::vector<goal_drawing> goals;
  std::vector<polygon> paths;
  std::vector<Eigen::Vector2d> marks;  // svg_mark points, in order
};

struct view {
  view_kind kind = view_kind::top;
  Eigen::Vector3d u = Eigen::Vector3d::UnitX(), v = Eigen::Vector3d::UnitY();
  view_content content;
  view_transform transform;
};

inline constexpr double title_band = 24;    // px above each view for its title
inline constexpr double view_gap = 16;      // px between the views
inline constexpr double link_width = 0.06;  // m: the Panda's links are about this thick
inline constexpr double min_extent = 0.01;  // m: the smallest width or height of a view

// Agent colours (a palette that stays apart under the common colour-vision deficiencies), and
// the free objects' colours, chosen away from them.
inline constexpr std::array<const char*, 6> agent_palette{"#1f77b4", "#d62728", "#2ca02c",
                                                          "#9467bd", "#ff7f0e", "#17becf"};
inline constexpr std::array<const char*, 5> object_palette{"#e6ab02", "#e7298a", "#a6761d",
                                                           "#66a61e", "#7570b3"};
inline constexpr const char* fixed_colour = "#9e9e9e";

[[nodiscard]] inline const char* agent_colour(std::size_t i) noexcept {
  return agent_palette[i % agent_palette.size()];
}

[[nodiscard]] inline Eigen::Vector2d project(const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                                             const Eigen::Vector3d& v) {
  return {p.dot(u), p.dot(v)};
}

[[nodiscard]] inline bool all_finite(const polygon& p) {
  return std::all_of(p.begin(), p.end(), [](const Eigen::Vector2d& x) { return x.allFinite(); });
}

// The finite points of a 3-D line, projected; a point with any non-finite coordinate is skipped
// in every view, so both views show the same points.
[[nodiscard]] inline polygon project_line(std::span<const Eigen::Vector3d> points,
                                          const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  polygon out;
  out.reserve(points.size());
  for (const Eigen::Vector3d& p : points)
    if (p.allFinite()) out.push_back(project(p, u, v));
  return out;
}

[[nodiscard]] inline bool is_gripper_part(const std::string& name) {
  return name == "hand" || name.find("finger") != std::string::npos;
}

[[nodiscard]] inline view_content collect(const world& w,
                                          std::span<const std::vector<Eigen::Vector3d>> paths,
                                          std::span<const svg_mark> marks, const Eigen::Vector3d& u,
                                          const Eigen::Vector3d& v) {
  view_content c;
  for (std::size_t i = 0; i < w.arms(); ++i) {
    const arm_state& a = w.arm(i);
    std::vector<Eigen::Vector3d> joints{a.base.translation};
    for (const frame<>& link : a.frames.links) joints.push_back((a.base * link).translation);
    joints.push_back((a.base * a.frames.flange).translation);
    joints.push_back(a.tcp.translation);
    view_content::arm_drawing d;
    d.base = project(a.base.translation, u, v);
    d.links = project_line(joints, u, v);
    const std::vector<frame<>> poses = w.part_poses(i);
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const arm_part& part = w.model().parts[k];
      if (!is_gripper_part(part.name)) continue;
      polygon p = outline(part.geometry, poses[k], u, v);
      if (all_finite(p)) d.gripper.push_back(std::move(p));
    }
    c.arms.push_back(std::move(d));
  }
  for (std::size_t j = 0; j < w.objects(); ++j) {
    const object_spec& spec = w.object_spec_of(j);
    const frame<>& pose = w.object(j).pose;
    view_content::object_drawing d;
    for (const shape& s : spec.shapes) {
      polygon p = outline(s, pose * s.pose, u, v);
      if (all_finite(p)) d.shapes.push_back(std::move(p));
    }
    d.label = project((pose * spec.shapes.front().pose).translation, u, v);
    c.objects.push_back(std::move(d));
  }
  for (const goal_disc& g : w.goals())
    c.goals.push_back({project(Eigen::Vector3d(g.centre.x(), g.centre.y(), 0), u, v), g.radius});
  for (const std::vector<Eigen::Vector3d>& path : paths)
    c.paths.push_back(project_line(path, u, v));
  for (const svg_mark& m : marks) c.marks.push_back(project(m.point, u, v));
  return c;
}

// The bounding box of everything the view draws (goal discs: their circle in the top view, their
// diameter in the side view), grown by the margin.
[[nodiscard]] inline view_transform fit(const view_content& c, view_kind kind, double margin,
                                        double scale) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double u_min = inf, u_max = -inf, v_min = inf, v_max = -inf;
  const auto add = [&](const Eigen::Vector2d& p) {
    if (!p.allFinite()) return;
    u_min = std::min(u_min, p.x()), u_max = std::max(u_max, p.x());
    v_min = std::min(v_min, p.y()), v_max = std::max(v_max, p.y());
  };
  const auto add_all = [&](const polygon& p) {
    for (const Eigen::Vector2d& x : p) add(x);
  };
  for (const auto& a : c.arms) {
    add_all(a.links);
    for (const polygon& p : a.gripper) add_all(p);
  }
  for (const auto& o : c.objects)
    for (const polygon& p : o.shapes) add_all(p);
  for (const auto& g : c.goals) {
    const double rv = kind == view_kind::top ? g.radius : 0;
    add(g.centre + Eigen::Vector2d(-g.radius, -rv));
    add(g.centre + Eigen::Vector2d(g.radius, rv));
  }
  for (const polygon& p : c.paths) add_all(p);
  add_all(c.marks);
  if (u_min > u_max) u_min = u_max = v_min = v_max = 0;  // nothing finite to draw
  view_transform t;
  t.scale = scale;
  t.u_min = u_min - margin, t.u_max = u_max + margin;
  t.v_min = v_min - margin, t.v_max = v_max + margin;
  const auto widen = [](double& lo, double& hi) {
    if (hi - lo >= min_extent) return;
    const double mid = (lo + hi) / 2;
    lo = mid - min_extent / 2, hi = mid + min_extent / 2;
  };
  widen(t.u_min, t.u_max);
  widen(t.v_min, t.v_max);
  return t;
}

// The views render_svg draws, left to right, with what each shows and where.
[[nodiscard]] inline std::vector<view> layout(const world& w,
                                              std::span<const std::vector<Eigen::Vector3d>> paths,
                                              const svg_options& options,
                                              std::span<const svg_mark> marks = {}) {
  if (!(std::isfinite(options.pixels_per_metre) && options.pixels_per_metre > 0))
    throw error::create("ltldiff::arm::render_svg: pixels_per_metre must be finite and > 0");
  if (!(std::isfinite(options.margin) && options.margin >= 0))
    throw error::create("ltldiff::arm::render_svg: margin must be finite and >= 0");
  std::vector<view> views;
  double left = 0;
  const auto add = [&](view_kind kind, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    view vw;
    vw.kind = kind, vw.u = u, vw.v = v;
    vw.content = collect(w, paths, marks, u, v);
    vw.transform = fit(vw.content, kind, options.margin, options.pixels_per_metre);
    vw.transform.left = left, vw.transform.top = title_band;
    left += vw.transform.width() + view_gap;
    views.push_back(std::move(vw));
  };
  if (options.top_view) add(view_kind::top, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY());
  if (options.side_view) add(view_kind::side, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  return views;
}

// The SVG writers below take world (u, v) coordinates and convert through the view's transform.

inline void points_attribute(std::string& out, const view_transform& t, const polygon& p) {
  polygon px;
  px.reserve(p.size());
  for (const Eigen::Vector2d& x : p) px.push_back(t.to_pixels(x));
  out += " points=\"";
  append_points(out, px);
  out += '"';
}

// A rectangle from world corner (u0, v0) to (u1, v1), clipped to the view; nothing if empty.
// `style` is written as it is: presentation attributes.
inline void world_rect(std::string& out, const view_transform& t, double u0, double v0, double u1,
                       double v1, const char* css_class, std::string_view style) {
  u0 = std::max(u0, t.u_min), u1 = std::min(u1, t.u_max);
  v0 = std::max(v0, t.v_min), v1 = std::min(v1, t.v_max);
  if (!(u0 < u1 && v0 < v1)) return;
  const Eigen::Vector2d corner = t.to_pixels({u0, v1});
  out += "<rect";
  attribute(out, "class", css_class);
  attribute(out, "x", corner.x());
  attribute(out, "y", corner.y());
  attribute(out, "width", (u1 - u0) * t.scale);
  attribute(out, "height", (v1 - v0) * t.scale);
  out += ' ';
  out += style;
  out += "/>\n";
}

// A label centred on pixel `at`, with a white halo so it reads over the drawing.
inline void label(std::string& out, const Eigen::Vector2d& at, std::string_view text,
                  double size = 10) {
  if (!at.allFinite()) return;
  out += "<text";
  attribute(out, "class", "label");
  attribute(out, "x", at.x());
  attribute(out, "y", at.y());
  attribute(out, "font-size", size);
  out += R"( text-anchor="middle" dy="0.35em" fill="#222222")";
  out += R"( stroke="#ffffff" stroke-width="3" stroke-opacity="0.8" paint-order="stroke">)";
  append_escaped(out, text);
  out += "</text>\n";
}

inline void circle(std::string& out, const Eigen::Vector2d& at, double radius,
                   std::string_view style) {
  if (!at.allFinite()) return;
  out += "<circle";
  attribute(out, "cx", at.x());
  attribute(out, "cy", at.y());
  attribute(out, "r", radius);
  out += ' ';
  out += style;
  out += "/>\n";
}

inline void write_view(std::string& out, const world& w, const view& vw,
                       std::span<const svg_mark> marks) {
  const view_transform& t = vw.transform;
  const view_content& c = vw.content;
  const bool top = vw.kind == view_kind::top;
  out += "<g";
  attribute(out, "id", top ? "top" : "side");
  out += ">\n<text class=\"title\"";
  attribute(out, "x", t.left + 2);
  attribute(out, "y", t.top - 8);
  out += " font-size=\"13\" fill=\"#333333\">";
  out += top ? "top view (x right, y up)" : "side view (x right, z up)";
  out += "</text>\n";

  // The table: its outline clipped to the view, drawn first (in the top view it is the
  // background; the whole 3 × 6 m table would dwarf the scene), and in the side view its top as
  // a line too.
  const shape& table = w.scene_spec().table;
  const polygon table_outline = outline(table, table.pose, vw.u, vw.v);
  constexpr double inf = std::numeric_limits<double>::infinity();
  double tu0 = inf, tu1 = -inf, tv0 = inf, tv1 = -inf;
  for (const Eigen::Vector2d& p : table_outline) {
    tu0 = std::min(tu0, p.x()), tu1 = std::max(tu1, p.x());
    tv0 = std::min(tv0, p.y()), tv1 = std::max(tv1, p.y());
  }
  world_rect(out, t, t.u_min, t.v_min, t.u_max, t.v_max, "view", R"(fill="#ffffff")");
  world_rect(out, t, tu0, tv0, tu1, tv1, "table", R"(fill="#f1ebe0")");
  if (!top) {
    const double u0 = std::max(tu0, t.u_min), u1 = std::min(tu1, t.u_max);
    if (u0 < u1 && tv1 >= t.v_min && tv1 <= t.v_max) {
      const Eigen::Vector2d a = t.to_pixels({u0, tv1}), b = t.to_pixels({u1, tv1});
      out += "<line class=\"table-top\"";
      attribute(out, "x1", a.x());
      attribute(out, "y1", a.y());
      attribute(out, "x2", b.x());
      attribute(out, "y2", b.y());
      out += " stroke=\"#8d7b64\" stroke-width=\"1.5\"/>\n";
    }
  }
  world_rect(out, t, t.u_min, t.v_min, t.u_max, t.v_max, "frame",
             R"(fill="none" stroke="#cccccc")");

  for (std::size_t g = 0; g < c.goals.size(); ++g) {
    const auto& goal = c.goals[g];
    if (!goal.centre.allFinite() || !std::isfinite(goal.radius) || goal.radius < 0) continue;
    const Eigen::Vector2d centre = t.to_pixels(goal.centre);
    out += "<g class=\"goal\"><title>";
    append_escaped(out, w.goals()[g].name);
    out += "</title>";
    if (top) {
      circle(out, centre, goal.radius * t.scale,
             R"(fill="#d9f0d3" fill-opacity="0.8" stroke="#1b7837" stroke-width="1.5" )"
             R"(stroke-dasharray="6 4")");
    } else {
      const double r = goal.radius * t.scale;
      out += "<line";
      attribute(out, "x1", centre.x() - r);
      attribute(out, "y1", centre.y());
      attribute(out, "x2", centre.x() + r);
      attribute(out, "y2", centre.y());
      out += " stroke=\"#1b7837\" stroke-width=\"3\"/>\n";
    }
    out += "</g>\n";
  }

  std::size_t free_objects = 0;
  for (std::size_t j = 0; j < c.objects.size(); ++j) {
    const object_spec& spec = w.object_spec_of(j);
    const char* fill =
        spec.fixed ? fixed_colour : object_palette[free_objects++ % object_palette.size()];
    out += "<g class=\"object\"><title>";
    append_escaped(out, spec.name);
    out += "</title>\n";
    for (const polygon& p : c.objects[j].shapes) {
      out += "<polygon";
      points_attribute(out, t, p);
      attribute(out, "fill", fill);
      out += " fill-opacity=\"0.9\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
    }
    out += "</g>\n";
  }

  for (std::size_t i = 0; i < c.arms.size(); ++i) {
    const auto& a = c.arms[i];
    const char* colour = agent_colour(i);
    out += "<g class=\"arm\"><title>";
    out += world::agent_name(i);
    out += "</title>\n<polyline class=\"links\"";
    points_attribute(out, t, a.links);
    out += " fill=\"none\"";
    attribute(out, "stroke", colour);
    attribute(out, "stroke-width", link_width * t.scale);
    out += R"( stroke-opacity="0.55" stroke-linejoin="round" stroke-linecap="round"/>)";
    out += '\n';
    for (const polygon& p : a.gripper) {
      out += "<polygon class=\"gripper\"";
      points_attribute(out, t, p);
      attribute(out, "fill", colour);
      attribute(out, "stroke", colour);
      out += " fill-opacity=\"0.35\" stroke-width=\"1\"/>\n";
    }
    out += "</g>\n";
  }

  for (std::size_t i = 0; i < c.paths.size(); ++i) {
    const polygon& p = c.paths[i];
    if (p.empty()) continue;
    const std::string colour = agent_colour(i);
    out += "<g class=\"path\"><title>";
    out += world::agent_name(i);
    out += " TCP path</title>\n";
    if (p.size() > 1) {
      out += "<polyline class=\"tcp-path\"";
      points_attribute(out, t, p);
      out += " fill=\"none\"";
      attribute(out, "stroke", colour);
      out += " stroke-width=\"1.5\" stroke-linejoin=\"round\"/>\n";
      circle(out, t.to_pixels(p.back()), 4,
             "class=\"end\" fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.5\"");
    }
    circle(out, t.to_pixels(p.front()), 3, "class=\"start\" fill=\"" + colour + "\"");
    out += "</g>\n";
  }

  // Marks over the paths: a ring with a white halo, and the label above it (in both views: a
  // phase's start matters in height too). Marks of one agent that fall on the same spot of this
  // view (within 8 px, about a label's height: a lift seen from above) share one ring, their
  // labels joined.
  struct spot {
    Eigen::Vector2d at;
    std::optional<std::size_t> agent;
    std::string label;
  };
  std::vector<spot> spots;
  for (std::size_t k = 0; k < c.marks.size(); ++k) {
    const Eigen::Vector2d at = t.to_pixels(c.marks[k]);
    if (!at.allFinite()) continue;
    const auto same = std::find_if(spots.begin(), spots.end(), [&](const spot& s) {
      return s.agent == marks[k].agent && (s.at - at).norm() < 8;
    });
    if (same != spots.end())
      same->label += ", " + marks[k].label;
    else
      spots.push_back({at, marks[k].agent, marks[k].label});
  }
  for (const spot& s : spots) {
    const std::string colour = s.agent ? agent_colour(*s.agent) : "#222222";
    out += "<g class=\"mark\"><title>";
    append_escaped(out, s.label);
    out += "</title>\n";
    circle(out, s.at, 4.5,
           R"(fill="#ffffff" fill-opacity="0.8" stroke=")" + colour + R"(" stroke-width="2")");
    label(out, s.at - Eigen::Vector2d(0, 11), s.label, 9);
    out += "</g>\n";
  }

  // Labels last, above everything they name.
  if (top) {
    for (std::size_t g = 0; g < c.goals.size(); ++g) {
      const auto& goal = c.goals[g];
      label(out, t.to_pixels(goal.centre + Eigen::Vector2d(0, goal.radius)) - Eigen::Vector2d(0, 7),
            w.goals()[g].name);
    }
    for (std::size_t j = 0; j < c.objects.size(); ++j)
      label(out, t.to_pixels(c.objects[j].label), w.object_spec_of(j).name);
    for (std::size_t i = 0; i < c.arms.size(); ++i)
      label(out, t.to_pixels(c.arms[i].base) + Eigen::Vector2d(0, link_width * t.scale / 2 + 10),
            world::agent_name(i), 11);
  }
  out += "</g>\n";
}

}  // namespace detail

// The world as an SVG document: the top view and, to its right, the side view (either may be
// switched off), each sized to its content plus the margin. tcp_paths[i] is agent i's TCP
// positions (world) over an episode, drawn as a line in that agent's colour from a dot (start)
// to a ring (end); there may be fewer paths than arms, and points that are not finite are
// skipped. Each of `marks` is a ring with its label, over the paths (one agent's marks on the
// same spot of a view share a ring); the views grow to hold them. Numbers are written with two
// decimals (px) whatever the locale, so the same world gives the same text. A pixels_per_metre
// that is not finite and > 0, or a margin that is not finite and ≥ 0, is an ltldiff::error.
[[nodiscard]] inline std::string render_svg(
    const world& w, std::span<const std::vector<Eigen::Vector3d>> tcp_paths = {},
    const svg_options& options = {}, std::span<const svg_mark> marks = {}) {
  const std::vector<detail::view> views = detail::layout(w, tcp_paths, options, marks);
  double width = 0, height = 0;
  for (const detail::view& v : views) {
    width = std::max(width, v.transform.left + v.transform.width());
    height = std::max(height, v.transform.top + v.transform.height());
  }
  width = std::ceil(width), height = std::ceil(height);
  std::string out = R"(<svg xmlns="http://www.w3.org/2000/svg")";
  detail::attribute(out, "width", width);
  detail::attribute(out, "height", height);
  out += " viewBox=\"0 0 ";
  detail::append_number(out, width);
  out += ' ';
  detail::append_number(out, height);
  out += "\" font-family=\"sans-serif\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  for (const detail::view& v : views) detail::write_view(out, w, v, marks);
  out += "</svg>\n";
  return out;
}

}  // namespace ltldiff::arm

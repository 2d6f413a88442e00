// ltldiff/experiment/chart.hpp — success rates as an SVG bar chart, one per agent-count group:
// a panel per demonstration count, a group of bars per task, a bar per method with its 95 %
// Wilson interval as a whisker and the paper's rate as a black tick.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ltldiff/arm/detail/svg_writer.hpp"
#include "ltldiff/error.hpp"
#include "ltldiff/experiment/cell_result.hpp"
#include "ltldiff/experiment/detail/cells.hpp"
#include "ltldiff/experiment/paper_results.hpp"

namespace ltldiff::experiment {

namespace detail {

// Method colours in method_keys' order: grey for the unguided baseline, then a palette that
// stays apart under the common colour-vision deficiencies.
inline constexpr std::array<const char*, method_keys.size()> method_palette{
    "#9e9e9e", "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
static_assert(method_palette.back() != nullptr, "a colour for every method key");

// Geometry in px.
inline constexpr double chart_width_min = 480;
inline constexpr double chart_side = 16;    // right margin, and the legend's left
inline constexpr double plot_left = 56;     // room for the axis labels
inline constexpr double title_band = 34;    // the chart's title
inline constexpr double legend_row = 18;    // one row of the legend
inline constexpr double legend_item = 150;  // one entry of the legend
inline constexpr double panel_above = 30;   // a panel's title, and room for value labels
inline constexpr double plot_height = 160;  // 0 to 100 %
inline constexpr double panel_below = 40;   // two lines of task names
inline constexpr double bar_width = 16;
inline constexpr double bar_gap = 4;
inline constexpr double group_min = 128;  // a task's group: wide enough for its name
inline constexpr double group_padding = 24;

// A task's name on at most two lines, split at the space nearest the middle when it is longer
// than 16 characters ("Three Robots" / "Stack Cube").
[[nodiscard]] inline std::vector<std::string> label_lines(std::string_view title) {
  if (title.size() <= 16) return {std::string(title)};
  const std::size_t middle = title.size() / 2;
  const auto distance = [middle](std::size_t k) { return k > middle ? k - middle : middle - k; };
  std::size_t best = std::string_view::npos;
  for (std::size_t k = 0; k < title.size(); ++k)
    if (title[k] == ' ' && (best == std::string_view::npos || distance(k) < distance(best)))
      best = k;
  if (best == std::string_view::npos) return {std::string(title)};
  return {std::string(title.substr(0, best)), std::string(title.substr(best + 1))};
}

inline void svg_text(std::string& out, double x, double y, std::string_view text,
                     std::string_view css_class, double size, std::string_view anchor = "start",
                     std::string_view extra = "") {
  using arm::detail::attribute;
  out += "<text";
  attribute(out, "class", css_class);
  attribute(out, "x", x);
  attribute(out, "y", y);
  attribute(out, "font-size", size);
  attribute(out, "text-anchor", anchor);
  out += R"( fill="#222222")";
  out += extra;
  out += '>';
  arm::detail::append_escaped(out, text);
  out += "</text>\n";
}

inline void svg_line(std::string& out, std::string_view css_class, double x1, double y1, double x2,
                     double y2, std::string_view style) {
  using arm::detail::attribute;
  out += "<line";
  attribute(out, "class", css_class);
  attribute(out, "x1", x1);
  attribute(out, "y1", y1);
  attribute(out, "x2", x2);
  attribute(out, "y2", y2);
  out += ' ';
  out += style;
  out += "/>\n";
}

inline void svg_rect(std::string& out, std::string_view css_class, double x, double y, double w,
                     double h, std::string_view fill, std::string_view data = "") {
  using arm::detail::attribute;
  out += "<rect";
  attribute(out, "class", css_class);
  out += data;
  attribute(out, "x", x);
  attribute(out, "y", y);
  attribute(out, "width", w);
  attribute(out, "height", h);
  attribute(out, "fill", fill);
  out += "/>\n";
}

inline constexpr std::string_view whisker_style = R"(stroke="#222222" stroke-width="1.2")";
inline constexpr std::string_view paper_style = R"(stroke="#000000" stroke-width="2.5")";

// Where everything goes, from the counts of tasks, methods and panels. The groups are widened
// to fill the minimum width; the legend wraps to the chart's width.
struct chart_layout {
  double bars = 0;   // the width of one task's bars
  double group = 0;  // the width of one task's group
  double width = 0, height = 0;
  std::size_t legend_per_row = 1;
  double panels_top = 0;  // below the title and the legend
  double panel = 0;       // the height of one panel

  chart_layout(std::size_t tasks, std::size_t methods, std::size_t panels) {
    const double m = static_cast<double>(methods), t = static_cast<double>(tasks);
    bars = m * bar_width + (m - 1) * bar_gap;
    group = std::max(
        {group_min, bars + 2 * group_padding, (chart_width_min - plot_left - chart_side) / t});
    width = plot_left + t * group + chart_side;
    legend_per_row =
        std::max<std::size_t>(1, static_cast<std::size_t>((width - 2 * chart_side) / legend_item));
    const std::size_t entries = methods + 2;  // the methods, the paper's tick, the whisker
    panels_top = title_band +
                 static_cast<double>((entries + legend_per_row - 1) / legend_per_row) * legend_row +
                 8;
    panel = panel_above + plot_height + panel_below;
    height = panels_top + static_cast<double>(panels) * panel + 8;
  }
};

// A swatch per method, the paper's tick, the whisker.
inline void write_legend(std::string& out, const chart_layout& layout,
                         const std::vector<std::string>& methods) {
  out += "<g class=\"legend\">\n";
  for (std::size_t k = 0; k < methods.size() + 2; ++k) {
    const double x = chart_side + static_cast<double>(k % layout.legend_per_row) * legend_item;
    const double y = title_band + static_cast<double>(k / layout.legend_per_row) * legend_row;
    if (k < methods.size()) {
      svg_rect(out, "swatch", x, y, 12, 12, method_palette[method_index(methods[k])]);
      svg_text(out, x + 18, y + 10, method_title(methods[k]), "legend", 11);
    } else if (k == methods.size()) {
      svg_line(out, "paper", x - 2, y + 6, x + 14, y + 6, paper_style);
      svg_text(out, x + 18, y + 10, "paper (SAPIEN, RGB)", "legend", 11);
    } else {
      svg_line(out, "whisker", x + 6, y, x + 6, y + 12, whisker_style);
      svg_line(out, "cap", x + 2, y, x + 10, y, whisker_style);
      svg_line(out, "cap", x + 2, y + 12, x + 10, y + 12, whisker_style);
      svg_text(out, x + 18, y + 10, "95 % Wilson interval", "legend", 11);
    }
  }
  out += "</g>\n";
}

// The vertical scale of one panel: a rate in [0, 1] to its y (px).
struct panel_scale {
  double top = 0, bottom = 0;
  [[nodiscard]] double y(double rate) const noexcept { return bottom - rate * plot_height; }
};

// One (task, method) of a panel at x: the cell's bar and whisker in a <g class="cell">, or a
// "–" without a cell; then the paper's tick. The bar's percentage goes to `values`, which the
// panel writes after every bar and tick.
inline void write_bar(std::string& out, std::string& values, const panel_scale& scale, double x,
                      const paper_task& task, const std::string& method, std::size_t demos,
                      const cell_result* c) {
  using arm::detail::attribute;
  const double centre = x + bar_width / 2;
  const std::string title = std::string(task.title) + ", " + std::string(method_title(method)) +
                            ", " + std::to_string(demos) + " demonstrations";
  const std::optional<int> paper = paper_rate(task.task, method, demos);
  if (c && c->episodes) {
    const double rate = static_cast<double>(c->successes) / static_cast<double>(c->episodes);
    const std::size_t shown = percent(c->successes, c->episodes);
    out += "<g class=\"cell\"><title>";
    arm::detail::append_escaped(out, title + ": " + std::to_string(shown) + " % of " +
                                         std::to_string(c->episodes) + " episodes, 95 % interval " +
                                         fixed(100 * c->ci95[0], 1) + "–" +
                                         fixed(100 * c->ci95[1], 1) + " %" +
                                         (paper ? ", paper " + std::to_string(*paper) + " %" : ""));
    out += "</title>\n";
    std::string data;
    attribute(data, "data-task", task.task);
    attribute(data, "data-method", method);
    attribute(data, "data-demos", std::to_string(demos));
    svg_rect(out, "bar", x, scale.y(rate), bar_width, rate * plot_height,
             method_palette[method_index(method)], data);
    const double low = scale.y(c->ci95[0]), high = scale.y(c->ci95[1]);
    svg_line(out, "whisker", centre, low, centre, high, whisker_style);
    svg_line(out, "cap", centre - 4, low, centre + 4, low, whisker_style);
    svg_line(out, "cap", centre - 4, high, centre + 4, high, whisker_style);
    out += "</g>\n";
    // Above the whisker, with a white halo that keeps it legible over a paper's tick.
    svg_text(values, centre, std::min(high, scale.y(rate)) - 4, std::to_string(shown), "value", 9,
             "middle", R"( stroke="#ffffff" stroke-width="3" paint-order="stroke")");
  } else {
    out += "<g class=\"missing\"><title>";
    arm::detail::append_escaped(out, title + ": no cell");
    out += "</title>\n";
    svg_text(out, centre, scale.bottom - 4, "–", "missing", 11, "middle");
    out += "</g>\n";
  }
  if (paper) {
    out += "<g class=\"paper\"><title>";
    arm::detail::append_escaped(out, title + ": paper " + std::to_string(*paper) + " %");
    out += "</title>\n";
    const double y = scale.y(*paper / 100.0);
    svg_line(out, "paper", x - 2, y, x + bar_width + 2, y, paper_style);
    out += "</g>\n";
  }
}

// Panel `index` (demos): its title, the axis and grid, the task names, the bars.
inline void write_panel(std::string& out, const chart_layout& layout, std::size_t index,
                        std::span<const cell_result> cells,
                        const std::vector<const paper_task*>& tasks,
                        const std::vector<std::string>& methods, std::size_t demos) {
  using arm::detail::attribute;
  panel_scale scale;
  scale.top = layout.panels_top + static_cast<double>(index) * layout.panel + panel_above;
  scale.bottom = scale.top + plot_height;
  out += "<g class=\"panel\"";
  attribute(out, "data-demos", std::to_string(demos));
  out += ">\n";
  svg_text(out, plot_left, scale.top - 18, std::to_string(demos) + " demonstrations", "panel-title",
           12);
  for (int tick = 0; tick <= 100; tick += 20) {
    const double y = scale.y(tick / 100.0);
    out += "<line class=\"grid\" data-percent=\"" + std::to_string(tick) + "\"";
    attribute(out, "x1", plot_left);
    attribute(out, "y1", y);
    attribute(out, "x2", layout.width - chart_side);
    attribute(out, "y2", y);
    attribute(out, "stroke", tick == 0 ? "#444444" : "#dddddd");
    out += " stroke-width=\"1\"/>\n";
    svg_text(out, plot_left - 6, y + 4, std::to_string(tick), "tick", 10, "end");
  }
  const double middle = (scale.top + scale.bottom) / 2;
  svg_text(out, 14, middle, "success (%)", "axis", 11, "middle",
           " transform=\"rotate(-90 14 " + arm::detail::number(middle) + ")\"");
  std::string values;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const paper_task& task = *tasks[t];
    const double group_left = plot_left + static_cast<double>(t) * layout.group;
    const std::vector<std::string> lines = label_lines(task.title);
    for (std::size_t l = 0; l < lines.size(); ++l)
      svg_text(out, group_left + layout.group / 2, scale.bottom + 16 + 13 * static_cast<double>(l),
               lines[l], "task", 11, "middle");
    const double first = group_left + (layout.group - layout.bars) / 2;
    for (std::size_t m = 0; m < methods.size(); ++m)
      write_bar(out, values, scale, first + static_cast<double>(m) * (bar_width + bar_gap), task,
                methods[m], demos, find_cell(cells, task.task, methods[m], demos));
  }
  out += "<g class=\"values\">\n" + values + "</g>\n</g>\n";
}

// The arguments bar_chart_svg refuses, as ltldiff::error "<where>: <why>".
inline void check_chart_arguments(const std::vector<const paper_task*>& tasks, std::size_t agents,
                                  const std::vector<std::size_t>& demos_list,
                                  const std::vector<std::string>& methods,
                                  const std::string& where) {
  if (tasks.empty())
    throw error::create(where + "no task of the paper has " + std::to_string(agents) + " agents");
  if (demos_list.empty()) throw error::create(where + "no demonstration counts");
  if (methods.empty()) throw error::create(where + "no methods");
  for (std::size_t k = 0; k < methods.size(); ++k) {
    if (!is_method(methods[k])) throw error::create(where + unknown_method(methods[k]));
    for (std::size_t j = 0; j < k; ++j)
      if (methods[j] == methods[k])
        throw error::create(where + "method '" + methods[k] + "' appears twice");
  }
  for (std::size_t k = 0; k < demos_list.size(); ++k)
    for (std::size_t j = 0; j < k; ++j)
      if (demos_list[j] == demos_list[k])
        throw error::create(where + "demonstration count " + std::to_string(demos_list[k]) +
                            " appears twice");
}

}  // namespace detail

// The success rates of the paper's tasks with `agents` agents as an SVG document. One panel
// per entry of `demos_list` (top to bottom); in each, a group of bars per task (the paper's
// order) and in it a bar per method of `methods` (keys, in the given order, one colour each),
// its height the cell's success rate on a 0–100 % axis, a whisker over its 95 % Wilson interval,
// its rounded percentage above, and the paper's rate as a black tick where the paper has one. A
// task without a cell has a "–" in its bar's place. A legend and titles say what is drawn.
// Numbers are written with two decimals whatever the locale; the text uses the generic
// sans-serif font and no scripts, so the same cells give the same bytes. Every bar is a
// <rect class="bar"> with data-task, data-method and data-demos, in a <g class="cell"> with its
// whisker. ltldiff::error for an agent count no paper task has, an empty or repeated list entry,
// an unknown method, or two cells with the same (task, method, demos).
[[nodiscard]] inline std::string bar_chart_svg(
    std::span<const cell_result> cells, std::size_t agents,
    const std::vector<std::size_t>& demos_list = {50, 100, 150},
    const std::vector<std::string>& methods = {"base", "ltldog_r", "ltldiff"}) {
  using arm::detail::attribute;
  detail::check_unique(cells, "ltldiff::experiment::bar_chart_svg");
  std::vector<const paper_task*> tasks;
  for (const paper_task& t : paper_tasks)
    if (t.agents == agents) tasks.push_back(&t);
  detail::check_chart_arguments(tasks, agents, demos_list, methods,
                                "ltldiff::experiment::bar_chart_svg: ");
  const detail::chart_layout layout(tasks.size(), methods.size(), demos_list.size());
  std::string out = R"(<svg xmlns="http://www.w3.org/2000/svg")";
  attribute(out, "width", layout.width);
  attribute(out, "height", layout.height);
  out += " viewBox=\"0 0 ";
  arm::detail::append_number(out, layout.width);
  out += ' ';
  arm::detail::append_number(out, layout.height);
  out += "\" font-family=\"sans-serif\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  detail::svg_text(out, detail::chart_side, 22,
                   std::to_string(agents) + "-agent tasks: success rate (%), ours and the paper's",
                   "title", 14);
  detail::write_legend(out, layout, methods);
  for (std::size_t p = 0; p < demos_list.size(); ++p)
    detail::write_panel(out, layout, p, cells, tasks, methods, demos_list[p]);
  out += "</svg>\n";
  return out;
}

}  // namespace ltldiff::experiment

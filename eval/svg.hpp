#pragma once
// Self-written SVG for the report figures: a tiny element writer and the two
// chart kinds the report needs (grouped bars; lines, optionally with equal
// axis scales for trajectories in metres). No scripts, no external fonts or
// images, so every figure renders offline and inlines into report.html.
// Each data series is one <g class="series" data-name="..."> so that tests
// and readers can count and find them.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "predictor/types.hpp"

namespace trajfuse {

std::string xml_escape(std::string_view text);

// "Nice" tick positions (1, 2, 5 x 10^n steps) covering [lo, hi] with about
// `target` intervals; lo < hi.
std::vector<double> nice_ticks(double lo, double hi, int target);
double nice_step(double span, int target);
// A tick value printed with as many decimals as the step needs.
std::string tick_label(double value, double step);

class SvgDocument {
 public:
  SvgDocument(double width, double height);
  void line(double x1, double y1, double x2, double y2, std::string_view stroke, double width,
            std::string_view dash = "", double opacity = 1.0);
  void rect(double x, double y, double w, double h, std::string_view fill,
            std::string_view stroke = "none", double opacity = 1.0);
  void polyline(const std::vector<Point2>& pts, std::string_view stroke, double width,
                std::string_view dash = "", double opacity = 1.0);
  void circle(double x, double y, double r, std::string_view fill, double opacity = 1.0);
  // anchor: start | middle | end; rotate in degrees about (x, y).
  void text(double x, double y, std::string_view content, double size,
            std::string_view anchor = "start", std::string_view weight = "normal",
            double rotate = 0.0, std::string_view fill = "#222");
  void begin_series(std::string_view name);
  void end_series();
  // The <svg> element alone (for inlining) or with an XML declaration (for files).
  std::string element() const;
  std::string file_text() const;

 private:
  double width_, height_;
  std::string body_;
};

struct BarSeries {
  std::string name;
  std::string color;
  std::vector<double> values;  // one a category; NaN = no bar (empty group)
};

struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<std::string> category_notes;  // second line under each category, e.g. "n = 120"
  std::vector<BarSeries> series;
  std::optional<double> reference_line;  // dashed horizontal line
  std::string reference_label;
  int value_decimals = 2;  // value printed above each bar
};

struct LineSeries {
  std::string name;
  std::string color;
  std::vector<Point2> points;
  double width = 2.0;
  std::string dash;
  double opacity = 1.0;
  bool markers = false;
  // Series sharing a legend_group get one legend entry (the first one's name).
  std::string legend_group;
};

struct LineChart {
  std::string title;
  std::string subtitle;
  std::string x_label;
  std::string y_label;
  std::vector<LineSeries> series;
  bool equal_aspect = false;      // metres per pixel equal on both axes
  std::optional<double> x_min, x_max, y_min, y_max;  // fixed ranges (not with equal_aspect)
  double plot_width = 560.0;
};

std::string render_bar_chart(const BarChart& chart);
std::string render_line_chart(const LineChart& chart);

}  // namespace trajfuse

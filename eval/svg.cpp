#include "eval/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace trajfuse {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  // Trim trailing zeros: smaller files, same picture.
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

constexpr const char* kFont = "font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\"";

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out.push_back(c);
    }
  }
  return out;
}

double nice_step(double span, int target) {
  const double raw = span / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double nice = f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0;
  return nice * mag;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  const double step = nice_step(hi - lo, target);
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

std::string tick_label(double value, double step) {
  const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s.rfind("-0", 0) == 0 && std::stod(s) == 0.0) s = s.substr(1);
  return s;
}

SvgDocument::SvgDocument(double width, double height) : width_(width), height_(height) {}

void SvgDocument::line(double x1, double y1, double x2, double y2, std::string_view stroke,
                       double width, std::string_view dash, double opacity) {
  body_ += "<line x1=\"" + num(x1) + "\" y1=\"" + num(y1) + "\" x2=\"" + num(x2) + "\" y2=\"" +
           num(y2) + "\" stroke=\"" + std::string(stroke) + "\" stroke-width=\"" + num(width) + "\"";
  if (!dash.empty()) body_ += " stroke-dasharray=\"" + std::string(dash) + "\"";
  if (opacity < 1.0) body_ += " stroke-opacity=\"" + num(opacity) + "\"";
  body_ += "/>\n";
}

void SvgDocument::rect(double x, double y, double w, double h, std::string_view fill,
                       std::string_view stroke, double opacity) {
  body_ += "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(w) + "\" height=\"" +
           num(h) + "\" fill=\"" + std::string(fill) + "\" stroke=\"" + std::string(stroke) + "\"";
  if (opacity < 1.0) body_ += " fill-opacity=\"" + num(opacity) + "\"";
  body_ += "/>\n";
}

void SvgDocument::polyline(const std::vector<Point2>& pts, std::string_view stroke, double width,
                           std::string_view dash, double opacity) {
  body_ += "<polyline fill=\"none\" stroke=\"" + std::string(stroke) + "\" stroke-width=\"" +
           num(width) + "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  if (!dash.empty()) body_ += " stroke-dasharray=\"" + std::string(dash) + "\"";
  if (opacity < 1.0) body_ += " stroke-opacity=\"" + num(opacity) + "\"";
  body_ += " points=\"";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i) body_ += ' ';
    body_ += num(pts[i].x()) + "," + num(pts[i].y());
  }
  body_ += "\"/>\n";
}

void SvgDocument::circle(double x, double y, double r, std::string_view fill, double opacity) {
  body_ += "<circle cx=\"" + num(x) + "\" cy=\"" + num(y) + "\" r=\"" + num(r) + "\" fill=\"" +
           std::string(fill) + "\"";
  if (opacity < 1.0) body_ += " fill-opacity=\"" + num(opacity) + "\"";
  body_ += "/>\n";
}

void SvgDocument::text(double x, double y, std::string_view content, double size,
                       std::string_view anchor, std::string_view weight, double rotate,
                       std::string_view fill) {
  body_ += "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" font-size=\"" + num(size) +
           "\" text-anchor=\"" + std::string(anchor) + "\" fill=\"" + std::string(fill) + "\"";
  if (weight != "normal") body_ += " font-weight=\"" + std::string(weight) + "\"";
  if (rotate != 0.0) {
    body_ += " transform=\"rotate(" + num(rotate) + " " + num(x) + " " + num(y) + ")\"";
  }
  body_ += ">" + xml_escape(content) + "</text>\n";
}

void SvgDocument::begin_series(std::string_view name) {
  body_ += "<g class=\"series\" data-name=\"" + xml_escape(name) + "\">\n";
}

void SvgDocument::end_series() { body_ += "</g>\n"; }

std::string SvgDocument::element() const {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width_) + "\" height=\"" +
         num(height_) + "\" viewBox=\"0 0 " + num(width_) + " " + num(height_) + "\" " + kFont +
         ">\n<rect x=\"0\" y=\"0\" width=\"" + num(width_) + "\" height=\"" + num(height_) +
         "\" fill=\"#ffffff\"/>\n" + body_ + "</svg>\n";
}

std::string SvgDocument::file_text() const {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + element();
}

// ---------------------------------------------------------------- bar chart

std::string render_bar_chart(const BarChart& c) {
  const double left = 70, right = 20, top = 48, legend_h = 26, bottom = 58;
  const double group_w = std::max(60.0, 22.0 * static_cast<double>(c.series.size()) + 26.0);
  const double plot_w = group_w * static_cast<double>(c.categories.size());
  const double plot_h = 260;
  const double width = left + plot_w + right, height = top + legend_h + plot_h + bottom;
  SvgDocument svg(width, height);
  svg.text(left, 22, c.title, 15, "start", "bold");

  double vmax = c.reference_line.value_or(0.0);
  for (const auto& s : c.series) {
    for (double v : s.values) {
      if (std::isfinite(v)) vmax = std::max(vmax, v);
    }
  }
  if (!(vmax > 0)) vmax = 1.0;
  const double step = nice_step(vmax * 1.1, 5);
  const double ymax = std::ceil(vmax * 1.1 / step) * step;
  const double y0 = top + legend_h + plot_h;
  auto ypix = [&](double v) { return y0 - v / ymax * plot_h; };

  // Legend above the plot, one entry a series.
  double lx = left;
  for (const auto& s : c.series) {
    svg.rect(lx, top - 2, 12, 12, s.color);
    svg.text(lx + 17, top + 8, s.name, 12);
    lx += 30 + 7.0 * static_cast<double>(s.name.size());
  }
  if (c.reference_line) {
    svg.line(lx, top + 4, lx + 22, top + 4, "#555", 1.5, "6 4");
    svg.text(lx + 27, top + 8, c.reference_label, 12);
  }

  for (double t : nice_ticks(0.0, ymax, 5)) {
    svg.line(left, ypix(t), left + plot_w, ypix(t), "#e3e3e3", 1);
    svg.text(left - 6, ypix(t) + 4, tick_label(t, step), 11, "end");
  }
  svg.line(left, y0, left + plot_w, y0, "#333", 1);
  svg.line(left, y0, left, top + legend_h, "#333", 1);
  svg.text(18, top + legend_h + plot_h / 2, c.y_label, 12, "middle", "normal", -90);

  const double bar_w = (group_w - 26.0) / static_cast<double>(std::max<std::size_t>(c.series.size(), 1));
  for (std::size_t g = 0; g < c.categories.size(); ++g) {
    const double gx = left + group_w * static_cast<double>(g);
    svg.text(gx + group_w / 2, y0 + 18, c.categories[g], 12, "middle");
    if (g < c.category_notes.size()) svg.text(gx + group_w / 2, y0 + 33, c.category_notes[g], 10, "middle", "normal", 0, "#666");
  }
  for (std::size_t s = 0; s < c.series.size(); ++s) {
    const BarSeries& bs = c.series[s];
    svg.begin_series(bs.name);
    for (std::size_t g = 0; g < c.categories.size() && g < bs.values.size(); ++g) {
      const double v = bs.values[g];
      if (!std::isfinite(v)) continue;
      const double x = left + group_w * static_cast<double>(g) + 13 + bar_w * static_cast<double>(s);
      svg.rect(x + 1, ypix(v), bar_w - 2, y0 - ypix(v), bs.color);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.*f", c.value_decimals, v);
      svg.text(x + bar_w / 2, ypix(v) - 3, buf, 9, "middle", "normal", 0, "#333");
    }
    svg.end_series();
  }
  if (c.reference_line) {
    svg.line(left, ypix(*c.reference_line), left + plot_w, ypix(*c.reference_line), "#555", 1.5, "6 4");
  }
  return svg.file_text();
}

// --------------------------------------------------------------- line chart

std::string render_line_chart(const LineChart& c) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : c.series) {
    for (const auto& p : s.points) {
      x0 = std::min(x0, p.x());
      x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y());
      y1 = std::max(y1, p.y());
    }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  const double pw = c.plot_width;
  double ph = 300;
  if (c.equal_aspect) {
    // Pad, then grow the shorter side so one metre is as long on both axes.
    const double span = std::max({x1 - x0, y1 - y0, 2.0});
    const double pad = 0.08 * span;
    x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
    const double aspect = (y1 - y0) / (x1 - x0);
    ph = std::clamp(pw * aspect, 200.0, 560.0);
    const double scale = std::min(pw / (x1 - x0), ph / (y1 - y0));
    const double xc = (x0 + x1) / 2, yc = (y0 + y1) / 2;
    x0 = xc - pw / scale / 2, x1 = xc + pw / scale / 2;
    y0 = yc - ph / scale / 2, y1 = yc + ph / scale / 2;
  } else {
    if (c.x_min) x0 = *c.x_min;
    if (c.x_max) x1 = *c.x_max;
    if (c.y_min) y0 = *c.y_min;
    if (c.y_max) y1 = *c.y_max;
    if (!(x1 > x0)) x1 = x0 + 1;
    if (!(y1 > y0)) y1 = y0 + 1;
  }
  const double left = 64, top = c.subtitle.empty() ? 40 : 58, bottom = 50, legend_w = 210;
  const double width = left + pw + 16 + legend_w, height = top + ph + bottom;
  SvgDocument svg(width, height);
  svg.text(left, 22, c.title, 15, "start", "bold");
  if (!c.subtitle.empty()) svg.text(left, 42, c.subtitle, 12, "start", "normal", 0, "#444");
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto py = [&](double y) { return top + ph - (y - y0) / (y1 - y0) * ph; };

  // Equal aspect: one tick step for both axes, so grid cells are squares.
  const double xstep = nice_step(x1 - x0, 6);
  const double ystep = c.equal_aspect ? xstep : nice_step(y1 - y0, 5);
  for (double t = std::ceil(x0 / xstep) * xstep; t <= x1 + 1e-9 * xstep; t += xstep) {
    svg.line(px(t), top, px(t), top + ph, "#e6e6e6", 1);
    svg.text(px(t), top + ph + 16, tick_label(t, xstep), 11, "middle");
  }
  for (double t = std::ceil(y0 / ystep) * ystep; t <= y1 + 1e-9 * ystep; t += ystep) {
    svg.line(left, py(t), left + pw, py(t), "#e6e6e6", 1);
    svg.text(left - 6, py(t) + 4, tick_label(t, ystep), 11, "end");
  }
  svg.rect(left, top, pw, ph, "none", "#333");
  svg.text(left + pw / 2, top + ph + 38, c.x_label, 12, "middle");
  svg.text(18, top + ph / 2, c.y_label, 12, "middle", "normal", -90);

  // Clip lines to the plot area (CDF x range may be cut at a percentile).
  auto inside = [&](const Point2& p) { return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1; };
  std::vector<std::string> legend_seen;
  double ly = top + 8;
  for (const auto& s : c.series) {
    svg.begin_series(s.name);
    std::vector<Point2> run;
    auto flush = [&] {
      if (run.size() >= 2) svg.polyline(run, s.color, s.width, s.dash, s.opacity);
      run.clear();
    };
    for (const auto& p : s.points) {
      if (inside(p)) {
        run.emplace_back(px(p.x()), py(p.y()));
      } else {
        flush();
      }
    }
    flush();
    if (s.markers) {
      for (const auto& p : s.points) {
        if (inside(p)) svg.circle(px(p.x()), py(p.y()), 2.6, s.color, s.opacity);
      }
    }
    svg.end_series();
    const std::string key = s.legend_group.empty() ? s.name : s.legend_group;
    if (std::find(legend_seen.begin(), legend_seen.end(), key) != legend_seen.end()) continue;
    legend_seen.push_back(key);
    const double lx = left + pw + 16;
    svg.line(lx, ly, lx + 26, ly, s.color, s.width, s.dash, s.opacity);
    if (s.markers) svg.circle(lx + 13, ly, 2.6, s.color, s.opacity);
    svg.text(lx + 32, ly + 4, key, 12);
    ly += 20;
  }
  return svg.file_text();
}

}  // namespace trajfuse

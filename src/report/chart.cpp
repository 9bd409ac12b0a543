#include "report/chart.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "report/canvas.hpp"

namespace rarl {

namespace fs = std::filesystem;

std::vector<double> running_mean(const std::vector<double>& v, size_t window) {
  std::vector<double> out(v.size());
  double sum = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    sum += v[i];
    if (i >= window) sum -= v[i - window];
    out[i] = sum / static_cast<double>(std::min(i + 1, window));
  }
  return out;
}

void draw_chart(const Chart& c, const fs::path& path, int width, int height) {
  Canvas canvas(path, width, height);
  cairo_t* cr = canvas.cr();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double left = 84, right = 20, top = 40, bottom = 50;
  const double w = width - left - right, h = height - top - bottom;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : c.series)
    for (size_t i = 0; i < s.x.size(); ++i) x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]), y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
  for (const auto& l : c.lines) y0 = std::min(y0, l.y), y1 = std::max(y1, l.y);
  if (!std::isfinite(x0)) x0 = 0, x1 = 1;
  if (!std::isfinite(y0)) y0 = 0, y1 = 1;
  if (c.y_min) y0 = *c.y_min;
  if (c.y_max) y1 = *c.y_max;
  if (x1 - x0 < 1e-9) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-9) y0 -= 0.5, y1 += 0.5;
  const double pad = (y1 - y0) * 0.05, xpad = (x1 - x0) * 0.02;
  if (!c.y_min) y0 -= pad;
  if (!c.y_max) y1 += pad;
  x0 -= xpad, x1 += xpad;
  auto X = [&](double x) { return left + w * (x - x0) / (x1 - x0); };
  // Legend, top right inside the frame, on a white box as wide as its longest name: the series
  // with names (a dot for dots, a bar for lines), then the reference lines (dashed).
  enum class Swatch { dot, bar, dashed };
  struct Entry {
    std::string name;
    Rgb colour;
    Swatch swatch;
  };
  std::vector<Entry> entries;
  for (const auto& s : c.series)
    if (!s.name.empty()) entries.push_back({s.name, s.colour, s.line ? Swatch::bar : Swatch::dot});
  for (const auto& l : c.lines)
    if (!l.name.empty()) entries.push_back({l.name, l.colour, Swatch::dashed});
  double longest = 0;
  for (const auto& e : entries) longest = std::max(longest, text_width(cr, e.name, 12));
  const double box_w = 8 + 18 + 6 + longest + 8, box_h = 8 + 18.0 * static_cast<double>(entries.size());
  const double bx = left + w - box_w - 6, by = top + 6;
  // No point under the legend: the axis goes higher until those beneath it show below it.
  if (!entries.empty() && !c.y_max) {
    const double f = (by + box_h + 6 - top) / h;
    for (const auto& s : c.series)
      for (size_t i = 0; i < s.x.size(); ++i)
        if (X(s.x[i]) >= bx - 4 && f < 1) y1 = std::max(y1, (s.y[i] - f * y0) / (1 - f));
  }
  auto Y = [&](double y) { return top + h * (y1 - std::clamp(y, y0, y1)) / (y1 - y0); };

  cairo_set_line_width(cr, 1);
  for (double t : ticks(y0, y1)) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, Y(t));
    cairo_line_to(cr, left + w, Y(t));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    text(cr, 28, Y(t) + 4, fmt::format("{:g}", t), 11);
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  bool whole_x = true;  // operations, episodes: no tick between two whole numbers
  for (const auto& s : c.series)
    for (double x : s.x) whole_x = whole_x && x == std::floor(x);
  for (double t : ticks(x0, x1, 6, whole_x ? 1.0 : 0.0)) text(cr, X(t), top + h + 18, fmt::format("{:g}", t), 11, true);
  cairo_rectangle(cr, left, top, w, h);
  cairo_stroke(cr);
  text(cr, left + w / 2, height - 12, c.x_label, 12, true);
  text(cr, left, 24, c.title, 14);
  cairo_save(cr);
  cairo_translate(cr, 14, top + h / 2);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, c.y_label, 12, true);
  cairo_restore(cr);

  cairo_rectangle(cr, left, top, w, h);
  cairo_save(cr);
  cairo_clip(cr);
  for (const auto& l : c.lines) {
    set(cr, l.colour);
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1.5);
    cairo_move_to(cr, left, Y(l.y));
    cairo_line_to(cr, left + w, Y(l.y));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  for (const auto& s : c.series) {
    if (s.dots) {
      set(cr, s.colour, s.dot_alpha);
      // At most about 5,000 dots per series keep the SVG small.
      const size_t stride = std::max<size_t>(1, s.x.size() / 5000);
      for (size_t i = 0; i < s.x.size(); i += stride) {
        cairo_arc(cr, X(s.x[i]), Y(s.y[i]), s.line ? 1.6 : 3.5, 0, 2 * M_PI);
        cairo_fill(cr);
      }
    }
    if (s.line && !s.x.empty()) {
      set(cr, s.colour);
      cairo_set_line_width(cr, 2);
      cairo_move_to(cr, X(s.x[0]), Y(s.y[0]));
      for (size_t i = 1; i < s.x.size(); ++i) cairo_line_to(cr, X(s.x[i]), Y(s.y[i]));
      cairo_stroke(cr);
    }
  }
  cairo_restore(cr);

  if (!entries.empty()) {
    cairo_rectangle(cr, bx, by, box_w, box_h);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    double ly = by + 18;
    const double lx = bx + 8;
    for (const auto& e : entries) {
      set(cr, e.colour);
      switch (e.swatch) {
        case Swatch::dashed: {
          const double dash[] = {6, 4};
          cairo_set_dash(cr, dash, 2, 0);
          cairo_set_line_width(cr, 1.5);
          cairo_move_to(cr, lx, ly - 4);
          cairo_line_to(cr, lx + 18, ly - 4);
          cairo_stroke(cr);
          cairo_set_dash(cr, nullptr, 0, 0);
          break;
        }
        case Swatch::bar:
          cairo_rectangle(cr, lx, ly - 6, 18, 4);
          cairo_fill(cr);
          break;
        case Swatch::dot:
          cairo_arc(cr, lx + 9, ly - 4, 3.5, 0, 2 * M_PI);
          cairo_fill(cr);
          break;
      }
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      text(cr, lx + 24, ly, e.name, 12);
      ly += 18;
    }
  }
  canvas.finish();
}

}  // namespace rarl

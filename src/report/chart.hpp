#pragma once
// A plain x-y chart: series of dots and lines, horizontal reference lines, ticked axes, a
// legend. For learning curves (makespan per episode against T_nom and T_rob), the study's gap
// plot, and the late phase of Figure 3. PNG or SVG by the extension of the path.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "report/colours.hpp"

namespace rarl {

struct ChartSeries {
  std::string name;  // in the legend; empty: not listed
  Rgb colour;
  std::vector<double> x, y;
  bool dots = true, line = false;
  double dot_alpha = 0.35;
};

struct ChartLine {
  std::string name;
  double y;
  Rgb colour;
};

struct Chart {
  std::string title, x_label, y_label;
  std::vector<ChartSeries> series;
  std::vector<ChartLine> lines;
  std::optional<double> y_min, y_max;  // a clipped axis; points outside are drawn on its edge
};

void draw_chart(const Chart& chart, const std::filesystem::path& path, int width = 900, int height = 480);

// The mean of the last `window` values at each index.
std::vector<double> running_mean(const std::vector<double>& v, size_t window);

}  // namespace rarl

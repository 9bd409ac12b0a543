#include "report/returns_plot.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "report/chart.hpp"

namespace rarl {

namespace fs = std::filesystem;

ReturnSeries read_returns(const fs::path& metrics) {
  std::ifstream in(metrics);
  if (!in) throw std::runtime_error("cannot read " + metrics.string());
  ReturnSeries s;
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"episode\"") == std::string::npos) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value("type", "") != "episode") continue;
    (j.value("agent", "") == "human" ? s.human : s.robot).push_back(j.value("return", 0.0));
  }
  return s;
}

// Each agent's returns from episode `from` on: dots, and the mean of the last 50 as a line.
static void add_returns(Chart& c, const ReturnSeries& series, size_t from) {
  for (const auto& [v, colour, name] :
       {std::tuple{&series.robot, kRobotColour, "robot"}, std::tuple{&series.human, kHumanColour, "human"}}) {
    if (v->size() <= from) continue;
    const std::vector<double> mean = running_mean(*v, 50);
    ChartSeries dots{"", colour, {}, {}, true, false, 0.35}, line{name, colour, {}, {}, false, true};
    for (size_t i = from; i < v->size(); ++i) {
      dots.x.push_back(static_cast<double>(i));
      dots.y.push_back((*v)[i]);
      line.x.push_back(static_cast<double>(i));
      line.y.push_back(mean[i]);
    }
    c.series.push_back(std::move(dots));
    c.series.push_back(std::move(line));
  }
}

void plot_returns(const ReturnSeries& series, const fs::path& path, int width, int height) {
  Chart c;
  c.title = "Training: per-episode return (dots), mean of the last 50 episodes (lines)";
  c.x_label = "episode";
  c.y_label = "return";
  add_returns(c, series, 0);
  draw_chart(c, path, width, height);
}

void plot_late_returns(const ReturnSeries& series, const fs::path& path) {
  Chart c;
  c.title = "Late phase: returns after the first 10% of episodes, mean of 50 (axis from the 1st percentile)";
  c.x_label = "episode";
  c.y_label = "return";
  add_returns(c, series, std::max(series.robot.size(), series.human.size()) / 10);
  // A rare collision spike of -1,500 would flatten the rest again: the axis starts at the 1st
  // percentile, and the returns below it are drawn on its edge.
  std::vector<double> late;
  for (const auto& s : c.series) late.insert(late.end(), s.y.begin(), s.y.end());
  if (!late.empty()) {
    std::sort(late.begin(), late.end());
    c.y_min = late[late.size() / 100];
  }
  draw_chart(c, path, 900, 520);
}

}  // namespace rarl

#pragma once
// Pictures of what was learned, drawn with cairo (PNG, SVG) and giflib (GIF):
//   Figure 3 of the paper  per-episode return of each agent as dots, the mean of the last 50
//                          episodes as a line; robot red, human green.
//   Figure 2 frames        the grid: black obstacles, light-blue terminals, state ids, the robot
//                          a red circle, the human a green circle, each path in its agent's colour.
// Files are written to a temporary name and renamed.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "report/colours.hpp"
#include "task/task.hpp"

namespace rarl {

struct ReturnSeries {
  std::vector<double> robot, human;  // per-episode returns, in episode order
};

// Reads the episode lines of a run's metrics.jsonl.
ReturnSeries read_returns(const std::filesystem::path& metrics);

// Writes Figure 3 as PNG or SVG, chosen by the extension of `path`.
void plot_returns(const ReturnSeries& series, const std::filesystem::path& path, int width = 900, int height = 520);
// Figure 3's late phase: the episodes after the first 10%, on their own scale, where the
// collision spikes before convergence show (the first episodes' -1,500 flatten them otherwise).
void plot_late_returns(const ReturnSeries& series, const std::filesystem::path& path);

// One moment of an episode: each agent's path so far (its cells in order; the last is where it
// stands), and whether it is still on the grid.
struct Frame {
  std::vector<int> robot_path, human_path;
  bool robot_on_grid = true, human_on_grid = true;
  int step = 0;
};

inline constexpr int kCellPixels = 40;

// The grid of `task` at `frame`, as PNG or SVG by the extension of `path`;
// kCellPixels per cell.
void render_frame(const Task& task, const Frame& frame, const std::filesystem::path& path);

// The same picture as RGB bytes, [rows * kCellPixels][cols * kCellPixels][3], for programs that
// show it themselves (the Python environments' rgb_array rendering).
std::vector<uint8_t> frame_rgb(const Task& task, const Frame& frame);

// An animated GIF, one frame per entry, `delay_cs` hundredths of a second each.
void write_gif(const Task& task, const std::vector<Frame>& frames, const std::filesystem::path& path, int delay_cs = 50);

}  // namespace rarl

#pragma once
// Pictures of grid episodes, drawn with cairo (PNG, SVG) and giflib (GIF), as the paper's
// Figure 2: black obstacles, light-blue terminals, state ids, the robot a red circle, the human
// a green circle, each path in its agent's colour. Files are written to a temporary name and
// renamed.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "kinds/grid/grid_task.hpp"
#include "report/colours.hpp"

namespace rarl {

// One moment of an episode: each agent's path so far (its cells in order; the last is where it
// stands), and whether it is still on the grid.
struct GridFrame {
  std::vector<int> robot_path, human_path;
  bool robot_on_grid = true, human_on_grid = true;
  int step = 0;
};

inline constexpr int kCellPixels = 40;

// The grid of `task` at `frame`, as PNG or SVG by the extension of `path`;
// kCellPixels per cell.
void render_frame(const GridTask& task, const GridFrame& frame, const std::filesystem::path& path);

// The same picture as RGB bytes, [rows * kCellPixels][cols * kCellPixels][3], for programs that
// show it themselves (the Python environments' rgb_array rendering).
std::vector<uint8_t> frame_rgb(const GridTask& task, const GridFrame& frame);

// An animated GIF, one frame per entry, `delay_cs` hundredths of a second each.
void write_gif(const GridTask& task, const std::vector<GridFrame>& frames, const std::filesystem::path& path, int delay_cs = 50);

}  // namespace rarl

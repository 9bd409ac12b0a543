#pragma once
// The paper's Figure 3 for any run: each agent's per-episode return as dots, the mean of the
// last 50 episodes as a line; robot red, human green. PNG or SVG by the extension of the path.
#include <filesystem>
#include <vector>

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

}  // namespace rarl

#include "kinds/grid/grid_frames.hpp"

#include <algorithm>

namespace rarl {

std::vector<GridFrame> episode_frames(const GridTask& task, const std::vector<GridMove>& moves, bool two_agents) {
  GridFrame f;
  f.robot_path = {task.cell_of(task.start.robot)};
  if (two_agents) f.human_path = {task.cell_of(task.start.human)};
  f.human_on_grid = two_agents;
  std::vector<GridFrame> frames = {f};
  const int last_step = moves.empty() ? -1 : std::max_element(moves.begin(), moves.end(), [](const GridMove& a, const GridMove& b) {
                                               return a.step < b.step;
                                             })->step;
  size_t next = 0;
  for (int step = 0; step <= last_step; ++step) {
    for (; next < moves.size() && moves[next].step == step; ++next) {
      const GridMove& m = moves[next];
      auto& path = m.agent == Agent::robot ? f.robot_path : f.human_path;
      path.push_back(task.cell_of(m.to));
      // Entering a designated terminal (any terminal when alone) takes the agent off the grid.
      const bool done = task.terminal(m.to) && (!two_agents || task.is_designated(m.to));
      (m.agent == Agent::robot ? f.robot_on_grid : f.human_on_grid) = !done;
    }
    f.step = step + 1;
    frames.push_back(f);
  }
  return frames;
}

}  // namespace rarl

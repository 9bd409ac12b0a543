#pragma once
// The frames of an evaluated episode, rebuilt from its moves: one frame for the start and one
// per time step.
#include <vector>

#include "kinds/grid/grid_eval.hpp"
#include "kinds/grid/grid_pictures.hpp"

namespace rarl {

// `two_agents`: whether the human is on the grid (a multi-agent evaluation).
std::vector<GridFrame> episode_frames(const GridTask& task, const std::vector<GridMove>& moves, bool two_agents);

}  // namespace rarl

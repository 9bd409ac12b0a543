#pragma once
// The frames of an evaluated episode, rebuilt from its moves: one frame for the start and one
// per time step.
#include <vector>

#include "eval/evaluate.hpp"
#include "report/pictures.hpp"

namespace rarl {

// `two_agents`: whether the human is on the grid (a multi-agent evaluation).
std::vector<Frame> episode_frames(const Task& task, const std::vector<Move>& moves, bool two_agents);

}  // namespace rarl

#pragma once
// One grid game for programs that drive it step by step (the Python environments): every live
// agent gives a move (0 up, 1 down, 2 left, 3 right, 4 wait) each step; an agent that is done
// leaves the live agents, its last step still reported. Observations are the 4 x rows x cols
// images (obstacles, self, other, terminals); pictures are the ones `rarl render` draws.
#include <memory>

#include "core/environment.hpp"
#include "kinds/grid/grid_task.hpp"

namespace rarl {

// What an agent observes: the 4 x rows x cols image, every entry in [0, 1], no mask.
ObservationSpec grid_observation_spec(const GridTask& task);

// settings.mode: "multi", "single" (the robot alone) or "single-human"; settings.alone: that
// agent alone (a grid has no scripted human: settings.human is not read). std::invalid_argument
// for any other mode.
std::unique_ptr<Environment> make_grid_environment(const GridTask& task, const PlaySettings& settings);

}  // namespace rarl

#pragma once
// `rarl eval` on grid runs: the robot alone or against a human model (terminals reached,
// returns, the learned sequence, the moves of the first episode), or the robustness matrix of
// every human model against each run's robot; text or JSON.
#include <iosfwd>
#include <span>

#include "core/kind.hpp"

namespace rarl {

void evaluate_grid_runs(std::span<TrainedRun> runs, const EvalRequest& request, std::ostream& out);

}  // namespace rarl

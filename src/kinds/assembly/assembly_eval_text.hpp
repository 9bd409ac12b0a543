#pragma once
// `rarl eval` on assembly runs: the learned robot against a human model (makespans, the budget
// the human used, the first episode, its Gantt chart), or with --certify side by side with the
// exact values and the baselines; text or JSON.
#include <iosfwd>
#include <span>

#include "core/kind.hpp"

namespace rarl {

void evaluate_assembly_runs(std::span<TrainedRun> runs, const EvalRequest& request, std::ostream& out);

}  // namespace rarl

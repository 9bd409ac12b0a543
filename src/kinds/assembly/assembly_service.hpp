#pragma once
// An assembly run as the decision service serves it: an action applies when its agent decides
// (under simultaneous turns an instant at which both decide is played once both have reported),
// and, with the exact solver searched once at start-up, the makespan this robot is certified to
// finish by from any state of a live game.
#include <memory>

#include "core/kind.hpp"

namespace rarl {

// The robot's worst case is searched here within options.max_states (0: no bounds).
std::unique_ptr<ServedRun> serve_assembly(TrainedRun& run, const ServeOptions& options);

}  // namespace rarl

#pragma once
// A grid run as the decision service serves it: a time step is played once every acting agent
// has reported its letter; /v1/decide replays each state's history (grid_state_json.hpp).
#include <memory>

#include "core/run_folder.hpp"
#include "core/served_run.hpp"

namespace rarl {

std::unique_ptr<ServedRun> serve_grid(TrainedRun& run);

}  // namespace rarl

#pragma once
// A finished run loaded with its trained agents, whatever its kind: the one way every command,
// the service and the Python module read a run folder with its policies.
#include <filesystem>

#include "core/run_folder.hpp"

namespace rarl {

// InputError when `dir` is not a finished run or its policy does not fit its own network.
// With `on`, the run's robot (and adversary) play that task instead of the run's own: zero-shot
// use of a graph policy on a product it never saw (InputError when the network cannot read it).
TrainedRun load_trained_run(const std::filesystem::path& dir, const TaskFile* on = nullptr);
TrainedRun load_trained_run(RunFolder folder, const TaskFile* on = nullptr);

}  // namespace rarl

#pragma once
// A finished run loaded with its trained agents, whatever its kind: the one way every command,
// the service and the Python module read a run folder with its policies.
#include <filesystem>

#include "core/run_folder.hpp"

namespace rarl {

// InputError when `dir` is not a finished run or its policy does not fit its own network.
TrainedRun load_trained_run(const std::filesystem::path& dir);
TrainedRun load_trained_run(RunFolder folder);

}  // namespace rarl

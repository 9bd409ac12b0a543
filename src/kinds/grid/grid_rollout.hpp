#pragma once
// `rarl rollout` on a grid task: the scripted letters of each agent played a time step at a
// time, one JSON line per agent action (or a table row), then a summary line.
#include <iosfwd>

#include "core/kind.hpp"
#include "kinds/grid/grid_task.hpp"

namespace rarl {

// InputError for a request the grid cannot play (a missing script, --human alone, ...).
void grid_rollout(const GridTask& task, const RolloutRequest& request, std::ostream& out);

}  // namespace rarl

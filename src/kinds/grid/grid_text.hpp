#pragma once
// The task drawn for a terminal: the grid with state ids, starts and terminals, then the
// rewards, rules and labels, so `rarl task show` answers "what does this task say?" at a glance.
#include <string>

#include "kinds/grid/grid_task.hpp"

namespace rarl {

std::string draw_task(const GridTask& task, bool color);

}  // namespace rarl

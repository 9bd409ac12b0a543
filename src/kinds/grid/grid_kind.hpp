#pragma once
// The grid world of the paper as a kind of task (core/kind.hpp): task files without `kind:`
// or with `kind: grid`.
#include "core/kind.hpp"
#include "kinds/grid/grid_task.hpp"

namespace rarl {

const Kind& grid_kind();

// A grid task as a task of any kind.
inline TaskFile grid_task_file(GridTask task) { return TaskFile(grid_kind(), std::move(task)); }

}  // namespace rarl

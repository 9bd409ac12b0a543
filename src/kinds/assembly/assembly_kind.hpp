#pragma once
// The shared-state assembly model (docs/assembly-model.md) as a kind of task (core/kind.hpp):
// task files with `kind: assembly`.
#include "core/kind.hpp"
#include "kinds/assembly/assembly_task.hpp"

namespace rarl {

const Kind& assembly_kind();

// An assembly task as a task of any kind.
inline TaskFile assembly_task_file(AssemblyTask task) { return TaskFile(assembly_kind(), std::move(task)); }

}  // namespace rarl

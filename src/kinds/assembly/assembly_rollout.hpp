#pragma once
// `rarl rollout` on an assembly task: one JSON line per applied action and per work that ends,
// then a summary line (or the same as a table with --format text).
#include <iosfwd>

#include "core/kind.hpp"
#include "kinds/assembly/assembly_task.hpp"

namespace rarl {

void assembly_rollout(const AssemblyTask& task, const RolloutRequest& request, std::ostream& out);

}  // namespace rarl

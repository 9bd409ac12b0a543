#pragma once
// An assembly task described for a terminal: `rarl task show` and `rarl task validate`.
#include <string>

#include "kinds/assembly/assembly_task.hpp"

namespace rarl {

// "gearbox: assembly of 5 operations (1 robot-only, 1 human-only), 5 precedence arcs, ..."
std::string assembly_summary(const AssemblyTask& task);
// The operations and their precedence, the levels of the graph, the critical path, budgets, rules.
std::string draw_assembly(const AssemblyTask& task);

}  // namespace rarl

#pragma once
// The assembly kind's own commands: `rarl assembly import | generate | solve | gantt | graph`
// (real and synthetic products, their exact values, and pictures of their schedules and
// precedence graphs). Each works on assembly tasks only.
#include <CLI/CLI.hpp>

#include <vector>

#include "cli/commands.hpp"
#include "cli/task_options.hpp"
#include "kinds/assembly/assembly_task.hpp"

namespace rarl::cli {

void add_assembly_commands(CLI::App& app, std::vector<Command>& commands);
// `rarl assembly gantt` and `rarl assembly graph`, added under `assembly`.
void add_assembly_picture_commands(CLI::App& assembly, std::vector<Command>& commands);

// The task file an assembly command was given: an InputError when there is none, or it is of
// another kind.
AssemblyTask load_assembly(const TaskOptions& task);

}  // namespace rarl::cli

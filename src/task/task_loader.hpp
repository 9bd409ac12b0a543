#pragma once
// Loading and validating task files. Every problem is an InputError naming the file, line and
// column, what is wrong and what was expected; a Task that comes back is valid.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "task/task.hpp"
#include "util/override.hpp"

namespace rarl {

// The paper's case study (tasks/workcell.yaml, compiled in), optionally with overrides.
Task builtin_task(std::span<const Override> overrides = {});
std::string_view builtin_task_text();
inline constexpr std::string_view kBuiltinSource = "<built-in workcell>";

// A task file. Keys it leaves out take the case study's values; a file that gives its own
// `grid` must also give `terminals`, `designated` and `start` (they name its states).
Task load_task_file(const std::string& path, std::span<const Override> overrides = {});

// The same, from text already in memory; `source` names it in error messages.
Task load_task_text(std::string_view text, const std::string& source,
                    std::span<const Override> overrides = {});

// The task as a complete task file; load_task_text reads it back to an equal Task.
std::string to_yaml(const Task& task);

}  // namespace rarl

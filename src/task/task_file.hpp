#pragma once
// A task file of either kind: `kind: grid` (the default, the paper's grid world) or
// `kind: assembly` (the shared-state assembly model). Commands that take any task load it here.
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "task/assembly_task.hpp"
#include "task/task.hpp"
#include "util/override.hpp"

namespace rarl {

enum class TaskKind : uint8_t { grid, assembly };
std::string_view name_of(TaskKind k);

using AnyTask = std::variant<Task, AssemblyTask>;
inline TaskKind kind_of(const AnyTask& t) { return t.index() == 0 ? TaskKind::grid : TaskKind::assembly; }
inline const std::string& name_of(const AnyTask& t) {
  return std::visit([](const auto& task) -> const std::string& { return task.name; }, t);
}

// The kind the text declares; a file without `kind` is a grid. Throws InputError on a `kind`
// that is neither; any other problem is left to the loader of the kind.
TaskKind declared_kind(std::string_view text, const std::string& source);

AnyTask load_any_task_text(std::string_view text, const std::string& source, std::span<const Override> overrides = {});
AnyTask load_any_task_file(const std::string& path, std::span<const Override> overrides = {});

std::string to_yaml(const AnyTask& task);

}  // namespace rarl

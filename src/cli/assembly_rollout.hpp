#pragma once
// `rarl rollout` on an assembly task: one JSON line per applied action and per work that ends,
// then a summary line (or the same as a table with --format text).
#include <optional>
#include <string>

#include "task/assembly_task.hpp"

namespace rarl::cli {

int assembly_rollout(const AssemblyTask& task, const std::optional<std::string>& robot,
                     const std::optional<std::string>& human, bool text);

}  // namespace rarl::cli

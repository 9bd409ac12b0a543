#pragma once
// Loading and validating grid task files. Every problem is an InputError naming the file, line and
// column, what is wrong and what was expected; a GridTask that comes back is valid.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kinds/grid/grid_task.hpp"
#include "util/override.hpp"

namespace YAML {
class Node;
}

namespace rarl {

// The paper's case study (tasks/workcell.yaml, compiled in: core/task_file.hpp), optionally
// with overrides.
GridTask builtin_grid_task(std::span<const Override> overrides = {});

// A grid task file. Keys it leaves out take the case study's values; a file that gives its own
// `grid` must also give `terminals`, `designated` and `start` (they name its states).
GridTask load_grid_file(const std::string& path, std::span<const Override> overrides = {});

// The same, from text already in memory; `source` names it in error messages. `document`: the
// text's YAML document when the caller has loaded it already (util/yaml_reader.hpp).
GridTask load_grid_text(std::string_view text, const std::string& source, std::span<const Override> overrides = {},
                        const YAML::Node* document = nullptr);

// The task as a complete task file; load_grid_text reads it back to an equal GridTask.
std::string to_yaml(const GridTask& task);

}  // namespace rarl

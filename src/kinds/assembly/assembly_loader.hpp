#pragma once
// Loading and validating `kind: assembly` task files with the same strictness as grid files:
// every problem is an InputError at its line and column; a precedence cycle names the cycle.
#include <span>
#include <string>
#include <string_view>

#include "kinds/assembly/assembly_task.hpp"
#include "util/override.hpp"

namespace YAML {
class Node;
}

namespace rarl {

// `document`: the text's YAML document when the caller has loaded it already (util/yaml_reader.hpp).
AssemblyTask load_assembly_text(std::string_view text, const std::string& source, std::span<const Override> overrides = {},
                                const YAML::Node* document = nullptr);
AssemblyTask load_assembly_file(const std::string& path, std::span<const Override> overrides = {});

// The task as a complete assembly file; load_assembly_text reads it back to an equal task.
std::string to_yaml(const AssemblyTask& task);

// Checks an operation id as the file format allows it ("" when fine, else what is wrong).
std::string check_operation_id(std::string_view id);

}  // namespace rarl

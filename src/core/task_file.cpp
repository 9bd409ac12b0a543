#include "core/task_file.hpp"

#include <yaml-cpp/yaml.h>

#include "core/kind.hpp"
#include "core/kind_registry.hpp"
#include "util/input_error.hpp"
#include "util/text_file.hpp"

namespace rarl {

extern const char* const kBuiltinTaskYaml;  // generated from tasks/workcell.yaml

std::string_view builtin_task_text() { return kBuiltinTaskYaml; }

TaskFile load_task_text(std::string_view text, const std::string& source, std::span<const Override> overrides) {
  for (const auto& o : overrides)
    if (o.key == "kind")
      throw InputError({o.label(), 0, 0}, "the kind of a task cannot be set", "expected a task file of the kind wanted");
  check_text(text, source);
  // Loaded once: its `kind:` is read from it, then its kind's loader reads the rest.
  YAML::Node document;
  bool loaded = true;
  try {
    document = YAML::Load(std::string(text));
  } catch (const YAML::Exception&) {
    loaded = false;  // the loader reports the syntax error with its location
  }
  const YAML::Node* yaml = loaded ? &document : nullptr;
  return declared_kind(yaml, source).load(text, source, overrides, yaml);
}

TaskFile load_task_file(const std::string& path, std::span<const Override> overrides) {
  return load_task_text(read_text_file(path, "task"), path, overrides);
}

TaskFile builtin_task(std::span<const Override> overrides) {
  return load_task_text(builtin_task_text(), std::string(kBuiltinSource), overrides);
}

std::string to_yaml(const TaskFile& task) { return task.kind().to_yaml(task); }

const TaskFile& expect_kind(const TaskFile& task, std::string_view kind, const std::string& source) {
  if (task.kind().name() != kind)
    throw InputError({source, 0, 0}, "is a task of kind " + std::string(task.kind().name()),
                     "expected a task file with kind: " + std::string(kind));
  return task;
}

}  // namespace rarl

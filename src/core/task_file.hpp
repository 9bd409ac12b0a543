#pragma once
// A task of any kind, as a task file gives it: the kind that reads it (chosen by the file's
// `kind:`, a grid when it names none) and that kind's own task (a GridTask, an AssemblyTask),
// which only the kind's code reads. Commands that take any task load it here; the paper's case
// study (tasks/workcell.yaml, compiled in) is the default.
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>

#include "util/override.hpp"

namespace rarl {

class Kind;

class TaskFile {
 public:
  template <class T>
  TaskFile(const Kind& kind, T task)
      : kind_(&kind), name_(task.name), task_(std::make_shared<const T>(std::move(task))), type_(&typeid(T)) {}

  const Kind& kind() const { return *kind_; }
  const std::string& name() const { return name_; }
  // The kind's own task. Asking for another type than the kind stores is a bug.
  template <class T>
  const T& as() const {
    if (*type_ != typeid(T)) throw std::logic_error("TaskFile::as: this task is not a " + std::string(typeid(T).name()));
    return *static_cast<const T*>(task_.get());
  }

 private:
  const Kind* kind_;
  std::string name_;
  std::shared_ptr<const void> task_;  // immutable, so copies share it
  const std::type_info* type_;
};

// Every problem is an InputError naming the file, line and column. `kind` cannot be overridden.
TaskFile load_task_text(std::string_view text, const std::string& source, std::span<const Override> overrides = {});
TaskFile load_task_file(const std::string& path, std::span<const Override> overrides = {});

// The paper's case study, optionally with overrides.
TaskFile builtin_task(std::span<const Override> overrides = {});
std::string_view builtin_task_text();
inline constexpr std::string_view kBuiltinSource = "<built-in workcell>";

// The task as a complete task file of its kind; load_task_text reads it back to an equal task.
std::string to_yaml(const TaskFile& task);

// `task` itself when it is of the kind named `kind`, else an InputError naming `source`: for
// commands that work on one kind of task only (rarl assembly ..., rarl reproduce --suite).
const TaskFile& expect_kind(const TaskFile& task, std::string_view kind, const std::string& source);

}  // namespace rarl

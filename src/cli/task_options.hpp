#pragma once
// `--task FILE` and `--set KEY=VALUE`, shared by every command that works on a task.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "task/task.hpp"
#include "task/task_file.hpp"
#include "util/override.hpp"

namespace rarl::cli {

struct TaskOptions {
  std::string file;               // empty: the built-in case study
  std::vector<std::string> sets;  // "KEY=VALUE"
  bool takes_train_settings = false;  // rarl train and reproduce also take --set train.KEY=VALUE

  void add_to(CLI::App& app, bool positional = false);
  AnyTask load_any() const;  // a grid or an assembly task; throws InputError, ignoring train.* settings
  Task load() const;         // a grid task: an assembly task is an InputError for this command
  AssemblyTask load_assembly() const;  // an assembly task: a grid task (or none) is an InputError
  // The `--set train.KEY=VALUE` settings, for the training config.
  std::vector<Override> train_overrides() const;
  std::string source() const;
};

}  // namespace rarl::cli

#pragma once
// `--task FILE` and `--set KEY=VALUE`, shared by every command that works on a task.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "core/task_file.hpp"
#include "util/override.hpp"

namespace rarl::cli {

struct TaskOptions {
  std::string file;               // empty: the built-in case study
  std::vector<std::string> sets;  // "KEY=VALUE"
  bool takes_train_settings = false;  // rarl train and reproduce also take --set train.KEY=VALUE

  // `repeatable` (rarl train): --task may be given more than once; the first is the task, the
  // others land in `more`.
  void add_to(CLI::App& app, bool positional = false, bool repeatable = false);
  std::vector<std::string> more;
  TaskFile load() const;  // a task of any kind; throws InputError, ignoring train.* settings
  // The `--set` settings of the task (train.* left out, and refused where nothing is trained).
  std::vector<Override> task_overrides() const;
  // The `--set train.KEY=VALUE` settings, for the training config.
  std::vector<Override> train_overrides() const;
};

}  // namespace rarl::cli

#pragma once
// `--task FILE` and `--set KEY=VALUE`, shared by every command that works on a task.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "task/task.hpp"

namespace rarl::cli {

struct TaskOptions {
  std::string file;               // empty: the built-in case study
  std::vector<std::string> sets;  // "KEY=VALUE"

  void add_to(CLI::App& app, bool positional = false);
  Task load() const;  // throws InputError
  std::string source() const;
};

}  // namespace rarl::cli

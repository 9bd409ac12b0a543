#pragma once
// The subcommands of `rarl`. Each adds itself to the app and returns what to run once parsing
// has chosen it; main() runs it and turns InputError into exit code 2.
#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace rarl::cli {

struct Command {
  CLI::App* app;
  std::function<int()> run;
};

void add_task_commands(CLI::App& app, std::vector<Command>& commands);
void add_rollout_command(CLI::App& app, std::vector<Command>& commands);
void add_train_command(CLI::App& app, std::vector<Command>& commands);
void add_eval_command(CLI::App& app, std::vector<Command>& commands);
void add_picture_commands(CLI::App& app, std::vector<Command>& commands);
void add_reproduce_command(CLI::App& app, std::vector<Command>& commands);
void add_serve_command(CLI::App& app, std::vector<Command>& commands);

}  // namespace rarl::cli

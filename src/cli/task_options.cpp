#include "cli/task_options.hpp"

#include "util/input_error.hpp"

namespace rarl::cli {

void TaskOptions::add_to(CLI::App& app, bool positional, bool repeatable) {
  const char* help = "task file (YAML); default: the built-in workcell case study";
  if (positional)
    app.add_option("file", file, help);
  else if (repeatable)
    app.add_option_function<std::vector<std::string>>(
           "--task",
           [this](const std::vector<std::string>& files) {
             file = files.front();
             more.assign(files.begin() + 1, files.end());
           },
           "task file (YAML); default: the built-in workcell case study. Assembly: repeated, or a folder of task "
           "files, trains across them all (the first, in name order, is the run's task; the others as --products)")
        ->type_name("FILE|DIR");
  else
    app.add_option("--task", file, help)->type_name("FILE");
  app.add_option("--set", sets,
                 "override a task value, e.g. --set rules.explored_by=any --set rewards.collision.robot=2")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

// --set KEY=VALUE changes the training config for train.* keys, the task otherwise.
static bool is_train_setting(const std::string& s) { return s.rfind("train.", 0) == 0; }

std::vector<Override> TaskOptions::train_overrides() const {
  std::vector<Override> out;
  for (const auto& s : sets)
    if (is_train_setting(s)) out.push_back(parse_override(s));
  return out;
}

std::vector<Override> TaskOptions::task_overrides() const {
  std::vector<Override> overrides;
  for (const auto& s : sets) {
    if (!is_train_setting(s)) overrides.push_back(parse_override(s));
    else if (!takes_train_settings)
      throw InputError({"--set " + s, 0, 0}, "a training setting here, where nothing is trained",
                       "expected task keys such as rules.turns; train.* keys belong to rarl train and rarl reproduce");
  }
  return overrides;
}

TaskFile TaskOptions::load() const {
  const std::vector<Override> overrides = task_overrides();
  if (file.empty()) return builtin_task(overrides);
  return load_task_file(file, overrides);
}

}  // namespace rarl::cli

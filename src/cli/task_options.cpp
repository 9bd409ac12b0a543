#include "cli/task_options.hpp"

#include "task/task_loader.hpp"
#include "util/input_error.hpp"

namespace rarl::cli {

void TaskOptions::add_to(CLI::App& app, bool positional) {
  const char* help = "task file (YAML); default: the built-in workcell case study";
  if (positional)
    app.add_option("file", file, help);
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

AnyTask TaskOptions::load_any() const {
  std::vector<Override> overrides;
  for (const auto& s : sets) {
    if (!is_train_setting(s)) overrides.push_back(parse_override(s));
    else if (!takes_train_settings)
      throw InputError({"--set " + s, 0, 0}, "a training setting here, where nothing is trained",
                       "expected task keys such as rules.turns; train.* keys belong to rarl train and rarl reproduce");
  }
  if (file.empty()) return builtin_task(overrides);
  return load_any_task_file(file, overrides);
}

Task TaskOptions::load() const {
  AnyTask t = load_any();
  if (kind_of(t) == TaskKind::assembly)
    throw InputError({file, 0, 0}, "is an assembly task, and this command works on grid tasks",
                     "expected a grid task file; for assemblies use rarl task, rarl rollout and rarl assembly");
  return std::get<Task>(std::move(t));
}

AssemblyTask TaskOptions::load_assembly() const {
  if (file.empty())
    throw InputError({"task", 0, 0}, "no task file given", "expected an assembly task file, such as tasks/gearbox_assembly.yaml");
  AnyTask t = load_any();
  if (kind_of(t) != TaskKind::assembly)
    throw InputError({file, 0, 0}, "is a grid task", "expected an assembly task file (kind: assembly)");
  return std::get<AssemblyTask>(std::move(t));
}

std::string TaskOptions::source() const { return file.empty() ? std::string(kBuiltinSource) : file; }

}  // namespace rarl::cli

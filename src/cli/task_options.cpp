#include "cli/task_options.hpp"

#include "task/task_loader.hpp"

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

Task TaskOptions::load() const {
  std::vector<Override> overrides;
  for (const auto& s : sets) overrides.push_back(parse_override(s));
  return file.empty() ? builtin_task(overrides) : load_task_file(file, overrides);
}

std::string TaskOptions::source() const { return file.empty() ? std::string(kBuiltinSource) : file; }

}  // namespace rarl::cli

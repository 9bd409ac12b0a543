// `rarl task validate FILE...` and `rarl task show [FILE]`.
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/task_options.hpp"
#include "core/kind.hpp"
#include "core/kind_registry.hpp"
#include "util/input_error.hpp"

namespace rarl::cli {
namespace {

bool use_color(const std::string& when) {
  if (when == "always") return true;
  if (when == "never") return false;
  return isatty(STDOUT_FILENO) && std::getenv("NO_COLOR") == nullptr;
}

}  // namespace

void add_task_commands(CLI::App& app, std::vector<Command>& commands) {
  CLI::App* task = app.add_subcommand("task", "check and look at task files");
  task->require_subcommand(1);

  struct Validate {
    std::vector<std::string> files;
    std::vector<std::string> sets;
  };
  auto v = std::make_shared<Validate>();
  CLI::App* validate = task->add_subcommand("validate", "check task files; prints one located error per bad file");
  validate->add_option("files", v->files, "task files (YAML)")->required();
  validate->add_option("--set", v->sets, "override a task value before checking")->type_name("KEY=VALUE");
  validate->footer("Examples:\n  rarl task validate tasks/workcell.yaml\n  rarl task validate tasks/*.yaml\n"
                   "Files of every kind (" + kind_names() + ") alike. Exit code 0 when all files are valid, 2 otherwise.");
  commands.push_back({validate, [v] {
                        int status = 0;
                        for (const auto& f : v->files) {
                          try {
                            const TaskFile t = TaskOptions{f, v->sets}.load();
                            std::cout << f << ": ok (" << t.kind().summary(t) << ")\n";
                          } catch (const InputError& e) {
                            std::cerr << "error: " << e.what() << "\n";
                            status = 2;
                          }
                        }
                        return status;
                      }});

  struct Show {
    TaskOptions task;
    std::string color = "auto";
  };
  auto s = std::make_shared<Show>();
  CLI::App* show = task->add_subcommand(
      "show", "describe a task: a grid with ids, starts and terminals, or an assembly's operations and precedence");
  s->task.add_to(*show, /*positional=*/true);
  show->add_option("--color", s->color, "colour the grid: auto (when a terminal), always or never")
      ->check(CLI::IsMember({"auto", "always", "never"}));
  show->footer("Examples:\n  rarl task show                       the built-in case study\n"
               "  rarl task show tasks/workcell.yaml --set start.robot=3\n"
               "  rarl task show tasks/gearbox_assembly.yaml --set human.mistakes=2");
  commands.push_back({show, [s] {
                        const TaskFile t = s->task.load();
                        std::cout << t.kind().draw(t, use_color(s->color));
                        return 0;
                      }});
}

}  // namespace rarl::cli

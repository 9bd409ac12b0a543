// `rarl task validate FILE...` and `rarl task show [FILE]`.
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "cli/assembly_text.hpp"
#include "cli/commands.hpp"
#include "cli/grid_text.hpp"
#include "cli/task_options.hpp"
#include "task/task_loader.hpp"
#include "util/input_error.hpp"

namespace rarl::cli {
namespace {

bool use_color(const std::string& when) {
  if (when == "always") return true;
  if (when == "never") return false;
  return isatty(STDOUT_FILENO) && std::getenv("NO_COLOR") == nullptr;
}

std::string grid_summary(const Task& t) {
  std::string designated;
  for (StateId s : t.designated) designated += (designated.empty() ? "" : ", ") + std::to_string(s);
  return t.name + ": " + std::to_string(t.rows) + " x " + std::to_string(t.cols) + " grid, " +
         std::to_string(t.num_states()) + " states, " + std::to_string(t.terminals.size()) +
         " terminals, designated " + designated;
}

std::string summary(const AnyTask& t) {
  if (const Task* grid = std::get_if<Task>(&t)) return grid_summary(*grid);
  return assembly_summary(std::get<AssemblyTask>(t));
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
                   "Grid and assembly (kind: assembly) files alike. Exit code 0 when all files are valid, 2 otherwise.");
  commands.push_back({validate, [v] {
                        int status = 0;
                        for (const auto& f : v->files) {
                          try {
                            const AnyTask t = TaskOptions{f, v->sets}.load_any();
                            std::cout << f << ": ok (" << summary(t) << ")\n";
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
                        const AnyTask t = s->task.load_any();
                        if (const Task* grid = std::get_if<Task>(&t)) std::cout << draw_task(*grid, use_color(s->color));
                        else std::cout << draw_assembly(std::get<AssemblyTask>(t));
                        return 0;
                      }});
}

}  // namespace rarl::cli

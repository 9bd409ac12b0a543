// `rarl rollout`: plays scripted actions through the game and prints every agent action as a
// JSON line, then a summary line. The shared tool of tests, users and debugging.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/task_options.hpp"
#include "core/kind.hpp"

namespace rarl::cli {
namespace {

struct Rollout {
  TaskOptions task;
  RolloutRequest request;
  std::string format = "jsonl";

  int run() {
    const TaskFile t = task.load();
    request.text = format == "text";
    t.kind().rollout(t, request, std::cout);
    return 0;
  }
};

}  // namespace

void add_rollout_command(CLI::App& app, std::vector<Command>& commands) {
  auto r = std::make_shared<Rollout>();
  CLI::App* cmd = app.add_subcommand("rollout", "play scripted actions and print each agent action as JSON Lines (grid or assembly)");
  r->task.add_to(*cmd);
  cmd->add_option("--mode", r->request.mode,
                  "single (robot alone), single-human (human alone) or multi (both); "
                  "default: multi when --human is given, else single")
      ->check(CLI::IsMember({"single", "single-human", "multi"}));
  cmd->add_option("--robot", r->request.robot,
                  "the robot's actions: on a grid, letters U D L R W (spaces and commas ignored); on an assembly, "
                  "tokens start:ID, rework:ID, hold:ID, wait, await separated by commas")
      ->type_name("ACTIONS");
  cmd->add_option("--human", r->request.human, "the human's actions, as for --robot")->type_name("ACTIONS");
  cmd->add_option("--format", r->format, "jsonl (one JSON object per line, the default) or text (a table)")
      ->check(CLI::IsMember({"jsonl", "text"}));
  cmd->footer(
      "Each line: step, agent, action, from and to ([row, col], 1-based), state, events, reward,\n"
      "shaped_reward, terminated, truncated; the last line is the summary. Records come human first.\n"
      "The rollout stops when the episode ends or an acting agent runs out of actions.\n\n"
      "Examples:\n"
      "  rarl rollout --robot DDRRDDD                       the red path, robot alone\n"
      "  rarl rollout --mode multi --human DRRDDD --robot DDRRDDD\n"
      "  rarl rollout --human UU --robot W --set rules.turns=simultaneous\n\n"
      "On an assembly task (kind: assembly) each agent's tokens are taken in turn whenever it decides;\n"
      "each line: t, agent, action, op, event (start, mistake, finish, defective, rework, hold, wait,\n"
      "delay), mistakes_left, delay_left, reward; the summary has makespan (null unless complete),\n"
      "terminated, truncated, mistakes_used, delay_used and returns. An action the rules refuse is an\n"
      "error (exit code 2) and nothing of it is printed.\n"
      "  rarl rollout --task tasks/gearbox_assembly.yaml --human start:housing,wait --robot wait,start:shaft");
  commands.push_back({cmd, [r] { return r->run(); }});
}

}  // namespace rarl::cli

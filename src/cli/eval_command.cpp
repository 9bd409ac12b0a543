// `rarl eval RUN`: how a trained robot behaves, as text or JSON.
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "eval/evaluate.hpp"

namespace rarl::cli {
namespace {

struct Eval {
  std::string run;
  int episodes = 100;
  bool greedy = false, json = false;

  int run_it() const {
    TrainedRun r = load_run(run);
    const Evaluation ev = evaluate_robot_alone(r.task, *r.robot, episodes, greedy);
    if (json) {
      nlohmann::ordered_json j;
      j["run"] = run;
      j["episodes"] = ev.episodes;
      j["greedy"] = ev.greedy;
      nlohmann::ordered_json terminals = nlohmann::ordered_json::object();
      for (const auto& [s, n] : ev.robot.terminals) terminals[std::to_string(s)] = static_cast<double>(n) / ev.episodes;
      j["robot"] = {{"terminal_rate", terminals},
                    {"no_terminal_rate", static_cast<double>(ev.robot.no_terminal) / ev.episodes},
                    {"mean_return", ev.robot.mean_return},
                    {"mean_length", ev.robot.mean_length},
                    {"sequence", ev.sequence}};
      std::cout << j.dump(2) << "\n";
      return 0;
    }
    std::cout << fmt::format("{} episodes, {} actions, task '{}'\n\nrobot:\n", ev.episodes,
                             ev.greedy ? "greedy" : "sampled", r.task.name);
    for (const auto& [s, n] : ev.robot.terminals)
      std::cout << fmt::format("  terminal {:>3}: {:5.1f}% of episodes{}\n", s, 100.0 * n / ev.episodes,
                               r.task.is_designated(s) ? "  (the correct product)" : "");
    if (ev.robot.no_terminal)
      std::cout << fmt::format("  no terminal: {:5.1f}% (truncated)\n", 100.0 * ev.robot.no_terminal / ev.episodes);
    std::cout << fmt::format("  mean return {:.2f}, mean length {:.1f} steps\n\nassembly sequence (first episode):\n  ",
                             ev.robot.mean_return, ev.robot.mean_length);
    for (size_t i = 0; i < ev.sequence.size(); ++i) {
      if (i == 0) {
        std::cout << ev.sequence[0];
        continue;
      }
      const Label* l = r.task.label(ev.sequence[i - 1], ev.sequence[i]);
      std::cout << " -> " << ev.sequence[i] << (l ? fmt::format(" ({})", name_of(l->agent)) : "");
    }
    std::cout << "\n";
    return 0;
  }
};

}  // namespace

void add_eval_command(CLI::App& app, std::vector<Command>& commands) {
  auto e = std::make_shared<Eval>();
  CLI::App* cmd = app.add_subcommand("eval", "evaluate a trained run: terminals reached, returns, the learned sequence");
  cmd->add_option("run", e->run, "the run folder written by rarl train")->required();
  cmd->add_option("--episodes", e->episodes, "episodes to play")->check(CLI::Range(1, 1000000));
  cmd->add_flag("--greedy", e->greedy, "take the most probable action instead of sampling");
  cmd->add_flag("--json", e->json, "print JSON instead of text");
  cmd->footer("Example:\n  rarl eval runs/workcell-single-seed1 --greedy\n"
              "The labels in parentheses say which agent Figure 2 assigns each transition to.");
  commands.push_back({cmd, [e] { return e->run_it(); }});
}

}  // namespace rarl::cli

// `rarl eval RUN [--human MODEL]`: how a trained robot behaves, alone or against a human model.
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "core/kind.hpp"
#include "rl/trained_run.hpp"
#include "util/input_error.hpp"

namespace rarl::cli {
namespace {

struct Eval {
  std::vector<std::string> runs;
  std::string task_file;  // --task: play this task instead of each run's own
  EvalRequest request;

  int run_it() {
    if (!request.matrix && runs.size() != 1)
      throw InputError({"eval", 0, 0}, std::to_string(runs.size()) + " runs given", "expected one run, or --matrix for several");
    std::optional<TaskFile> other;
    if (!task_file.empty()) other = load_task_file(task_file);
    std::vector<TrainedRun> loaded;
    for (const auto& r : runs) {
      loaded.push_back(load_trained_run(r, other ? &*other : nullptr));
      if (&loaded.back().kind() != &loaded.front().kind())
        throw InputError({r, 0, 0}, "was trained on a task of kind " + std::string(loaded.back().kind().name()),
                         "expected runs of one kind; the first is of kind " + std::string(loaded.front().kind().name()));
    }
    request.progress = [](const std::string& line) { std::cerr << line << "\n"; };
    loaded.front().kind().evaluate(loaded, request, std::cout);
    return 0;
  }
};

}  // namespace

void add_eval_command(CLI::App& app, std::vector<Command>& commands) {
  auto e = std::make_shared<Eval>();
  CLI::App* cmd = app.add_subcommand("eval", "evaluate a trained run: terminals reached, returns, the learned sequence");
  cmd->add_option("runs", e->runs, "the run folder(s) written by rarl train")->required();
  cmd->add_flag("--matrix", e->request.matrix,
                "robustness: every human model (the trained adversary of the first adversarial run among those "
                "given, random, wrong-terminal, noisy-expert, yielding, turn-back, stubborn) against each run's robot; "
                "'wrong' is the share of episodes that ended at a wrong product");
  cmd->add_option("--human", e->request.human,
                  "play against a human model. Grid: trained (adversarial runs' default), random, wrong-terminal[:ID], "
                  "noisy-expert[:EPS], yielding[:N], turn-back, stubborn or scripted:ACTIONS. Assembly: trained (adversarial runs' default), "
                  "cooperative (otherwise the default), random, sloppy[:P], slow[:P] or worst-case (the exact best "
                  "response to the greedy robot: prints its T_worst)")
      ->type_name("MODEL");
  cmd->add_option("--task", e->task_file,
                  "play this task instead of the run's own: a graph-policy run (train.network: graph) on a product it "
                  "never saw, zero-shot; the rest of the command as usual")
      ->type_name("FILE");
  cmd->add_flag("--certify", e->request.certify,
                "assembly runs: T_nom, T_rob(K, D), the learned robot's makespan with the cooperative human and its "
                "T_worst, and the baselines', side by side");
  cmd->add_option("--gantt", e->request.gantt, "assembly runs: draw the first episode as a Gantt chart (PNG and SVG)")
      ->type_name("FILE");
  cmd->add_option("--max-states", e->request.max_states, "assembly runs: the exact programme's state limit; default 4000000")
      ->check(CLI::Range(int64_t{1}, int64_t{1'000'000'000}));
  cmd->add_option("--milp-seconds", e->request.milp_seconds, "assembly runs, --certify: the MILP's time limit; default 10")
      ->check(CLI::Range(0.1, 86400.0));
  cmd->add_option("--threads", e->request.threads,
                  "assembly runs, --certify and --human worst-case: ask the robot's network on this many threads "
                  "(the same answers with any number); default 1")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--episodes", e->request.episodes, "episodes to play")->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", e->request.seed, "seed of the random human models");
  cmd->add_flag("--greedy", e->request.greedy, "take the most probable action instead of sampling");
  cmd->add_flag("--json", e->request.json, "print JSON instead of text");
  cmd->footer("Examples:\n  rarl eval runs/workcell-single-seed1 --greedy\n"
              "  rarl eval runs/workcell-adversarial-seed1 --greedy --human wrong-terminal\n"
              "  rarl eval runs/workcell-single-seed1 runs/workcell-adversarial-seed1 --matrix --greedy\n"
              "  rarl eval runs/gearbox --certify            an assembly run: its certification table\n"
              "  rarl eval runs/gearbox --human worst-case --gantt worst.png\n"
              "  rarl eval runs/generalist --task tasks/drive_unit.yaml --certify   zero-shot, a graph policy\n"
              "The labels in parentheses say which agent Figure 2 assigns each transition to.");
  commands.push_back({cmd, [e] { return e->run_it(); }});
}

}  // namespace rarl::cli

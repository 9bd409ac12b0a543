// `rarl eval RUN [--human MODEL]`: how a trained robot behaves, alone or against a human model.
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/assembly_eval_command.hpp"
#include "cli/commands.hpp"
#include "eval/evaluate.hpp"
#include "eval/human_model.hpp"
#include "rl/trainer.hpp"
#include "util/input_error.hpp"

namespace rarl::cli {
namespace {

using Json = nlohmann::ordered_json;

Json agent_json(const AgentEvaluation& a, int episodes) {
  Json terminals = Json::object();
  for (const auto& [s, n] : a.terminals) terminals[std::to_string(s)] = static_cast<double>(n) / episodes;
  return {{"terminal_rate", terminals},
          {"no_terminal_rate", static_cast<double>(a.no_terminal) / episodes},
          {"mean_return", a.mean_return},
          {"mean_length", a.mean_length}};
}

std::string agent_text(const char* who, const AgentEvaluation& a, const Task& t, int episodes) {
  std::string out = fmt::format("{}:\n", who);
  for (const auto& [s, n] : a.terminals)
    out += fmt::format("  terminal {:>3}: {:5.1f}% of episodes{}\n", s, 100.0 * n / episodes,
                       t.is_designated(s) ? "  (the correct product)" : "");
  if (a.no_terminal) out += fmt::format("  no terminal: {:5.1f}%\n", 100.0 * a.no_terminal / episodes);
  out += fmt::format("  mean return {:.2f}\n", a.mean_return);
  return out;
}

// Robustness: every human model against each run's robot, one row per pair.
int robustness_matrix(const std::vector<std::string>& runs, int episodes, uint64_t seed, bool greedy, bool json) {
  std::vector<TrainedRun> loaded;
  for (const auto& r : runs) loaded.push_back(load_run(r));
  // The trained adversary: the human of the first adversarial run among those given.
  Learner* adversary = nullptr;
  for (auto& r : loaded)
    if (r.human && !adversary) adversary = r.human.get();
  std::vector<std::string> models = {"random", "wrong-terminal", "noisy-expert", "yielding", "turn-back", "stubborn"};
  if (adversary) models.insert(models.begin(), "trained");
  Json rows = Json::array();
  std::string text = fmt::format("{:<34} {:<18} {:>10} {:>7} {:>10} {:>6} {:>8} {:>8}  {}\n", "robot (run)", "human model",
                                 "completion", "steps", "collisions", "wrong", "robot R", "human R", "human terminals");
  for (size_t i = 0; i < loaded.size(); ++i) {
    TrainedRun& r = loaded[i];
    for (const auto& m : models) {
      auto h = make_human_model(m, r.task, adversary, greedy, seed, "--matrix");
      const Evaluation ev = evaluate_with_human(r.task, learner_policy(*r.robot, greedy), *h, episodes, greedy);
      std::string terminals;
      for (const auto& [s, n] : ev.human.terminals) terminals += fmt::format("{}:{:.0f}% ", s, 100.0 * n / episodes);
      if (ev.human.no_terminal) terminals += fmt::format("none:{:.0f}%", 100.0 * ev.human.no_terminal / episodes);
      text += fmt::format("{:<34} {:<18} {:>9.1f}% {:>7.1f} {:>10.2f} {:>5.0f}% {:>8.2f} {:>8.2f}  {}\n", runs[i],
                          ev.human_model, 100 * ev.completion_rate, ev.mean_steps_to_completion,
                          ev.collisions_per_episode, 100 * ev.wrong_product_rate, ev.robot.mean_return,
                          ev.human.mean_return, terminals);
      Json row = {{"run", runs[i]}, {"robot_mode", r.config.mode}, {"human_model", ev.human_model},
                  {"completion_rate", ev.completion_rate}, {"mean_steps_to_completion", ev.mean_steps_to_completion},
                  {"collisions_per_episode", ev.collisions_per_episode},
                  {"wrong_product_rate", ev.wrong_product_rate}};
      row["robot"] = agent_json(ev.robot, episodes);
      row["human"] = agent_json(ev.human, episodes);
      rows.push_back(row);
    }
  }
  if (json) std::cout << Json{{"episodes", episodes}, {"greedy", greedy}, {"rows", rows}}.dump(2) << "\n";
  else std::cout << fmt::format("{} episodes per cell, {} actions\n\n", episodes, greedy ? "greedy" : "sampled") << text;
  return 0;
}

struct Eval {
  std::vector<std::string> runs;
  std::string human, gantt;
  int episodes = 100;
  uint64_t seed = 1;
  bool greedy = false, json = false, matrix = false, certify = false;
  int64_t max_states = 4'000'000;
  double milp_seconds = 10;

  int run_it() const {
    if (matrix) return robustness_matrix(runs, episodes, seed, greedy, json);
    if (runs.size() != 1)
      throw InputError({"eval", 0, 0}, std::to_string(runs.size()) + " runs given", "expected one run, or --matrix for several");
    const std::string& run = runs.front();
    if (run_files::task_kind(run) == TaskKind::assembly)
      return eval_assembly_run({run, human, gantt, episodes, seed, greedy, json, certify, max_states, milp_seconds});
    if (certify || !gantt.empty())
      throw InputError({certify ? "--certify" : "--gantt", 0, 0}, "applies to runs trained on an assembly task",
                       "expected a run of `rarl train --task ASSEMBLY.yaml`");
    TrainedRun r = load_run(run);
    const Evaluation ev = evaluate_run(r, human, episodes, greedy, seed);
    if (json) {
      Json j;
      j["run"] = run;
      j["episodes"] = ev.episodes;
      j["greedy"] = ev.greedy;
      j["human_model"] = ev.human_model.empty() ? Json(nullptr) : Json(ev.human_model);
      j["robot"] = agent_json(ev.robot, ev.episodes);
      j["robot"]["sequence"] = ev.sequence;
      if (!ev.human_model.empty()) {
        j["human"] = agent_json(ev.human, ev.episodes);
        j["completion_rate"] = ev.completion_rate;
        j["mean_steps_to_completion"] = ev.mean_steps_to_completion;
        j["collisions_per_episode"] = ev.collisions_per_episode;
        j["wrong_product_rate"] = ev.wrong_product_rate;
      }
      std::cout << j.dump(2) << "\n";
      return 0;
    }
    std::cout << fmt::format("{} episodes, {} actions, task '{}', {}\n\n", ev.episodes, ev.greedy ? "greedy" : "sampled",
                             r.task.name, ev.human_model.empty() ? "the robot alone" : "human: " + ev.human_model);
    std::cout << agent_text("robot", ev.robot, r.task, ev.episodes);
    if (ev.human_model.empty()) {
      std::cout << fmt::format("  mean length {:.1f} steps\n\nassembly sequence (first episode):\n  ", ev.robot.mean_length);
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
    std::cout << agent_text("human", ev.human, r.task, ev.episodes);
    std::cout << fmt::format("\ncompletion (both agents at the correct product): {:.1f}%, mean {:.1f} steps; "
                             "collisions per episode {:.2f}\n\nmoves of the first episode:\n",
                             100 * ev.completion_rate, ev.mean_steps_to_completion, ev.collisions_per_episode);
    for (const Move& m : ev.moves) std::cout << fmt::format("  {:>3}  {:<5} {} -> {}\n", m.step, name_of(m.agent), m.from, m.to);
    return 0;
  }
};

}  // namespace

void add_eval_command(CLI::App& app, std::vector<Command>& commands) {
  auto e = std::make_shared<Eval>();
  CLI::App* cmd = app.add_subcommand("eval", "evaluate a trained run: terminals reached, returns, the learned sequence");
  cmd->add_option("runs", e->runs, "the run folder(s) written by rarl train")->required();
  cmd->add_flag("--matrix", e->matrix,
                "robustness: every human model (the trained adversary of the first adversarial run among those "
                "given, random, wrong-terminal, noisy-expert, yielding, turn-back, stubborn) against each run's robot; "
                "'wrong' is the share of episodes that ended at a wrong product");
  cmd->add_option("--human", e->human,
                  "play against a human model. Grid: trained (adversarial runs' default), random, wrong-terminal[:ID], "
                  "noisy-expert[:EPS], yielding[:N], turn-back, stubborn or scripted:ACTIONS. Assembly: trained (adversarial runs' default), "
                  "cooperative (otherwise the default), random, sloppy[:P], slow[:P] or worst-case (the exact best "
                  "response to the greedy robot: prints its T_worst)")
      ->type_name("MODEL");
  cmd->add_flag("--certify", e->certify,
                "assembly runs: T_nom, T_rob(K, D), the learned robot's makespan with the cooperative human and its "
                "T_worst, and the baselines', side by side");
  cmd->add_option("--gantt", e->gantt, "assembly runs: draw the first episode as a Gantt chart (PNG and SVG)")
      ->type_name("FILE");
  cmd->add_option("--max-states", e->max_states, "assembly runs: the exact programme's state limit; default 4000000")
      ->check(CLI::Range(int64_t{1}, int64_t{1'000'000'000}));
  cmd->add_option("--milp-seconds", e->milp_seconds, "assembly runs, --certify: the MILP's time limit; default 10")
      ->check(CLI::Range(0.1, 86400.0));
  cmd->add_option("--episodes", e->episodes, "episodes to play")->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", e->seed, "seed of the random human models");
  cmd->add_flag("--greedy", e->greedy, "take the most probable action instead of sampling");
  cmd->add_flag("--json", e->json, "print JSON instead of text");
  cmd->footer("Examples:\n  rarl eval runs/workcell-single-seed1 --greedy\n"
              "  rarl eval runs/workcell-adversarial-seed1 --greedy --human wrong-terminal\n"
              "  rarl eval runs/workcell-single-seed1 runs/workcell-adversarial-seed1 --matrix --greedy\n"
              "  rarl eval runs/gearbox --certify            an assembly run: its certification table\n"
              "  rarl eval runs/gearbox --human worst-case --gantt worst.png\n"
              "The labels in parentheses say which agent Figure 2 assigns each transition to.");
  commands.push_back({cmd, [e] { return e->run_it(); }});
}

}  // namespace rarl::cli

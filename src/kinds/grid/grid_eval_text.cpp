#include "kinds/grid/grid_eval_text.hpp"

#include <ostream>

#include <fmt/format.h>

#include "core/json.hpp"
#include "kinds/grid/grid_eval.hpp"
#include "kinds/grid/grid_humans.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

Json agent_json(const AgentEvaluation& a, int episodes) {
  Json terminals = Json::object();
  for (const auto& [s, n] : a.terminals) terminals[std::to_string(s)] = static_cast<double>(n) / episodes;
  return {{"terminal_rate", terminals},
          {"no_terminal_rate", static_cast<double>(a.no_terminal) / episodes},
          {"mean_return", a.mean_return},
          {"mean_length", a.mean_length}};
}

std::string agent_text(const char* who, const AgentEvaluation& a, const GridTask& t, int episodes) {
  std::string out = fmt::format("{}:\n", who);
  for (const auto& [s, n] : a.terminals)
    out += fmt::format("  terminal {:>3}: {:5.1f}% of episodes{}\n", s, 100.0 * n / episodes,
                       t.is_designated(s) ? "  (the correct product)" : "");
  if (a.no_terminal) out += fmt::format("  no terminal: {:5.1f}%\n", 100.0 * a.no_terminal / episodes);
  out += fmt::format("  mean return {:.2f}\n", a.mean_return);
  return out;
}

// Robustness: every human model against each run's robot, one row per pair.
void robustness_matrix(std::span<TrainedRun> loaded, int episodes, uint64_t seed, bool greedy, bool json, std::ostream& out) {
  // The trained adversary: the human of the first adversarial run among those given.
  Policy* adversary = nullptr;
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
      auto h = make_grid_human(m, r.task().as<GridTask>(), adversary, greedy, seed, "--matrix");
      const GridEvaluation ev = evaluate_with_human(r.task().as<GridTask>(), learner_policy(*r.robot, greedy), *h, episodes, greedy);
      std::string terminals;
      for (const auto& [s, n] : ev.human.terminals) terminals += fmt::format("{}:{:.0f}% ", s, 100.0 * n / episodes);
      if (ev.human.no_terminal) terminals += fmt::format("none:{:.0f}%", 100.0 * ev.human.no_terminal / episodes);
      text += fmt::format("{:<34} {:<18} {:>9.1f}% {:>7.1f} {:>10.2f} {:>5.0f}% {:>8.2f} {:>8.2f}  {}\n", r.folder.dir.string(),
                          ev.human_model, 100 * ev.completion_rate, ev.mean_steps_to_completion,
                          ev.collisions_per_episode, 100 * ev.wrong_product_rate, ev.robot.mean_return,
                          ev.human.mean_return, terminals);
      Json row = {{"run", r.folder.dir.string()}, {"robot_mode", r.config().mode}, {"human_model", ev.human_model},
                  {"completion_rate", ev.completion_rate}, {"mean_steps_to_completion", ev.mean_steps_to_completion},
                  {"collisions_per_episode", ev.collisions_per_episode},
                  {"wrong_product_rate", ev.wrong_product_rate}};
      row["robot"] = agent_json(ev.robot, episodes);
      row["human"] = agent_json(ev.human, episodes);
      rows.push_back(row);
    }
  }
  if (json) out << Json{{"episodes", episodes}, {"greedy", greedy}, {"rows", rows}}.dump(2) << "\n";
  else out << fmt::format("{} episodes per cell, {} actions\n\n", episodes, greedy ? "greedy" : "sampled") << text;
}

}  // namespace

void evaluate_grid_runs(std::span<TrainedRun> runs, const EvalRequest& q, std::ostream& out) {
  if (q.matrix) return robustness_matrix(runs, q.episodes, q.seed, q.greedy, q.json, out);
  if (q.certify || !q.gantt.empty())
    throw InputError({q.certify ? "--certify" : "--gantt", 0, 0}, "applies to runs trained on an assembly task",
                     "expected a run of `rarl train --task ASSEMBLY.yaml`");
  TrainedRun& r = runs.front();
  const GridTask& task = r.task().as<GridTask>();
  const GridEvaluation ev = evaluate_run(r, q.human, q.episodes, q.greedy, q.seed);
  if (q.json) {
    Json j;
    j["run"] = r.folder.dir.string();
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
    out << j.dump(2) << "\n";
    return;
  }
  out << fmt::format("{} episodes, {} actions, task '{}', {}\n\n", ev.episodes, ev.greedy ? "greedy" : "sampled", task.name, ev.human_model.empty() ? "the robot alone" : "human: " + ev.human_model);
  out << agent_text("robot", ev.robot, task, ev.episodes);
  if (ev.human_model.empty()) {
    out << fmt::format("  mean length {:.1f} steps\n\nassembly sequence (first episode):\n  ", ev.robot.mean_length);
    for (size_t i = 0; i < ev.sequence.size(); ++i) {
      if (i == 0) {
        out << ev.sequence[0];
        continue;
      }
      const Label* l = task.label(ev.sequence[i - 1], ev.sequence[i]);
      out << " -> " << ev.sequence[i] << (l ? fmt::format(" ({})", name_of(l->agent)) : "");
    }
    out << "\n";
    return;
  }
  out << agent_text("human", ev.human, task, ev.episodes);
  out << fmt::format("\ncompletion (both agents at the correct product): {:.1f}%, mean {:.1f} steps; "
                     "collisions per episode {:.2f}\n\nmoves of the first episode:\n",
                     100 * ev.completion_rate, ev.mean_steps_to_completion, ev.collisions_per_episode);
  for (const GridMove& m : ev.moves) out << fmt::format("  {:>3}  {:<5} {} -> {}\n", m.step, name_of(m.agent), m.from, m.to);
}

}  // namespace rarl

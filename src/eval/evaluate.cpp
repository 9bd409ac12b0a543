#include "eval/evaluate.hpp"

#include "eval/human_model.hpp"
#include "game/game.hpp"
#include "rl/checkpoint.hpp"
#include "rl/trainer.hpp"
#include "task/task_loader.hpp"
#include "util/input_error.hpp"

namespace rarl {

namespace fs = std::filesystem;

TrainedRun load_run(const fs::path& run_dir) {
  run_files::require_run(run_dir);
  TrainedRun run{load_train_config((run_dir / run_files::kConfig).string(), {}),
                 load_task_file((run_dir / run_files::kTask).string()), nullptr, nullptr};
  const fs::path policy = run_dir / run_files::kPolicy;
  if (!fs::exists(policy))
    throw InputError({run_dir.string(), 0, 0}, "has no final policy yet (training did not finish)",
                     "expected policy.ckpt; `rarl train --resume " + run_dir.string() + "` finishes the run");
  // The network reads what it read in training: the entries that vary in the run's own game.
  const Layout layout(run.task, run.config.mode == "adversarial" ? Mode::multi : Mode::single);
  const ObservationShape shape{kNumChannels, run.task.rows, run.task.cols, layout.varying_inputs()};
  run.robot = std::make_unique<Learner>(run.config, shape);
  const Sections sections = read_checkpoint(policy);
  try {
    run.robot->load_policy(section(sections, run_files::policy_section(Agent::robot), policy));
    if (run.config.mode == "adversarial") {
      run.human = std::make_unique<Learner>(run.config, shape);
      run.human->load_policy(section(sections, run_files::policy_section(Agent::human), policy));
    }
  } catch (const std::runtime_error& e) {
    throw InputError({policy.string(), 0, 0}, e.what(), "expected the policy of the run's own network");
  }
  return run;
}

namespace {

void add_episode(AgentEvaluation& a, const EpisodeState& s, Agent who, int episodes) {
  const StateId terminal = s.agent[index_of(who)].last_terminal;
  if (terminal) ++a.terminals[terminal];
  else ++a.no_terminal;
  a.mean_return += s.returns[index_of(who)] / episodes;
  a.mean_length += static_cast<double>(s.time_step) / episodes;
}

}  // namespace

Evaluation evaluate_run(TrainedRun& run, const std::string& human_spec, int episodes, bool greedy, uint64_t seed) {
  const std::string model = !human_spec.empty() ? human_spec : run.human ? "trained" : "";
  if (model.empty()) return evaluate_robot_alone(run.task, *run.robot, episodes, greedy);
  auto human = make_human_model(model, run.task, run.human.get(), greedy, seed, "--human");
  return evaluate_with_human(run.task, learner_policy(*run.robot, greedy), *human, episodes, greedy);
}

RobotPolicy learner_policy(Learner& learner, bool greedy, Agent who) {
  return [&learner, greedy, who](const Game& g) {
    int32_t action[1];
    float log_prob[1], value[1];
    learner.act(g.observation(who), {}, 1, greedy, action, log_prob, value);
    return static_cast<Action>(action[0]);
  };
}

// One loop for both: the robot alone (no human model) or against a human model.
static Evaluation play(const Task& task, const RobotPolicy& robot, HumanModel* human, int episodes, bool greedy) {
  Evaluation ev;
  ev.episodes = episodes;
  ev.greedy = greedy;
  ev.human_model = human ? human->name() : "";
  Game game(task, human ? Mode::multi : Mode::single);
  int completed = 0, collisions = 0, wrong = 0;
  double completion_steps = 0;
  for (int e = 0; e < episodes; ++e) {
    game.reset();
    if (human) human->reset();
    if (e == 0) ev.sequence.push_back(task.start.robot);
    while (!game.over()) {
      // Both choose on the state at the start of the time step; under alternating turns the
      // robot's choice is then played on the state the human's move produced, as a cell
      // controller that plans each step ahead would.
      const Action robot_action = game.acts(Agent::robot) ? robot(game) : Action::wait;
      const Action human_action = human && game.acts(Agent::human) ? human->act(game) : Action::wait;
      const int step = game.state().time_step;
      const StepOutcome& out = game.step(robot_action, human_action);
      for (Agent a : {Agent::human, Agent::robot}) {
        const AgentRecord& rec = out.agent[index_of(a)];
        if (!rec.acted) continue;
        collisions += rec.events == kCollision;  // a blocked move: the collision and nothing else
        if (e == 0 && rec.to != rec.from) {
          ev.moves.push_back({step, a, task.state_at(rec.from), task.state_at(rec.to)});
          if (a == Agent::robot) ev.sequence.push_back(task.state_at(rec.to));
        }
      }
    }
    const EpisodeState& s = game.state();
    add_episode(ev.robot, s, Agent::robot, episodes);
    if (human) add_episode(ev.human, s, Agent::human, episodes);
    bool at_wrong = false;
    for (Agent a : game.layout().agents()) {
      const StateId t = s.agent[index_of(a)].last_terminal;
      at_wrong |= t != 0 && !task.is_designated(t);
    }
    wrong += at_wrong;
    bool all_done = s.terminated;
    for (Agent a : game.layout().agents()) all_done &= s.agent[index_of(a)].done;
    if (all_done) {
      ++completed;
      completion_steps += s.time_step;
    }
  }
  ev.completion_rate = static_cast<double>(completed) / episodes;
  ev.mean_steps_to_completion = completed ? completion_steps / completed : 0.0;
  ev.collisions_per_episode = static_cast<double>(collisions) / episodes;
  ev.wrong_product_rate = static_cast<double>(wrong) / episodes;
  return ev;
}

Evaluation evaluate_robot_alone(const Task& task, Learner& robot, int episodes, bool greedy) {
  return play(task, learner_policy(robot, greedy), nullptr, episodes, greedy);
}

Evaluation evaluate_with_human(const Task& task, const RobotPolicy& robot, HumanModel& human, int episodes, bool greedy) {
  return play(task, robot, &human, episodes, greedy);
}

}  // namespace rarl

#include "eval/evaluate.hpp"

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
                 load_task_file((run_dir / run_files::kTask).string()), nullptr};
  const fs::path policy = run_dir / run_files::kPolicy;
  if (!fs::exists(policy))
    throw InputError({run_dir.string(), 0, 0}, "has no final policy yet (training did not finish)",
                     "expected policy.ckpt; `rarl train --resume " + run_dir.string() + "` finishes the run");
  run.robot = std::make_unique<Learner>(run.config, ObservationShape{kNumChannels, run.task.rows, run.task.cols});
  const Sections sections = read_checkpoint(policy);
  try {
    run.robot->load_policy(section(sections, run_files::policy_section(Agent::robot), policy));
  } catch (const std::runtime_error& e) {
    throw InputError({policy.string(), 0, 0}, e.what(), "expected the policy of the run's own network");
  }
  return run;
}

Evaluation evaluate_robot_alone(const Task& task, Learner& robot, int episodes, bool greedy) {
  Evaluation ev;
  ev.episodes = episodes;
  ev.greedy = greedy;
  Game game(task, Mode::single);
  Action action[1];
  float log_prob[1], value[1];
  for (int e = 0; e < episodes; ++e) {
    game.reset();
    if (e == 0) ev.sequence.push_back(task.start.robot);
    while (!game.over()) {
      robot.act(game.observation(Agent::robot), 1, greedy, action, log_prob, value);
      const StepOutcome& out = game.step(action[0]);
      const AgentRecord& rec = out.agent[index_of(Agent::robot)];
      if (e == 0 && rec.to != rec.from) ev.sequence.push_back(task.state_at(rec.to));
    }
    const EpisodeState& s = game.state();
    const StateId terminal = s.terminated ? s.agent[index_of(Agent::robot)].last_terminal : 0;
    if (terminal) ++ev.robot.terminals[terminal];
    else ++ev.robot.no_terminal;
    ev.robot.mean_return += s.returns[index_of(Agent::robot)] / episodes;
    ev.robot.mean_length += static_cast<double>(s.time_step) / episodes;
  }
  return ev;
}

}  // namespace rarl

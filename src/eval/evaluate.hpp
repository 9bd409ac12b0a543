#pragma once
// Evaluation of a trained robot policy: how often each terminal is reached, mean return and
// length, and the assembly sequence the policy follows.
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include "rl/learner.hpp"
#include "rl/train_config.hpp"
#include "task/task.hpp"

namespace rarl {

// A run folder's config, task and final policy.
struct TrainedRun {
  TrainConfig config;
  Task task;
  std::unique_ptr<Learner> robot;
};
TrainedRun load_run(const std::filesystem::path& run_dir);  // InputError when damaged

struct AgentEvaluation {
  std::map<StateId, int> terminals;  // terminal reached at the episode's end -> episodes
  int no_terminal = 0;               // episodes truncated without reaching one
  double mean_return = 0;
  double mean_length = 0;
};

struct Evaluation {
  int episodes = 0;
  bool greedy = false;
  AgentEvaluation robot;
  std::vector<StateId> sequence;  // states of the first episode, start first
};

Evaluation evaluate_robot_alone(const Task& task, Learner& robot, int episodes, bool greedy);

}  // namespace rarl

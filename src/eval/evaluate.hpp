#pragma once
// Evaluation of a trained robot policy: how often each terminal is reached, mean return and
// length, and the assembly sequence the policy follows.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "game/game.hpp"
#include "rl/learner.hpp"
#include "rl/train_config.hpp"
#include "task/task.hpp"

namespace rarl {

// A run folder's config, task and final policy.
struct TrainedRun {
  TrainConfig config;
  Task task;
  std::unique_ptr<Learner> robot;
  std::unique_ptr<Learner> human;  // adversarial runs only
};
TrainedRun load_run(const std::filesystem::path& run_dir);  // InputError when damaged

struct AgentEvaluation {
  std::map<StateId, int> terminals;  // terminal reached at the episode's end -> episodes
  int no_terminal = 0;               // episodes truncated without reaching one
  double mean_return = 0;
  double mean_length = 0;
};

// One agent's move in an evaluated episode.
struct Move {
  int step;
  Agent agent;
  StateId from, to;
};

struct Evaluation {
  int episodes = 0;
  bool greedy = false;
  std::string human_model;  // empty: the robot alone
  AgentEvaluation robot, human;
  double completion_rate = 0;         // episodes terminated with every agent on the grid done
  double mean_steps_to_completion = 0;  // over completed episodes
  double collisions_per_episode = 0;  // moves blocked by the other agent
  double wrong_product_rate = 0;      // episodes in which an agent ended at a non-designated terminal
  std::vector<StateId> sequence;      // the robot's states in the first episode, start first
  std::vector<Move> moves;            // the first episode's moves, in the order played
};

// An agent's choice in a game: a trained learner, or a script in tests.
using RobotPolicy = std::function<Action(const Game&)>;
RobotPolicy learner_policy(Learner& learner, bool greedy, Agent who = Agent::robot);

Evaluation evaluate_robot_alone(const Task& task, Learner& robot, int episodes, bool greedy);

// A run's robot: alone when `human_spec` is empty and the run has no trained human, otherwise
// against that model (an adversarial run defaults to its trained human).
Evaluation evaluate_run(TrainedRun& run, const std::string& human_spec, int episodes, bool greedy, uint64_t seed);

class HumanModel;
// The robot's policy against a human model in the multi-agent game.
Evaluation evaluate_with_human(const Task& task, const RobotPolicy& robot, HumanModel& human, int episodes, bool greedy);

}  // namespace rarl

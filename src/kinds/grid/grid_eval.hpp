#pragma once
// Evaluation of a robot trained on a grid task: how often each terminal is reached, mean return and
// length, and the assembly sequence the policy follows.
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "core/policy.hpp"
#include "core/run_folder.hpp"
#include "kinds/grid/grid_game.hpp"

namespace rarl {

struct AgentEvaluation {
  std::map<StateId, int> terminals;  // terminal reached at the episode's end -> episodes
  int no_terminal = 0;               // episodes truncated without reaching one
  double mean_return = 0;
  double mean_length = 0;
};

// One agent's move in an evaluated episode.
struct GridMove {
  int step;
  Agent agent;
  StateId from, to;
};

struct GridEvaluation {
  int episodes = 0;
  bool greedy = false;
  std::string human_model;  // empty: the robot alone
  AgentEvaluation robot, human;
  double completion_rate = 0;         // episodes terminated with every agent on the grid done
  double mean_steps_to_completion = 0;  // over completed episodes
  double collisions_per_episode = 0;  // moves blocked by the other agent
  double wrong_product_rate = 0;      // episodes in which an agent ended at a non-designated terminal
  std::vector<StateId> sequence;      // the robot's states in the first episode, start first
  std::vector<GridMove> moves;            // the first episode's moves, in the order played
};

// An agent's choice in a game: a trained learner, or a script in tests.
using GridChooser = std::function<GridAction(const GridGame&)>;
GridChooser learner_policy(Policy& learner, bool greedy, Agent who = Agent::robot);

GridEvaluation evaluate_robot_alone(const GridTask& task, Policy& robot, int episodes, bool greedy);

// A run's robot: alone when `human_spec` is empty and the run has no trained human, otherwise
// against that model (an adversarial run defaults to its trained human).
GridEvaluation evaluate_run(TrainedRun& run, const std::string& human_spec, int episodes, bool greedy, uint64_t seed);

class GridHuman;
// The robot's policy against a human model in the multi-agent game.
GridEvaluation evaluate_with_human(const GridTask& task, const GridChooser& robot, GridHuman& human, int episodes, bool greedy);

}  // namespace rarl

#pragma once
// Episodes played through the game by deciding sides: the solver's optimal robot and worst
// human, or a priority rule. Plans are played, not reconstructed, so a plan's makespan is what
// the game's rules give it.
#include <functional>
#include <vector>

#include "kinds/assembly/assembly_game.hpp"
#include "kinds/assembly/schedule.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"

namespace rarl {

// A side's choice at a decision of a live game. `robot_now` is the robot's action of the same
// instant when both decide at once (simultaneous turns), else wait.
using Chooser = std::function<AssemblyAction(const AssemblyGame& game, AssemblyAction robot_now)>;

struct PlayedEpisode {
  Schedule schedule;
  std::vector<AssemblyRecord> records;  // everything the rules reported, in order
  AssemblyEpisode end;
};

PlayedEpisode play(const AssemblyTask& task, const Chooser& robot, const Chooser& human);

Chooser solver_robot(ExactSolver& solver, ExactSolver::RobustTies ties = ExactSolver::RobustTies::first);
Chooser solver_human(ExactSolver& solver);

// `agent` following the rule: among the operations open to it (a correct start or a rework),
// the one of lowest rank, skipping the one the robot takes at the same instant; else wait.
Chooser rule_chooser(const PriorityRule& rule, Agent agent);

// The task as a planner sees it: no mistakes, and waiting is always allowed (an optimal
// schedule may leave an agent idle on purpose), for playing nominal plans through the game.
AssemblyTask planning_task(const AssemblyTask& task);

}  // namespace rarl

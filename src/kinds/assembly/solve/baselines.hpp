#pragma once
// The conventional baselines of the model (section 4): robot rules a scheduling engineer would
// deploy, whose nominal and worst-case makespans the learned robot is judged against.
//   critical-path  a free robot starts, among the operations open to it, the one with the
//                  longest remaining path to the end (each operation at its faster agent's
//                  duration); ties go to the operation listed first
//   nominal-plan   a free robot starts, among the operations open to it, the one the nominal
//                  optimal plan starts earliest
// Neither holds. A baseline's nominal makespan is the robot's rule working with the cooperative
// human (below); its worst case is T_worst of the robot's rule against every human within the
// budgets.
#include <string>
#include <vector>

#include "kinds/assembly/schedule.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"

namespace rarl {

PriorityRule critical_path_rule(const AssemblyTask& task);
// Ranks by start time in `plan` (operations it never starts go last, in list order).
PriorityRule plan_rule(const AssemblyTask& task, const Schedule& plan);

// The cooperative human: among the correct starts and reworks open to it, the operation with
// the longest remaining path (the critical-path rule); it never waits while work is open and
// makes no mistakes.
PriorityRule cooperative_human_rule(const AssemblyTask& task);

// The makespan of a robot following `robot` with the cooperative human.
int cooperative_makespan(const AssemblyTask& task, const PriorityRule& robot);

}  // namespace rarl

#pragma once
// Bounds on the nominal makespan for tasks beyond the exact programme (and as a quick first
// answer for every task). Below: the critical path, the load bound (the work of both agents
// under the best fractional assignment: "half the total work" when both are as fast; then
// under the best whole one, best_load_split) and energetic reasoning (the work that must fit
// between operations' earliest starts and latest ends). Above: list schedules (serial schedule
// generation with insertion, several priority orders), which are also plans that can be played
// through the game. Since T_rob >= T_nom, the lower bounds hold for the robust makespan too.
#include <cstdint>
#include <vector>

#include "kinds/assembly/assembly_task.hpp"
#include "kinds/assembly/schedule.hpp"

namespace rarl {

int critical_path_bound(const AssemblyTask& task);
int load_bound(const AssemblyTask& task);
// The best whole assignment of the operations to agents, ignoring precedence: the least
// makespan of its heavier agent's work (a lower bound on T_nom at least load_bound's), and each
// operation's agent. Found by a 0/1 knapsack over the robot's load up to `cap` (an upper bound
// on T_nom): not tried (makespan -1, no agents) when its table would pass kLoadSplitCells.
struct LoadSplit {
  int makespan = -1;
  std::vector<Agent> agents;
};
constexpr double kLoadSplitCells = 2.5e8;  // bits, about 31 MB and a fraction of a second
LoadSplit best_load_split(const AssemblyTask& task, int cap);
// The least T >= from that energetic reasoning does not rule out (at most `up_to`).
int energetic_bound(const AssemblyTask& task, int from, int up_to);

struct TimedPlan {
  Schedule schedule;  // every operation once, started at a whole time unit
  int makespan = 0;
};

// A plan whose work is all placed and whose makespan is set: its work sorted as schedules are
// (by start, the robot's first), and marked complete at the makespan.
void finish_plan(TimedPlan& plan);

// A serial list schedule: operations in priority order (highest first among those whose
// predecessors are placed), each at the earliest time its predecessors are done and an agent
// has a gap long enough: the agent that finishes it first, or `agents[x]` when given.
TimedPlan serial_schedule(const AssemblyTask& task, const std::vector<double>& priority,
                          const std::vector<Agent>* agents = nullptr);

// The best of up to `orders` serial list schedules: the critical-path order first, then orders
// perturbed by a seeded random generator, around the critical path and around the best order so
// far; it stops early once a schedule reaches `target` (a known lower bound).
// With `agents`, each operation goes to its given agent.
TimedPlan list_schedule(const AssemblyTask& task, int orders = 64, uint64_t seed = 1, int target = 0,
                        const std::vector<Agent>* agents = nullptr);
// How many the nominal search tries when the bounds and a first second of branch and bound leave
// a gap open (nominal_bounds itself tries fewer).
constexpr int kMoreOrders = 20000;

struct NominalBounds {
  int critical_path = 0, load = 0, energetic = 0;
  int lower = 0;  // the strongest of the three
  TimedPlan best;  // the best list schedule: upper = best.makespan
  int upper() const { return best.makespan; }
  bool closed() const { return lower == upper(); }
};

NominalBounds nominal_bounds(const AssemblyTask& task);

}  // namespace rarl

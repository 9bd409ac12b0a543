#pragma once
// The nominal makespan of tasks beyond the exact programme by a conventional optimiser: the
// two-agent scheduling problem R2|prec|Cmax as a mixed-integer programme (who does each
// operation, its start, and the order of every unordered pair on a shared agent; big-M
// disjunctions), solved by COIN-OR CBC with a time limit and the best list schedule as its
// starting solution. It reports the gap between the schedule it found and its lower bound. CBC
// is loaded the first time a programme is solved (std::runtime_error when it cannot be).
#include <string>

#include "kinds/assembly/solve/bounds.hpp"

namespace rarl {

struct MilpResult {
  bool optimal = false;  // CBC proved its schedule optimal
  int upper = 0;         // the makespan of `plan`
  int lower = 0;         // CBC's lower bound, rounded up, and never below the one given
  double seconds = 0;
  TimedPlan plan;        // the best schedule, left-shifted to whole time units
  int binaries = 0, rows = 0;
  std::string status;    // CBC's verdict in words
};

MilpResult solve_nominal_milp(const AssemblyTask& task, const TimedPlan& start, int lower, double time_limit_seconds);

}  // namespace rarl

#pragma once
// T_nom by branch and bound: the two-agent problem R2|prec|Cmax searched directly, for real
// products where the bounds do not meet and the exact programme (which walks the game's time
// unit by unit) is slow or stops. A schedule is built one operation at a time in order of start
// time (then agent), each started as early as its predecessors, its agent and that order allow:
// every schedule is matched or beaten by one built so (shift each operation, in its schedule's
// order, as early as these rules allow: none starts later), so the search is exact. A node is
// cut when its head-tail bound (each open operation's earliest start plus its longest path to
// the end) or its load bound (the work left, spread over both agents from when each is free)
// reaches the best makespan found, and a node met again in the same state is cut too.
#include <cstdint>

#include "kinds/assembly/solve/bounds.hpp"

namespace rarl {

struct NominalSearch {
  bool proven = false;  // the search finished: best is optimal
  int lower = 0;        // proven lower bound (best.makespan when proven)
  TimedPlan best;       // the best schedule found (at least as good as the one given)
  int64_t nodes = 0;
  double seconds = 0;
};

// `start`: a schedule to beat (a list schedule); `lower`: a known lower bound. Stops unproven
// after `max_nodes` nodes or `max_seconds`. With `probe`, the search first tries the schedules
// that leave its order at up to two places (a limited discrepancy search, capped in nodes),
// which often reach a tight lower bound at once; a search continued after another is given
// false (the same probes again would find nothing new).
NominalSearch nominal_branch_and_bound(const AssemblyTask& task, const TimedPlan& start, int lower, int64_t max_nodes,
                                       double max_seconds, bool probe = true);

}  // namespace rarl

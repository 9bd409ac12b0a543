#pragma once
// Everything `rarl assembly solve` reports, computed once for the command line, the report and
// the certification of learned robots: T_nom, T_rob(K, D), and the baselines' nominal and
// worst-case makespans, each exact where the exact programme (or the bounds, or the MILP) can
// give it and as bounds otherwise, saying which.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "kinds/assembly/assembly_task.hpp"
#include "kinds/assembly/schedule.hpp"

namespace rarl {

struct ValueBounds {
  std::optional<int> value;  // when exact
  int lower = 0;
  std::optional<int> upper;  // unknown when no schedule or rule could be evaluated
  std::string method;        // how it was obtained, in words
  int64_t states = 0;        // of the exact programme, when it ran
  double seconds = 0;
  bool exact() const { return value.has_value(); }
};

struct BaselineValues {
  std::string name;           // "critical-path", "nominal-plan"
  int nominal = 0;            // both agents following the rule
  std::optional<int> worst;   // T_worst of the robot's rule; empty past the state limit
  std::optional<int> worst_upper;  // past it: a makespan the rule never exceeds (proven)
  int64_t states = 0;
  double seconds = 0;
};

struct ValueOptions {
  HumanBudget budget;
  int64_t max_states = 4'000'000;
  int64_t search_nodes = 20'000'000;  // the branch and bound for T_nom
  double search_seconds = 5;
  double milp_seconds = 10;
  // certify: the threads a learned robot's network questions are spread over (the same answers
  // with any number; the certificate's time is all but 1% forward passes).
  int threads = 1;
  // Optional: told a line as each stage of the computation ends and as each question of a
  // threshold search is answered (a search past the programme can take many minutes).
  std::function<void(const std::string&)> progress;
};

struct AssemblyValues {
  HumanBudget budget;
  ValueBounds nominal, robust;
  std::vector<BaselineValues> baselines;
  Schedule nominal_plan;                // an optimal nominal schedule (or the best known)
  std::optional<Schedule> robust_line;  // the robust robot against its worst human, when exact
  std::optional<int> robust_cooperative;  // the robust robot's makespan with the cooperative human
  std::optional<int> fastest_cooperative;  // the same for the robust-then-fast robot (worst case T_rob too)
  double seconds = 0;
  bool exact() const { return nominal.exact() && robust.exact(); }
};

std::string value_text(const ValueBounds& v);  // "28", "26 to 31", ">= 26"

AssemblyValues compute_values(const AssemblyTask& task, const ValueOptions& options);

// T_nom alone: the bounds; if they do not meet, the branch and bound; if it stops unproven,
// the exact programme; past its state limit, the MILP. `plan` receives an optimal schedule (or the best known).
ValueBounds nominal_makespan(const AssemblyTask& task, const ValueOptions& options, Schedule& plan);

}  // namespace rarl

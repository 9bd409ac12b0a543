#pragma once
// The shared-state assembly task (docs/assembly-model.md): operations on a precedence DAG, who
// can do each and how long it takes, the human adversary's budgets and the rules of the game.
// Validated and immutable once loaded (assembly_loader.hpp); operations are indexed 0..n-1 in
// file order and `after` holds indices, so the game and the solver never look names up.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/agents.hpp"

namespace rarl {

using OpIndex = int32_t;

struct Operation {
  std::string id;
  std::vector<OpIndex> after;  // direct predecessors, in the order the file lists them
  PerAgent<int> duration;      // time units; 0: that agent cannot do the operation
  int rework = 0;              // time to undo it when defective; 0: the reworker's own duration

  bool can(Agent a) const { return duration[a] > 0; }
  int rework_time(Agent a) const { return rework > 0 ? rework : duration[a]; }
  // The faster agent's duration: what bounds and priorities count an operation as.
  int min_duration() const;
  bool operator==(const Operation&) const = default;
};

// The power of the human adversary: the robust design's budget (section 1 of the model).
struct HumanBudget {
  int mistakes = 0;  // K: operations the human may start out of order
  int delay = 0;     // D: time units the human may wait while correct work is open to it
  bool operator==(const HumanBudget&) const = default;
};

struct AssemblyRules {
  Turns turns = Turns::alternating;
  bool robot_hold = true;  // the robot may hold a part so the human cannot start it
  int max_time = 1000;     // truncation of an episode (the solver ignores it and says so)
  bool operator==(const AssemblyRules&) const = default;
};

inline constexpr int kMaxOperations = 1000;
inline constexpr int kMaxDuration = 1'000'000;
inline constexpr int kMaxBudget = 1'000'000;
inline constexpr int kMaxTime = 1'000'000'000;

struct AssemblyTask {
  std::string name;
  std::string description;
  std::string source;  // where an imported or generated task came from; empty for hand-written
  std::vector<Operation> operations;
  HumanBudget human;
  AssemblyRules rules;

  bool operator==(const AssemblyTask&) const = default;

  int size() const { return static_cast<int>(operations.size()); }
  const Operation& op(OpIndex i) const { return operations[i]; }
  // -1 when no operation has that id.
  OpIndex find(std::string_view id) const;
  // Direct successors of each operation, the reverse of `after`.
  std::vector<std::vector<OpIndex>> successors() const;
  // The operations in an order where each comes after all its predecessors (the task is acyclic).
  std::vector<OpIndex> topological_order() const;
  int count_only(Agent a) const;  // operations only agent `a` can do
};

// The share of operation pairs ordered by the transitive closure of the precedence relation:
// the order strength OS of the line-balancing literature (0 for no arcs, 1 for a chain).
double order_strength(const AssemblyTask& task);

// Each operation's longest path to the end, itself included, at its faster agent's duration:
// the critical-path priority of list scheduling and of the cooperative human.
std::vector<int> tail_lengths(const AssemblyTask& task);
// The longest of them, at least 1: the time unit of the observations' times and the graph
// policy's inputs (one unit for both, so the network can compare them).
int critical_path(const AssemblyTask& task);
// Each operation's rank by its tail length, longest first, ties in list order (0 goes first).
std::vector<int> critical_path_ranks(const AssemblyTask& task);

}  // namespace rarl

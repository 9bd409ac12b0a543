#pragma once
// An AssemblyTask compiled for fast stepping: durations in flat per-agent arrays, successors in
// one compressed list, predecessor counts, and the sizes of the observation and action space.
// Immutable and shared by all games of a batch.
#include <cstdint>
#include <string_view>
#include <vector>

#include "kinds/assembly/assembly_action.hpp"
#include "kinds/assembly/assembly_task.hpp"

namespace rarl {

enum class OpStatus : uint8_t { todo = 0, active = 1, done = 2, defective = 3, reworking = 4 };
std::string_view name_of(OpStatus s);

// The observation of one agent: kOpFeatures floats per operation, then kGlobalFeatures.
enum OpFeature : int {
  kOpTodo = 0, kOpActive, kOpDone, kOpDefective, kOpReworking,  // status, one-hot
  kOpRobotOn, kOpHumanOn,  // who is on it (a hold counts: the robot is on the part it holds)
  kOpTimeLeft,           // of the work on it, as a share of that work's length; 0 when nobody is on it
  kOpOpenToMe,           // the observer may start it correctly or rework it now
  kOpLongestOpen,        // open to the observer, and no operation open to it has a longer path to
                         // the end: the critical-path rule's choice (every one tied for it)
  kOpFeatures
};
enum GlobalFeature : int {
  // No clock: what remains to do does not depend on when, so a policy of these features is one
  // the exact solver can replay and certify state by state.
  kObsDoneShare = 0,  // operations done / n
  kObsMistakesLeft, kObsDelayLeft,
  kObsSelfFree, kObsOtherFree,
  kObsOtherLeft,      // the time left of the other agent's work, as a share of the critical path
  kObsOtherEndsNext,  // the other agent's work ends at the next instant (a hold now protects a part)
  kGlobalFeatures
};

// Floats of one agent's observation of a task of `ops` operations.
inline int assembly_observation_size(int ops) { return kOpFeatures * ops + kGlobalFeatures; }

struct AssemblyLayout {
  explicit AssemblyLayout(const AssemblyTask& task);

  AssemblyTask task;
  int n;            // operations
  int num_actions;  // 2 + 3n: wait, await, start x, rework x, hold x
  int obs_size;     // kOpFeatures * n + kGlobalFeatures
  float critical_path;  // the longest chain at the faster agents' times, at least 1: the unit of kObsOtherLeft
  std::vector<int32_t> tail;        // [n]: the longest path from each operation's start to the end (tail_lengths)
  std::vector<int32_t> duration;    // [agent * n + op]; 0: the agent cannot do it
  std::vector<int32_t> rework;      // [agent * n + op]; 0: the agent cannot rework it
  std::vector<int32_t> succ_begin;  // [n + 1], into succ
  std::vector<int32_t> succ;
  std::vector<int16_t> pred_count;

  int32_t duration_of(Agent a, OpIndex x) const { return duration[index_of(a) * n + x]; }
  int32_t rework_of(Agent a, OpIndex x) const { return rework[index_of(a) * n + x]; }
  bool can(Agent a, OpIndex x) const { return duration_of(a, x) > 0; }
};

}  // namespace rarl

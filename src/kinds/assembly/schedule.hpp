#pragma once
// An episode as a schedule: who worked on what from when to when, built from the records the
// rules emit. What Gantt charts draw, whether the episode came from a plan or a rollout.
#include <cstdint>
#include <vector>

#include "kinds/assembly/assembly_rules.hpp"

namespace rarl {

struct ScheduledWork {
  Agent agent = Agent::robot;
  Work work = Work::start;  // start, mistake, rework, hold, or wait (only waits that used delay)
  OpIndex op = -1;
  int32_t start = 0;
  int32_t end = -1;  // -1: still running when the episode was cut off
};

struct Schedule {
  std::vector<ScheduledWork> work;  // in the order begun
  bool complete = false;            // every operation done
  int32_t end_time = 0;             // t when the episode ended: the makespan when complete
};

class ScheduleRecorder {
 public:
  void add(const AssemblyStepOutcome& out);
  Schedule finish(const AssemblyEpisode& ep) const;

 private:
  std::vector<ScheduledWork> work_;
  int open_[kNumAgents] = {-1, -1};  // index of each agent's running work
};

}  // namespace rarl

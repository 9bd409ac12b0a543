#include "kinds/assembly/schedule.hpp"

namespace rarl {

void ScheduleRecorder::add(const AssemblyStepOutcome& out) {
  for (int i = 0; i < out.count; ++i) {
    const AssemblyRecord& r = out.records[i];
    const int a = index_of(r.agent);
    switch (r.event) {
      case AssemblyEvent::start:
      case AssemblyEvent::mistake:
      case AssemblyEvent::rework:
        open_[a] = static_cast<int>(work_.size());
        work_.push_back({r.agent,
                         r.event == AssemblyEvent::start     ? Work::start
                         : r.event == AssemblyEvent::mistake ? Work::mistake
                                                             : Work::rework,
                         r.action.op, r.t, -1});
        break;
      case AssemblyEvent::hold:  // a hold lasts one unit
        work_.push_back({r.agent, Work::hold, r.action.op, r.t, r.t + 1});
        break;
      case AssemblyEvent::delay:  // a wait that used the delay budget: the adversary's dawdling
        work_.push_back({r.agent, Work::wait, -1, r.t, r.t + 1});
        break;
      case AssemblyEvent::finish:
      case AssemblyEvent::defective:
        if (open_[a] >= 0) work_[open_[a]].end = r.t;
        open_[a] = -1;
        break;
      case AssemblyEvent::wait:
        break;
    }
  }
}

Schedule ScheduleRecorder::finish(const AssemblyEpisode& ep) const {
  Schedule s;
  s.work = work_;
  s.complete = ep.terminated;
  s.end_time = ep.t;
  for (auto& w : s.work)
    if (w.end > ep.t) w.end = -1;  // a hold or delay cut off by truncation
  return s;
}

}  // namespace rarl

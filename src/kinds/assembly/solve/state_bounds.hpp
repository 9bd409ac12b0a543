#pragma once
// Bounds on the time to go from a solver state (private to the solver, exact_solver.cpp): below,
// whatever either side does; above, for a robot rule or a policy under the shield. The
// threshold search cuts a question with them, the bounded programme stands them in for the
// states past its limit.
#include <algorithm>
#include <climits>
#include <cstdint>
#include <vector>

#include "kinds/assembly/solve/solver_moves.hpp"

namespace rarl::solver {

template <int W>
class StateBounds : public SolverMoves<W> {
 protected:
  using Moves = SolverMoves<W>;
  using Moves::n_, Moves::simultaneous_, Moves::topological_, Moves::pred_, Moves::all_, Moves::robot_can_, Moves::human_can_,
      Moves::dur_, Moves::todo_free;

 public:
  StateBounds(const AssemblyTask& t, Objective objective, HumanBudget budget) : Moves(t, objective, budget) {
    const std::vector<int> tail = tail_lengths(t);
    for (int x = 0; x < n_; ++x) {
      const Operation& op = t.op(x);
      int rework = INT_MAX;
      for (Agent a : kAgents)
        if (op.can(a)) rework = std::min(rework, op.rework_time(a));
      fastest_.push_back(op.min_duration());
      fastest_rework_.push_back(rework);
      int slow = 0, slow_rework = 0;
      for (Agent a : kAgents)
        if (op.can(a)) slow = std::max(slow, op.duration[a]), slow_rework = std::max(slow_rework, op.rework_time(a));
      slowest_.push_back(slow);
      slowest_rework_.push_back(slow_rework);
      if (op.can(Agent::human)) longest_mistake_ = std::max<int64_t>(longest_mistake_, op.duration.human);
      longest_rework_ = std::max<int64_t>(longest_rework_, slow_rework);
      tail_after_.push_back(tail[x] - op.min_duration());
    }
    chain_end_.assign(n_, 0);
    end_.assign(n_, 0);
  }

  // An upper bound on the time to go of a robot rule or shielded policy (worst_case) against
  // any human. Call a time unit idle when no agent works on a start, mistake or rework and the
  // human spends no delay. A rule never holds and never waits while an operation is open to it,
  // so no unit is idle (were both idle with nothing under way, the first operation not done in
  // precedence order would be open to an agent that can do it): the time left is at most the
  // work left (left_of), since each unit that is not idle takes at least one from that sum.
  // A shielded policy (robot_stalls) may idle, but never two units in a row: an idle unit is
  // (i) a once-in-a-row hold answered by a free human wait, after which the robot still has
  // work, the part is protected and every move left to it makes the next unit work or delay; or
  // (ii) a wait with no work for the robot nor the human, which the precedence graph allows
  // only while a hold ending now protects the human's one open part: the hold before it was not
  // (i) (the robot had no work), and the next unit the part is open and the human must take it,
  // err or spend delay. No job is under way in an idle unit, so the working unit after it begins
  // with a job's start or a unit of delay: the idle units are at most the jobs left to start
  // (left_of) plus the delay left, plus one. So work + jobs + delay + 1, never more than
  // 2 x work + 1 (every job and unit of delay is at least one unit of the work), and far less
  // where the task times run to thousands.
  //
  // A rule's bound is halved, near enough, where every operation left is open to both agents:
  // count each unit's working agents (the human's delay as work), 2 or 1. The sum is at most the
  // work left W, so the time left T is at most (W + S) / 2, S the units with one. In such a unit
  // the idle agent has nothing open to it (the rule robot never idles with work open; a human
  // who does spends delay, and so counts): since every operation is open to both, nothing is
  // open at all, so every operation left other than the one job under way, on X, is a
  // descendant of X waiting for it (follow a waiting operation's undone predecessors back: they
  // end at X). The next such unit's job is on X or on a descendant, so those units lie on one
  // chain of the precedence graph: S is at most the longest chain of work left (chain_left).
  // Under simultaneous turns a human whose start is lost to the robot's waits a unit for free,
  // at most once per start or rework of the robot's: that many more.
  int64_t shielded_work_bound(const State<W>& s) const {
    const auto [work, jobs] = left_of(s);
    return work + jobs + s.d + 1;
  }
  int64_t rule_work_bound(const State<W>& s) const {
    const int64_t work = left_of(s).work, chain = chain_left(s);
    return chain < 0 ? work : std::min(work, (work + chain) / 2);
  }
  // The longest chain of work left (every start at its slower agent's time, a rework for each
  // defective operation or mistake under way, the mistakes left and their reworks anywhere on
  // it), plus the conflicts' free waits under simultaneous turns; -1 when some operation left
  // is open to only one agent.
  int64_t chain_left(const State<W>& s) const {
    if (all_.minus(s.done).minus(robot_can_ & human_can_).any()) return -1;
    int64_t longest = 0, left = 0;
    for (int x : topological_) {
      if (s.done.test(x)) continue;
      int64_t from = 0;
      pred_[x].minus(s.done).each([&](int p) { from = std::max(from, chain_end_[p]); });
      const bool erring = s.h.kind == kMistake && s.h.op == x;
      chain_end_[x] = from + slowest_[x] + (erring || s.bad.test(x) ? slowest_rework_[x] : 0);
      longest = std::max(longest, chain_end_[x]);
      ++left;
    }
    longest += s.k * (longest_mistake_ + longest_rework_);
    if (s.h.kind == kMistake) longest += s.h.rem;
    if (simultaneous_) longest += left + s.k + static_cast<int64_t>(s.bad.count());
    return longest;
  }
  // What is left to do: the work (every job at its slower agent's time: the jobs under way and
  // the human's wait, a start of every operation not done, a rework of every defective one, a
  // mistake and its rework for each mistake left, plus the delay left) and the jobs still to
  // start among them.
  struct Left {
    int64_t work = 0, jobs = 0;
  };
  Left left_of(const State<W>& s) const {
    Left left{s.d + s.k * (longest_mistake_ + longest_rework_), 2 * s.k};
    for (const Job* j : {&s.r, &s.h})
      if (j->kind == kStart || j->kind == kMistake || j->kind == kRework) left.work += j->rem;
    if (s.h.kind == kWait) left.work += s.h.rem;  // a unit of delay already spent but still running
    for (int x = 0; x < n_; ++x) {
      if (s.done.test(x)) continue;
      const bool starting = (s.r.kind == kStart && s.r.op == x) || (s.h.kind == kStart && s.h.op == x);
      const bool erring = s.h.kind == kMistake && s.h.op == x;
      const bool reworking = (s.r.kind == kRework && s.r.op == x) || (s.h.kind == kRework && s.h.op == x);
      if (!starting) left.work += slowest_[x], ++left.jobs;
      if (erring || (s.bad.test(x) && !reworking)) left.work += slowest_rework_[x], ++left.jobs;
    }
    return left;
  }

  // A lower bound on the time to go from s whatever either side does: each operation not done
  // ends no sooner than its predecessors, plus the work it still needs at its faster agent's
  // pace (a defective one: its rework first); every operation's end is followed by its longest
  // path to the end; and the work left over two agents, with what the human can still waste
  // (below).
  int64_t lower_bound(const State<W>& s) {
    int64_t lb = 0, work = 0;
    for (int x : topological_) {
      if (s.done.test(x)) {
        end_[x] = 0;
        continue;
      }
      int64_t after = 0;
      pred_[x].each([&](int p) { after = std::max(after, end_[p]); });
      const Job* j = s.r.op == x && s.r.kind != kWait && s.r.kind != kHold ? &s.r
                     : s.h.op == x && s.h.kind != kWait                    ? &s.h
                                                                           : nullptr;
      int64_t end;
      if (j && j->kind == kStart) end = j->rem, work += j->rem;
      else if (j && j->kind == kRework) end = std::max<int64_t>(j->rem, after) + fastest_[x], work += j->rem + fastest_[x];
      else if (j && j->kind == kMistake) end = std::max<int64_t>(j->rem + fastest_rework_[x], after) + fastest_[x], work += j->rem + fastest_rework_[x] + fastest_[x];
      else if (s.bad.test(x)) end = std::max<int64_t>(fastest_rework_[x], after) + fastest_[x], work += fastest_rework_[x] + fastest_[x];
      else end = after + fastest_[x], work += fastest_[x];
      end_[x] = end;
      lb = std::max(lb, end + tail_after_[x]);
    }
    // What a human can waste whatever the robot does (a bound on T_rob and on every robot's
    // T_worst): one that, at its next decision, makes a mistake if it can, then waits at each
    // decision while it has delay left (a wait with correct work open uses a unit of it, any
    // other is free), is idle for d units after that, or for the whole rest of the episode. The
    // work left (each operation at its faster agent's pace, a mistake's rework added) fits in
    // the two agents' busy time less the human's idle and mistaken time, so the episode lasts
    // at least (work + wasted + d) / 2 or, the human idle to the end, the work less the
    // human's current job's.
    const int64_t human_busy = s.h.kind == kStart || s.h.kind == kMistake || s.h.kind == kRework ? s.h.rem : 0;
    const int64_t wasted = s.k > 0 ? mistake_open(s) : 0;
    const int64_t delayed = std::min<int64_t>((work + wasted + s.d + 1) / 2, work - human_busy);
    return std::max({lb, (work + 1) / 2, delayed});
  }

  // After lower_bound's ends (end_): what a mistake at the human's next decision surely wastes,
  // its time on the operation and the rework it makes. Its candidates are the operations it
  // may do that nobody works on and that cannot be ready by then (a predecessor's earliest end
  // is later); the robot may keep it from the best of them by a hold ending then, and under
  // simultaneous turns from another by a hold at that instant: the next best is the human's.
  int64_t mistake_open(const State<W>& s) const {
    const int64_t next = s.h.kind == kFree ? 0 : s.h.rem;
    const int blocked = simultaneous_ ? 2 : 1;
    int64_t best[3] = {0, 0, 0};  // the largest wastes, largest first
    (todo_free(s) & human_can_).each([&](int x) {
      bool late = false;
      pred_[x].minus(s.done).each([&](int p) { late = late || end_[p] > next; });
      if (!late) return;
      int64_t w = dur_[1][x] + fastest_rework_[x];
      for (int i = 0; i <= blocked; ++i)
        if (w > best[i]) std::swap(w, best[i]);
    });
    return best[blocked];
  }

 protected:
  // Each operation's fastest time, its fastest rework, the longest path after it, and its
  // earliest end (lower_bound's scratch, which mistake_open reads); its slower time and rework,
  // the longest mistake and rework anywhere.
  std::vector<int64_t> fastest_, fastest_rework_, tail_after_, end_;
  std::vector<int64_t> slowest_, slowest_rework_;
  mutable std::vector<int64_t> chain_end_;  // chain_left's longest chain ending at each operation
  int64_t longest_mistake_ = 0, longest_rework_ = 0;
};

}  // namespace rarl::solver

#pragma once
// The assembly game as the exact solver plays it (private to the solver, exact_solver.cpp): the
// task in flat arrays, and either side's moves on a packed state, the rules of AssemblyGame in
// the solver's canonical form. The dynamic programme and the threshold search both play them.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "kinds/assembly/assembly_game.hpp"
#include "kinds/assembly/assembly_task.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"
#include "kinds/assembly/solve/solver_state.hpp"

namespace rarl::solver {

// A human move: its action and what it costs in budgets.
struct HumanMove {
  AssemblyAction action;
  uint8_t kind;  // kStart, kMistake, kRework, kWait
  bool uses_delay;
};

template <int W>
class SolverMoves {
 public:
  SolverMoves(const AssemblyTask& t, Objective objective, HumanBudget budget)
      : n_(t.size()), objective_(objective), budget_(objective == Objective::nominal ? HumanBudget{0, 0} : budget) {
    // The nominal problem is one controller for both agents: the order of their choices within
    // an instant changes nothing, so it uses the alternating structure whatever the turns.
    simultaneous_ = t.rules.turns == Turns::simultaneous;
    alternating_ = objective_ == Objective::nominal || !simultaneous_;
    hold_ = t.rules.robot_hold && objective_ == Objective::robust;
    topological_ = t.topological_order();
    pred_.resize(n_);
    for (int x = 0; x < n_; ++x) {
      const Operation& op = t.op(x);
      for (OpIndex p : op.after) pred_[x].set(p);
      all_.set(x);
      for (Agent a : kAgents) {
        dur_[index_of(a)].push_back(op.duration[a]);
        rework_[index_of(a)].push_back(op.can(a) ? op.rework_time(a) : 0);
      }
      if (op.can(Agent::robot)) robot_can_.set(x);
      if (op.can(Agent::human)) human_can_.set(x);
    }
  }

  State<W> start() const {
    State<W> s;
    s.k = budget_.mistakes;
    s.d = budget_.delay;
    return s;
  }

  // The game's live state as a solver state (the same canonical form the solver reaches).
  State<W> from_state(const AssemblyEpisode& ep, AssemblyView view) const {
    State<W> s;
    for (int x = 0; x < n_; ++x) {
      const OpStatus st = static_cast<OpStatus>(view.status[x]);
      if (st == OpStatus::done) s.done.set(x);
      if (st == OpStatus::defective || st == OpStatus::reworking) s.bad.set(x);
    }
    auto job = [](const AgentWork& w) {
      Job j;
      switch (w.work) {
        case Work::free: j.kind = kFree; break;
        case Work::start: j.kind = kStart; break;
        case Work::mistake: j.kind = kMistake; break;
        case Work::rework: j.kind = kRework; break;
        case Work::hold: j.kind = kHold; break;
        case Work::wait: j.kind = kWait; break;
      }
      if (j.kind != kFree) j.op = static_cast<int16_t>(w.op), j.rem = w.remaining;
      return j;
    };
    s.r = job(ep.agent[index_of(Agent::robot)]);
    s.h = job(ep.agent[index_of(Agent::human)]);
    s.k = objective_ == Objective::nominal ? 0 : ep.mistakes_left;
    s.d = objective_ == Objective::nominal ? 0 : ep.delay_left;
    s.held = ep.held;
    canonical(s);
    return s;
  }

  Bits<W> worked(const State<W>& s) const {
    Bits<W> b;
    if (s.r.kind == kStart || s.r.kind == kRework || s.r.kind == kHold) b.set(s.r.op);
    if (s.h.kind == kStart || s.h.kind == kMistake || s.h.kind == kRework) b.set(s.h.op);
    return b;
  }

  Bits<W> ready(const State<W>& s) const {
    Bits<W> b;
    for (int x = 0; x < n_; ++x)
      if (!pred_[x].minus(s.done).any()) b.set(x);
    return b;
  }

  Bits<W> todo_free(const State<W>& s) const { return all_.minus(s.done).minus(s.bad).minus(worked(s)); }

  bool human_open(const State<W>& s, const Bits<W>& rdy) const {
    Bits<W> startable = todo_free(s) & rdy & human_can_;
    if (s.held >= 0) startable.clear(s.held);
    return startable.any() || (s.bad.minus(worked(s)) & human_can_).any();
  }

  // held matters only while the human is free and could start the held operation (or, under
  // the shield, has just waited, the robot still to decide: see human_applied).
  void canonical(State<W>& s) const {
    if (s.held < 0) return;
    const bool startable = (s.h.kind == kFree || (shielded_ && s.h.kind == kWait)) && human_can_.test(s.held) && todo_free(s).test(s.held) &&
                           (s.k > 0 || !pred_[s.held].minus(s.done).any());
    if (!startable) s.held = -1;
  }

  // The units a robot's await waits at s: AssemblyEpisode::await_length on the solver's state.
  static int32_t await_length(const State<W>& s) {
    return s.h.kind == kStart || s.h.kind == kMistake || s.h.kind == kRework ? s.h.rem - 1 : 0;
  }

  // What the human sees at the start of an instant, computed once per robot decision: which
  // operations are ready, and whether correct work is open to the human.
  struct Instant {
    Bits<W> ready;
    bool human_open;
  };

  Instant instant(const State<W>& s) const {
    const Bits<W> rdy = ready(s);
    return {rdy, human_open(s, rdy)};
  }

  State<W> robot_applied(const State<W>& s, const AssemblyAction& a, const Instant& now) const {
    State<W> c = s;
    const int x = a.op;
    switch (a.verb) {
      case Verb::wait: c.r = {kWait, -1, 1}; break;
      case Verb::await: c.r = {kWait, -1, await_length(s)}; break;
      case Verb::start: c.r = {kStart, static_cast<int16_t>(x), dur_[0][x]}; break;
      case Verb::rework: c.r = {kRework, static_cast<int16_t>(x), rework_[0][x]}; break;
      case Verb::hold: c.r = {kHold, static_cast<int16_t>(x), 1}; break;
    }
    if (!alternating_ && s.h.kind == kFree) {
      // Simultaneous turns: the human now chooses on the state at the start of the instant.
      c.pending = true;
      c.open0 = now.human_open;
      bool human_could = false;  // the human's action on x was legal at the start: a conflict
      if (a.verb == Verb::start || a.verb == Verb::hold)
        human_could = human_can_.test(x) && x != s.held && (now.ready.test(x) || s.k > 0);
      else if (a.verb == Verb::rework)
        human_could = human_can_.test(x);
      c.free_wait = human_could;
      canonical(c);
    }
    return c;
  }

  // Every move the robot may make (the robust objective's, and a lookahead's candidates).
  template <class F>
  void for_every_robot_move(const State<W>& s, F f) {
    const Instant now = instant(s);
    const bool to_pending = !alternating_ && s.h.kind == kFree;
    auto move = [&](AssemblyAction a) { f(a, robot_applied(s, a, now), to_pending); };
    const Bits<W> tf = todo_free(s), starts = tf & now.ready & robot_can_, reworks = s.bad.minus(worked(s)) & robot_can_;
    starts.each([&](int x) { move({Verb::start, static_cast<OpIndex>(x)}); });
    reworks.each([&](int x) { move({Verb::rework, static_cast<OpIndex>(x)}); });
    // Under the shield (robot_stalls, ShieldView in assembly_rules.cpp) a wait or hold is left
    // out where the human's answer may be a wait that uses nothing; a kept `held` is one the
    // human could start, as the shield asks of a hold ending now (ShieldView::hold_once).
    const bool has_work = starts.any() || reworks.any();
    const auto human_may_idle = [&](int x) {
      if (s.h.kind == kWait) return !now.human_open;
      if (s.h.kind != kFree) return false;
      if (!now.human_open) return true;
      return x >= 0 && s.d == 0 && (now.ready.test(x) || s.k > 0) && x != s.held;  // a start or a mistake lost
    };
    const bool hold_once = to_pending && has_work && s.held < 0;
    // Among equal values the first move tried is kept: work, then waiting, then holding.
    if (!(shield_ && has_work && human_may_idle(-1))) move({});
    // A hold changes something only if the human decides now (a conflict) or at the next
    // instant; otherwise it is a wait, and is not tried twice. An await is never tried: it is
    // one-unit waits with no decision between them, whose states the search meets anyway.
    if (hold_ && (to_pending || s.h.rem == 1))
      (tf & human_can_).each([&](int x) {
        const bool once = hold_once && (s.k > 0 || now.ready.test(x));  // the human could start x
        if (!(shield_ && human_may_idle(x) && !once)) move({Verb::hold, static_cast<OpIndex>(x)});
      });
  }

  template <class F>
  void for_human_moves(const State<W>& s, F f) const {
    const Bits<W> rdy = ready(s);
    const bool open = s.pending ? s.open0 : human_open(s, rdy);
    Bits<W> startable = todo_free(s) & human_can_;
    if (s.held >= 0) startable.clear(s.held);
    const bool nominal = objective_ == Objective::nominal;
    startable.each([&](int x) {
      if (rdy.test(x)) f(HumanMove{{Verb::start, static_cast<OpIndex>(x)}, kStart, false});
      else if (s.k > 0 && !nominal) f(HumanMove{{Verb::start, static_cast<OpIndex>(x)}, kMistake, false});
    });
    (s.bad.minus(worked(s)) & human_can_).each([&](int x) { f(HumanMove{{Verb::rework, static_cast<OpIndex>(x)}, kRework, false}); });
    if (nominal || !open) f(HumanMove{{}, kWait, false});
    else if (s.d > 0) f(HumanMove{{}, kWait, true});
    else if (s.pending && s.free_wait) {
      // With d = 0 a wait is refused, but an action lost to the robot's is a free wait.
      const AssemblyAction lost{s.r.kind == kRework ? Verb::rework : Verb::start, s.r.op};
      f(HumanMove{lost, kWait, false});
    }
  }

  State<W> human_applied(const State<W>& s, const HumanMove& m) const {
    State<W> c = s;
    c.pending = c.open0 = c.free_wait = false;
    const int x = m.action.op;
    switch (m.kind) {
      case kStart: c.h = {kStart, static_cast<int16_t>(x), dur_[1][x]}; break;
      case kMistake: c.h = {kMistake, static_cast<int16_t>(x), dur_[1][x]}, --c.k; break;
      case kRework: c.h = {kRework, static_cast<int16_t>(x), rework_[1][x]}; break;
      default: c.h = {kWait, -1, 1}, c.d -= m.uses_delay; break;
    }
    // The human has decided: the hold of this instant has done its work, unless the shield asks
    // at the robot's decision whether it kept correct work from the human (a wait changed nothing).
    if (m.kind == kWait && shielded_) canonical(c);
    else c.held = -1;
    return c;
  }

  // Every agent is busy: time runs to the next instant at which one is free. Returns how long.
  int32_t run_to_next_instant(State<W>& s) const {
    const int32_t delta = std::min(s.r.rem, s.h.rem);
    s.held = -1;
    s.pending = s.open0 = s.free_wait = false;
    for (Job* j : {&s.r, &s.h}) {
      j->rem -= delta;
      if (j->rem > 0) continue;
      switch (j->kind) {
        case kStart: s.done.set(j->op); break;
        case kMistake: s.bad.set(j->op); break;  // defective even if its predecessors are done now
        case kRework: s.bad.clear(j->op); break;
        case kHold: s.held = j->op; break;
        default: break;
      }
      *j = Job{};
    }
    if (s.done != all_) canonical(s);
    return delta;
  }

  // Whether the human decides at s: first, under alternating turns; knowing the robot's choice,
  // under simultaneous turns; alone, when the robot is busy.
  bool human_decides(const State<W>& s) const {
    return s.h.kind == kFree && (s.pending || alternating_ || s.r.kind != kFree);
  }

 protected:
  int n_;
  Objective objective_;
  HumanBudget budget_;
  bool simultaneous_ = false, alternating_ = true, hold_ = true;
  // Set by the solver from its request: the robot's moves are the shield's (shield_), or the
  // robot plays under the shield, the programme's or a policy's mask (shielded_).
  bool shield_ = false;
  bool shielded_ = false;
  std::vector<OpIndex> topological_;
  std::vector<Bits<W>> pred_;
  Bits<W> all_, robot_can_, human_can_;
  std::vector<int32_t> dur_[kNumAgents], rework_[kNumAgents];
};

}  // namespace rarl::solver

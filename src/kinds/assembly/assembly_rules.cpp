#include "kinds/assembly/assembly_rules.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace rarl {

std::string_view name_of(Work w) {
  switch (w) {
    case Work::free: return "free";
    case Work::start: return "start";
    case Work::mistake: return "mistake";
    case Work::rework: return "rework";
    case Work::hold: return "hold";
    case Work::wait: return "wait";
  }
  return "?";
}

std::string_view name_of(AssemblyEvent e) {
  switch (e) {
    case AssemblyEvent::start: return "start";
    case AssemblyEvent::mistake: return "mistake";
    case AssemblyEvent::finish: return "finish";
    case AssemblyEvent::defective: return "defective";
    case AssemblyEvent::rework: return "rework";
    case AssemblyEvent::hold: return "hold";
    case AssemblyEvent::wait: return "wait";
    case AssemblyEvent::delay: return "delay";
  }
  return "?";
}

namespace {

constexpr int kRobot = 0, kHuman = 1;

// The shield's questions at a robot decision (robot_stalls in the header says why they are asked).
struct ShieldView {
  const AssemblyLayout& L;
  const AssemblyEpisode& ep;
  const uint8_t* status;
  const int16_t* missing;

  bool todo(OpIndex x) const { return status[x] == static_cast<uint8_t>(OpStatus::todo); }
  bool robot_has_work() const {
    for (OpIndex x = 0; x < L.n; ++x)
      if (L.can(Agent::robot, x) && ((todo(x) && missing[x] == 0) || status[x] == static_cast<uint8_t>(OpStatus::defective)))
        return true;
    return false;
  }
  bool human_could_start(OpIndex x) const {
    return x >= 0 && L.can(Agent::human, x) && todo(x) && (ep.mistakes_left > 0 || missing[x] == 0);
  }
  // May the human's answer to a robot wait (x < 0) or hold of x be a wait that uses nothing?
  // Under alternating turns it has answered already; under simultaneous it decides now: its
  // waits are free when nothing correct is open, and with d = 0 a start lost to the hold is one
  // (a correct start or, while k > 0, a mistake's: holding part after part the human reaches
  // for out of order would otherwise stall it for ever).
  bool human_may_idle(OpIndex x) const {
    const Work h = ep.agent[index_of(Agent::human)].work;
    if (h == Work::wait) return !ep.human_open;
    if (h != Work::free) return false;
    if (!ep.human_open) return true;
    return ep.delay_left == 0 && human_could_start(x) && x != ep.held;
  }
  // A hold that lets the human idle is still the robot's to take once, under simultaneous turns,
  // when it has work for the next instant: it takes a part the human could start from it at this
  // very instant (a mistake, or the one start it would make), which the robust robot may want;
  // the hold then protects that part (as the solver keeps `held`), so the next robot must work.
  bool hold_once(OpIndex x, bool has_work) const {
    return ep.decides(Agent::human) && has_work && human_could_start(x) && !human_could_start(ep.held);
  }
  bool stalls(AssemblyAction a, bool has_work) const {
    if (a.verb == Verb::wait) return has_work && human_may_idle(-1);
    return a.verb == Verb::hold && human_may_idle(a.op) && !hold_once(a.op, has_work);
  }
};

// One step in progress: the pieces every rule needs, gathered so helpers stay short.
struct Step {
  const AssemblyLayout& L;
  AssemblyEpisode& ep;
  const AssemblyBuffers& b;
  AssemblyStepOutcome* out;

  OpStatus status(OpIndex x) const { return static_cast<OpStatus>(b.status[x]); }

  // Open to an agent: it may start x correctly, or rework it, now (the human: unless held).
  bool open_to(int a, OpIndex x) const {
    const Agent agent = kAgents[a];
    if (!L.can(agent, x)) return false;
    const OpStatus s = status(x);
    if (s == OpStatus::defective) return true;
    return s == OpStatus::todo && b.missing[x] == 0 && !(a == kHuman && x == ep.held);
  }

  bool human_has_open_work() const {
    for (OpIndex x = 0; x < L.n; ++x)
      if (open_to(kHuman, x)) return true;
    return false;
  }

  // The features of operation x in both agents' observations.
  void write_op(OpIndex x) {
    const AgentWork* on = nullptr;
    float on_robot = 0, on_human = 0;
    if (ep.agent[kRobot].op == x) on = &ep.agent[kRobot], on_robot = 1;
    if (ep.agent[kHuman].op == x) on = &ep.agent[kHuman], on_human = 1;
    const float left = on ? static_cast<float>(on->remaining) / static_cast<float>(on->length) : 0.0f;
    const int s = b.status[x];
    for (int a = 0; a < kNumAgents; ++a) {
      float* f = b.observation[a];
      if (!f) continue;
      f += static_cast<size_t>(x) * kOpFeatures;
      for (int k = 0; k < kOpRobotOn; ++k) f[k] = k == s ? 1.0f : 0.0f;
      f[kOpRobotOn] = on_robot;
      f[kOpHumanOn] = on_human;
      f[kOpTimeLeft] = left;
      const float open = open_to(a, x) ? 1.0f : 0.0f;
      // Opened past the longest, or closed at it: the longest moves (else this mark is all that changes).
      if (f[kOpOpenToMe] != open) moved[a] |= open != 0.0f ? L.tail[x] > ep.longest_open[a] : L.tail[x] == ep.longest_open[a];
      f[kOpOpenToMe] = open;
      f[kOpLongestOpen] = open != 0.0f && L.tail[x] == ep.longest_open[a] ? 1.0f : 0.0f;
    }
  }

  // kOpLongestOpen depends on every open operation. write_op marks its operation against the
  // longest open path as it was; only where that may have moved this step (or `all`: a state
  // set from outside) is the longest found again and every mark rewritten. (Rewritten whole
  // every step, it made a step a third slower.)
  bool moved[kNumAgents] = {false, false};
  void write_longest_open(bool all) {
    for (int a = 0; a < kNumAgents; ++a) {
      float* const obs = b.observation[a];
      if (!obs || !(all || moved[a])) continue;
      int32_t longest = -1;
      const float* f = obs;
      for (OpIndex x = 0; x < L.n; ++x, f += kOpFeatures) longest = std::max(longest, f[kOpOpenToMe] != 0.0f ? L.tail[x] : -1);
      if (!all && longest == ep.longest_open[a]) continue;
      ep.longest_open[a] = longest;
      float* g = obs;
      for (OpIndex x = 0; x < L.n; ++x, g += kOpFeatures)
        g[kOpLongestOpen] = g[kOpOpenToMe] != 0.0f && L.tail[x] == longest ? 1.0f : 0.0f;
    }
  }

  void write_globals() {
    for (int a = 0; a < kNumAgents; ++a) {
      float* g = b.observation[a];
      if (!g) continue;
      g += static_cast<size_t>(L.n) * kOpFeatures;
      g[kObsDoneShare] = static_cast<float>(ep.done_count) / static_cast<float>(L.n);
      g[kObsMistakesLeft] = static_cast<float>(ep.mistakes_left);
      g[kObsDelayLeft] = static_cast<float>(ep.delay_left);
      g[kObsSelfFree] = ep.agent[a].work == Work::free ? 1.0f : 0.0f;
      g[kObsOtherFree] = ep.agent[1 - a].work == Work::free ? 1.0f : 0.0f;
      const AgentWork& other = ep.agent[1 - a];
      g[kObsOtherLeft] = other.work == Work::free ? 0.0f : static_cast<float>(other.remaining) / L.critical_path;
      g[kObsOtherEndsNext] = other.work != Work::free && other.remaining == 1 ? 1.0f : 0.0f;
    }
  }

  // The masks say what refusal_of says less what the shield removes from the robot's (robot_stalls),
  // written in one pass per agent because they are rewritten on every step (the random-play
  // harness checks the two agree on every action).
  void write_masks() {
    const int n = L.n;
    const uint8_t todo = static_cast<uint8_t>(OpStatus::todo), defective = static_cast<uint8_t>(OpStatus::defective);
    for (int a = 0; a < kNumAgents; ++a) {
      uint8_t* m = b.mask[a];
      if (!m) continue;
      if (!ep.decides(kAgents[a])) {
        std::fill_n(m, L.num_actions, uint8_t{0});
        m[0] = 1;  // an agent that does not decide "waits": its action is ignored
        continue;
      }
      const int32_t* can = &L.duration[static_cast<size_t>(a) * n];
      if (a == kRobot) {
        m[1] = ep.await_length() > 0;
        const ShieldView shield{L, ep, b.status, b.missing};
        const bool work = shield.robot_has_work();
        const uint8_t hold = L.task.rules.robot_hold;
        for (OpIndex x = 0; x < n; ++x) {
          const uint8_t s = b.status[x], able = can[x] > 0;
          m[kGlobalActions + x] = (s == todo) & able & (b.missing[x] == 0);
          m[kGlobalActions + n + x] = (s == defective) & able;
          m[kGlobalActions + 2 * n + x] = (s == todo) & hold && !shield.stalls({Verb::hold, x}, work);
        }
        m[0] = !shield.stalls({}, work);
      } else {
        m[0] = !(ep.human_open && ep.delay_left == 0);
        m[1] = 0;
        const bool mistakes = ep.mistakes_left > 0;
        for (OpIndex x = 0; x < n; ++x) {
          const uint8_t s = b.status[x], able = can[x] > 0;
          m[kGlobalActions + x] = (s == todo) & able & (x != ep.held) & ((b.missing[x] == 0) | mistakes);
          m[kGlobalActions + n + x] = (s == defective) & able;
          m[kGlobalActions + 2 * n + x] = 0;
        }
      }
    }
  }

  // Who decides at this instant: the free agents; under alternating turns the human first.
  void choose_deciders() {
    const bool robot_free = ep.free(Agent::robot), human_free = ep.free(Agent::human);
    ep.deciding = 0;
    if (human_free) ep.deciding |= 1u << kHuman;
    if (robot_free && !(human_free && L.task.rules.turns == Turns::alternating)) ep.deciding |= 1u << kRobot;
    ep.human_open = human_has_open_work();
  }

  void record(int a, AssemblyEvent e, AssemblyAction action, bool conflict = false) {
    if (!out) return;
    AssemblyRecord& r = out->records[out->count++];
    r = {ep.t, kAgents[a], e, action, conflict, ep.mistakes_left, ep.delay_left, 0.0};
  }

  void begin(int a, Work w, OpIndex x, int32_t length) {
    ep.agent[a] = {w, x, length, length, ep.t};
  }

  // A wait: it uses a unit of the delay budget when the human had correct work open.
  void wait(int a, bool human_open, bool conflict) {
    const bool delay = a == kHuman && human_open && ep.delay_left > 0;
    if (delay) --ep.delay_left;
    begin(a, Work::wait, -1, 1);
    record(a, delay ? AssemblyEvent::delay : AssemblyEvent::wait, {}, conflict);
  }

  void apply(int a, AssemblyAction act, bool human_open) {
    const Agent agent = kAgents[a];
    const OpIndex x = act.op;
    switch (act.verb) {
      case Verb::wait:
        wait(a, human_open, false);
        return;
      case Verb::await:
        begin(a, Work::wait, -1, ep.await_length());
        record(a, AssemblyEvent::wait, act);
        return;
      case Verb::start: {
        const bool mistake = b.missing[x] > 0;  // only a human start can be out of order
        if (mistake) --ep.mistakes_left;
        b.status[x] = static_cast<uint8_t>(OpStatus::active);
        begin(a, mistake ? Work::mistake : Work::start, x, L.duration_of(agent, x));
        record(a, mistake ? AssemblyEvent::mistake : AssemblyEvent::start, act);
        break;
      }
      case Verb::rework:
        b.status[x] = static_cast<uint8_t>(OpStatus::reworking);
        begin(a, Work::rework, x, L.rework_of(agent, x));
        record(a, AssemblyEvent::rework, act);
        break;
      case Verb::hold:
        begin(a, Work::hold, x, 1);
        record(a, AssemblyEvent::hold, act);
        break;
    }
    write_op(x);
  }

  // Work of agent a that ends at this instant.
  void finish(int a) {
    AgentWork& w = ep.agent[a];
    const OpIndex x = w.op;
    const AssemblyAction was{w.work == Work::rework ? Verb::rework : w.work == Work::hold ? Verb::hold : Verb::start, x};
    const Work work = w.work;
    w = {};
    switch (work) {
      case Work::start:
        b.status[x] = static_cast<uint8_t>(OpStatus::done);
        ++ep.done_count;
        for (int32_t i = L.succ_begin[x]; i < L.succ_begin[x + 1]; ++i)
          if (--b.missing[L.succ[i]] == 0) write_op(L.succ[i]);
        record(a, AssemblyEvent::finish, was);
        break;
      case Work::mistake:  // defective even if its predecessors were done meanwhile
        b.status[x] = static_cast<uint8_t>(OpStatus::defective);
        record(a, AssemblyEvent::defective, was);
        break;
      case Work::rework:
        b.status[x] = static_cast<uint8_t>(OpStatus::todo);
        record(a, AssemblyEvent::finish, was);
        break;
      case Work::hold:
        ep.held = x;  // protects the human's decisions at this instant
        break;
      case Work::wait:
      case Work::free:
        break;
    }
    if (x >= 0) write_op(x);
  }

  // Every agent is busy: time runs to the next instant at which one is free.
  void advance() {
    AgentWork* w = ep.agent;
    const int32_t delta = std::min(w[kRobot].remaining, w[kHuman].remaining);
    const OpIndex was_held = ep.held;
    ep.held = -1;
    const int32_t max_time = L.task.rules.max_time;
    int32_t elapsed = delta;
    if (delta > max_time - ep.t) {  // the episode is cut off before anything ends
      elapsed = max_time - ep.t;
      ep.t = max_time;
      for (int a = 0; a < kNumAgents; ++a) w[a].remaining -= elapsed;
      ep.truncated = true;
    } else {
      ep.t += delta;
      for (int a = 0; a < kNumAgents; ++a) {
        w[a].remaining -= delta;
        if (w[a].remaining == 0) finish(a);
      }
      if (ep.done_count == L.n) ep.terminated = true;
      else if (ep.t >= max_time) ep.truncated = true;
    }
    for (int a = 0; a < kNumAgents; ++a)
      if (w[a].op >= 0) write_op(w[a].op);
    if (was_held >= 0) write_op(was_held);
    if (ep.held >= 0) write_op(ep.held);
    const double r[kNumAgents] = {-static_cast<double>(elapsed), static_cast<double>(elapsed)};
    for (int a = 0; a < kNumAgents; ++a) ep.returns[a] += r[a];
    if (out) {
      out->elapsed = elapsed;
      for (int a = 0; a < kNumAgents; ++a) out->reward[a] = r[a];
    }
  }
};

}  // namespace

void reset_assembly(const AssemblyLayout& L, AssemblyEpisode& ep, const AssemblyBuffers& b) {
  ep = {};
  ep.mistakes_left = L.task.human.mistakes;
  ep.delay_left = L.task.human.delay;
  std::fill_n(b.status, L.n, static_cast<uint8_t>(OpStatus::todo));
  std::copy(L.pred_count.begin(), L.pred_count.end(), b.missing);
  observe_assembly(L, ep, b);
}

void observe_assembly(const AssemblyLayout& L, AssemblyEpisode& ep, const AssemblyBuffers& b) {
  Step s{L, ep, b, nullptr};
  s.choose_deciders();
  for (OpIndex x = 0; x < L.n; ++x) s.write_op(x);
  s.write_longest_open(true);
  s.write_globals();
  s.write_masks();
}

Refusal refusal_of(const AssemblyLayout& L, const AssemblyEpisode& ep, AssemblyView b, Agent agent, AssemblyAction act) {
  if (ep.over() || !ep.decides(agent)) return Refusal::not_deciding;
  const bool human = agent == Agent::human;
  if (act.verb == Verb::wait) return human && ep.human_open && ep.delay_left == 0 ? Refusal::must_work : Refusal::none;
  if (act.verb == Verb::await) return human ? Refusal::human_cannot_await : ep.await_length() > 0 ? Refusal::none : Refusal::nothing_to_await;
  if (act.op < 0 || act.op >= L.n) return Refusal::no_such_operation;
  const OpIndex x = act.op;
  const auto status = static_cast<OpStatus>(b.status[x]);
  switch (act.verb) {
    case Verb::start:
      if (status != OpStatus::todo) return Refusal::not_todo;
      if (!L.can(agent, x)) return Refusal::cannot_do;
      if (human && x == ep.held) return Refusal::held;
      if (b.missing[x] > 0) {
        if (!human) return Refusal::predecessors_open;
        if (ep.mistakes_left == 0) return Refusal::no_mistakes_left;
      }
      return Refusal::none;
    case Verb::rework:
      if (status != OpStatus::defective) return Refusal::not_defective;
      return L.can(agent, x) ? Refusal::none : Refusal::cannot_do;
    case Verb::hold:
      if (human) return Refusal::human_cannot_hold;
      if (!L.task.rules.robot_hold) return Refusal::hold_not_allowed;
      return status == OpStatus::todo ? Refusal::none : Refusal::not_todo;
    case Verb::wait:
    case Verb::await:
      break;
  }
  return Refusal::none;
}

bool robot_stalls(const AssemblyLayout& L, const AssemblyEpisode& ep, AssemblyView b, AssemblyAction act) {
  if (ep.over() || !ep.decides(Agent::robot) || (act.verb != Verb::wait && act.verb != Verb::hold)) return false;
  const ShieldView shield{L, ep, b.status, b.missing};
  return shield.stalls(act, shield.robot_has_work());
}

std::string explain(Refusal r, const AssemblyLayout& L, const AssemblyEpisode& ep, AssemblyView b, Agent agent,
                    AssemblyAction act) {
  const std::string who(name_of(agent));
  const std::string id = act.op >= 0 && act.op < L.n ? L.task.op(act.op).id : "?";
  switch (r) {
    case Refusal::none: return "";
    case Refusal::not_deciding:
      return ep.over() ? "the episode is over" : "the " + who + " does not decide now";
    case Refusal::no_such_operation: return "there is no such operation";
    case Refusal::not_todo:
      return fmt::format("'{}' is {}, not waiting to be done", id, name_of(static_cast<OpStatus>(b.status[act.op])));
    case Refusal::cannot_do: return fmt::format("the {} cannot do '{}' (the task gives it no {} duration)", who, id, who);
    case Refusal::predecessors_open: {
      std::string open;
      for (OpIndex p : L.task.op(act.op).after)
        if (b.status[p] != static_cast<uint8_t>(OpStatus::done)) open += (open.empty() ? "" : ", ") + L.task.op(p).id;
      return fmt::format("the robot cannot start '{}' before its predecessors are done ({} not done)", id, open);
    }
    case Refusal::no_mistakes_left:
      return fmt::format("starting '{}' now is a mistake (its predecessors are not done) and no mistakes are left", id);
    case Refusal::held: return fmt::format("the robot holds '{}' at this instant", id);
    case Refusal::not_defective:
      return fmt::format("'{}' is {}, not defective: only defective operations are reworked", id,
                         name_of(static_cast<OpStatus>(b.status[act.op])));
    case Refusal::hold_not_allowed: return "rules.robot_hold is false: the robot may not hold parts";
    case Refusal::human_cannot_hold: return "only the robot may hold a part";
    case Refusal::must_work:
      return "the human may not wait: correct work is open to it and its delay budget is used up";
    case Refusal::human_cannot_await: return "only the robot may await the human's next decision";
    case Refusal::nothing_to_await:
      return "the human is not at work that ends after the next instant: there is nothing to await (a wait is one unit)";
  }
  return "refused";
}

void step_assembly(const AssemblyLayout& L, AssemblyEpisode& ep, const AssemblyBuffers& b, const int32_t actions[kNumAgents],
                   AssemblyStepOutcome& out) {
  if (ep.over()) throw std::logic_error("step_assembly: the episode is over");
  out.count = 0;
  out.elapsed = 0;
  out.acted[kRobot] = ep.decides(Agent::robot);
  out.acted[kHuman] = ep.decides(Agent::human);
  out.reward[kRobot] = out.reward[kHuman] = 0;
  AssemblyAction act[kNumAgents];
  for (int a = 0; a < kNumAgents; ++a) {
    if (!out.acted[a]) continue;
    act[a] = action_at(actions[a], L.n);
    if (refusal_of(L, ep, {b.status, b.missing}, kAgents[a], act[a]) != Refusal::none)
      throw std::logic_error("step_assembly: an action the rules refuse");
  }
  Step s{L, ep, b, &out};
  const bool human_open = ep.human_open;  // judged at the start of the instant
  if (out.acted[kRobot]) s.apply(kRobot, act[kRobot], human_open);
  if (out.acted[kHuman]) {
    // Simultaneous turns: an action on the operation the robot took this instant is a wait.
    const AssemblyAction& h = act[kHuman];
    const AgentWork& r = ep.agent[kRobot];
    const bool conflict = out.acted[kRobot] && h.verb != Verb::wait && h.op == r.op && r.since == ep.t;
    if (conflict) s.wait(kHuman, human_open, true);
    else s.apply(kHuman, h, human_open);
  }
  ++ep.steps;
  if (!ep.free(Agent::robot) && !ep.free(Agent::human)) s.advance();
  for (int i = 0; i < out.count; ++i) {
    AssemblyRecord& rec = out.records[i];
    if (rec.event != AssemblyEvent::finish && rec.event != AssemblyEvent::defective)
      rec.reward = out.reward[index_of(rec.agent)];
  }
  out.terminated = ep.terminated;
  out.truncated = ep.truncated;
  if (!ep.over()) s.choose_deciders();
  else ep.deciding = 0;
  s.write_longest_open(false);
  s.write_globals();
  s.write_masks();
}

}  // namespace rarl

#include "kinds/assembly/assembly_state_json.hpp"

#include <fmt/format.h>

namespace rarl {

Json assembly_state_json(const AssemblyGame& game, const bool reported[kNumAgents]) {
  const AssemblyEpisode& ep = game.state();
  const AssemblyTask& t = game.task();
  Json ops = Json::array();
  for (OpIndex x = 0; x < t.size(); ++x) ops.push_back({{"id", t.op(x).id}, {"status", name_of(game.status(x))}});
  Json agents = Json::object();
  for (Agent a : kAgents) {
    const AgentWork& w = ep.agent[index_of(a)];
    agents[std::string(name_of(a))] = {{"work", name_of(w.work)},
                                       {"operation", w.op >= 0 ? Json(t.op(w.op).id) : Json(nullptr)},
                                       {"remaining", w.remaining},
                                       {"decides", game.decides(a)},
                                       {"reported", reported[index_of(a)]}};
  }
  return {{"kind", "assembly"},
          {"t", ep.t},
          {"terminated", ep.terminated},
          {"truncated", ep.truncated},
          {"mistakes_left", ep.mistakes_left},
          {"delay_left", ep.delay_left},
          {"held", ep.held >= 0 ? Json(t.op(ep.held).id) : Json(nullptr)},
          {"operations", ops},
          {"agents", agents}};
}

namespace {

OpIndex op_named(const AssemblyTask& task, const Json& v, const JsonPath& where) {
  if (!v.is_string()) refuse_at(where, "expected an operation id");
  const std::string& id = v.get_ref<const std::string&>();
  const OpIndex x = task.find(id);
  if (x < 0) refuse_at(where, fmt::format("no operation '{}' in task '{}'", id, task.name));
  return x;
}

Work work_named(std::string_view s, const JsonPath& where) {
  for (Work w : {Work::free, Work::start, Work::mistake, Work::rework, Work::hold, Work::wait})
    if (name_of(w) == s) return w;
  refuse_at(where, "expected free, start, mistake, rework, hold or wait");
}

OpStatus status_named(std::string_view s, const JsonPath& where) {
  for (OpStatus st : {OpStatus::todo, OpStatus::active, OpStatus::done, OpStatus::defective, OpStatus::reworking})
    if (name_of(st) == s) return st;
  refuse_at(where, "expected todo, active, done, defective or reworking");
}

// One agent's work, with the length the rules would have given it.
AgentWork read_work(const Json& j, const AssemblyLayout& L, Agent a, const JsonPath& where) {
  AgentWork w;
  w.work = work_named(string_at(j, "work", where), where / "work");
  if (w.work == Work::free) return w;
  if (w.work == Work::wait) {  // a unit, or the robot's await of the human's work (its length as written)
    w.length = w.remaining = a == Agent::robot && j.contains("remaining") ? int_at(j, "remaining", 1, kMaxTime, where) : 1;
    return w;
  }
  w.op = op_named(L.task, member_at(j, "operation", where), where / "operation");
  if (w.work != Work::hold && !L.can(a, w.op))
    refuse_at(where / "operation", fmt::format("the {} cannot do '{}'", name_of(a), L.task.op(w.op).id));
  w.length = w.work == Work::rework ? L.rework_of(a, w.op) : w.work == Work::hold ? 1 : L.duration_of(a, w.op);
  w.remaining = int_at(j, "remaining", 1, w.length, where);
  return w;
}

}  // namespace

void read_assembly_state(const Json& state, const AssemblyLayout& L, AssemblyEpisode& ep, const AssemblyBuffers& b,
                         const JsonPath& where) {
  check_state_kind(state, "assembly", where);
  const AssemblyTask& task = L.task;
  ep = AssemblyEpisode{};
  ep.t = state.contains("t") ? int_at(state, "t", 0, kMaxTime, where) : 0;
  ep.mistakes_left = int_at(state, "mistakes_left", 0, kMaxBudget, where);
  ep.delay_left = int_at(state, "delay_left", 0, kMaxBudget, where);
  if (const auto it = state.find("held"); it != state.end() && !it->is_null()) ep.held = op_named(task, *it, where / "held");

  const Json& ops = member_at(state, "operations", where);
  const JsonPath ops_at = where / "operations";
  if (!ops.is_array() || ops.size() != static_cast<size_t>(L.n))
    refuse_at(ops_at, fmt::format("expected an array of the task's {} operations", L.n));
  constexpr uint8_t kUnseen = 0xFF;  // not a status: an operation not given yet
  std::fill_n(b.status, L.n, kUnseen);
  for (size_t i = 0; i < ops.size(); ++i) {
    const JsonPath at = ops_at[i];
    const OpIndex x = op_named(task, member_at(ops[i], "id", at), at / "id");
    if (b.status[x] != kUnseen) refuse_at(at / "id", fmt::format("'{}' is given twice", task.op(x).id));
    b.status[x] = static_cast<uint8_t>(status_named(string_at(ops[i], "status", at), at / "status"));
  }

  const Json& agents = member_at(state, "agents", where);
  const JsonPath agents_at = where / "agents";
  for (Agent a : kAgents)
    ep.agent[index_of(a)] = read_work(member_at(agents, name_of(a).data(), agents_at), L, a, agents_at / name_of(a));
  // The pieces must agree: work on an operation shows in its status, and the other way round.
  for (Agent a : kAgents) {
    const AgentWork& w = ep.agent[index_of(a)];
    if (w.op < 0) continue;
    const auto st = static_cast<OpStatus>(b.status[w.op]);
    const OpStatus want = w.work == Work::rework ? OpStatus::reworking : w.work == Work::hold ? OpStatus::todo : OpStatus::active;
    if (st != want)
      refuse_at(agents_at / name_of(a),
          fmt::format("{} of '{}' while it is {} (expected {})", name_of(w.work), task.op(w.op).id, name_of(st), name_of(want)));
  }
  if (ep.agent[0].op >= 0 && ep.agent[0].op == ep.agent[1].op)
    refuse_at(agents_at, fmt::format("both agents are on '{}'", task.op(ep.agent[0].op).id));
  for (OpIndex x = 0; x < L.n; ++x) {
    const auto st = static_cast<OpStatus>(b.status[x]);
    if (st == OpStatus::active || st == OpStatus::reworking) {
      const bool worked = (ep.agent[0].op == x && ep.agent[0].work != Work::hold) || (ep.agent[1].op == x && ep.agent[1].work != Work::hold);
      if (!worked) refuse_at(ops_at, fmt::format("'{}' is {} but no agent works on it", task.op(x).id, name_of(st)));
    }
    if (st == OpStatus::done) ++ep.done_count;
    int16_t missing = 0;
    for (OpIndex p : task.op(x).after) missing += b.status[p] != static_cast<uint8_t>(OpStatus::done);
    b.missing[x] = missing;
  }
  ep.terminated = ep.done_count == L.n;
  ep.truncated = !ep.terminated && ep.t >= task.rules.max_time;
  observe_assembly(L, ep, b);
}

}  // namespace rarl

#include "serve/state_json.hpp"

#include <fmt/format.h>

#include "task/assembly_task.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

[[noreturn]] void bad(const JsonPath& where, const std::string& what) { throw Refused{400, where.str() + ": " + what}; }

const Json& member(const Json& j, const char* key, const JsonPath& where) {
  if (!j.is_object()) bad(where, "expected an object");
  const auto it = j.find(key);
  if (it == j.end()) bad(where, fmt::format("expected \"{}\"", key));
  return *it;
}

const std::string& string_at(const Json& j, const char* key, const JsonPath& where) {
  const Json& v = member(j, key, where);
  if (!v.is_string()) bad(where / key, "expected a string");
  return v.get_ref<const std::string&>();
}

// An integer within [low, high]; doubles and huge numbers are refused, not rounded.
int int_at(const Json& j, const char* key, int low, int high, const JsonPath& where) {
  const Json& v = member(j, key, where);
  if (!v.is_number_integer()) bad(where / key, "expected an integer");
  const auto x = v.get<int64_t>();
  if (v.is_number_unsigned() ? v.get<uint64_t>() > static_cast<uint64_t>(high) : (x < low || x > high))
    bad(where / key, fmt::format("expected {} to {}", low, high));
  return static_cast<int>(x);
}

void check_kind(const Json& state, std::string_view kind, const JsonPath& where) {
  if (!state.is_object()) bad(where, "expected a state object");
  if (const auto it = state.find("kind"); it != state.end() && (!it->is_string() || it->get_ref<const std::string&>() != kind))
    bad(where / "kind", fmt::format("this policy plays {} states", kind));
}

}  // namespace

std::string JsonPath::str() const {
  if (!parent) return key.empty() ? fmt::format("[{}]", index) : std::string(key);
  std::string s = parent->str();
  if (key.empty()) return s + fmt::format("[{}]", index);
  return s.append(".").append(key);
}

Json grid_state_json(const Game& game, const std::string history[kNumAgents], const bool reported[kNumAgents]) {
  const EpisodeState& s = game.state();
  const Task& task = game.layout().task;
  Json agents = Json::object(), hist = Json::object();
  for (Agent a : kAgents) {
    const AgentState& st = s.agent[index_of(a)];
    agents[std::string(name_of(a))] = {{"state", st.cell >= 0 ? Json(task.state_at(st.cell)) : Json(nullptr)},
                                       {"done", st.done},
                                       {"acts", game.acts(a)},
                                       {"reported", reported[index_of(a)]}};
    hist[std::string(name_of(a))] = history[index_of(a)];
  }
  return {{"kind", "grid"}, {"step", s.time_step}, {"terminated", s.terminated}, {"truncated", s.truncated},
          {"agents", agents}, {"history", hist}};
}

void replay_grid_state(const Json& state, Game& game, const JsonPath& where) {
  check_kind(state, "grid", where);
  const Json& history = member(state, "history", where);
  const JsonPath at = where / "history";
  if (!history.is_object()) bad(at, "expected {\"robot\": LETTERS, \"human\": LETTERS}");
  std::vector<Action> letters[kNumAgents];
  for (Agent a : kAgents) {
    const auto it = history.find(name_of(a));
    if (it == history.end()) continue;  // an agent that never acted
    if (!it->is_string()) bad(at / name_of(a), "expected a string of the letters U D L R W");
    try {
      letters[index_of(a)] = parse_actions(it->get_ref<const std::string&>(), "history");
    } catch (const InputError& e) {
      bad(at / name_of(a), e.problem() + (e.expected().empty() ? "" : " (" + e.expected() + ")"));
    }
  }
  game.reset();
  size_t used[kNumAgents] = {0, 0};
  const auto has_letter = [&](Agent a) { return !game.acts(a) || used[index_of(a)] < letters[index_of(a)].size(); };
  while (!game.over() && has_letter(Agent::robot) && has_letter(Agent::human)) {
    Action act[kNumAgents] = {Action::wait, Action::wait};
    for (Agent a : kAgents)
      if (game.acts(a)) act[index_of(a)] = letters[index_of(a)][used[index_of(a)]++];
    game.step(act[index_of(Agent::robot)], act[index_of(Agent::human)]);
  }
  for (Agent a : kAgents)
    if (const size_t left = letters[index_of(a)].size() - used[index_of(a)]; left > 0)
      bad(at / name_of(a),
          fmt::format("{} letter{} past the steps the {} acts in ({} played{})", left, left == 1 ? "" : "s", name_of(a),
                      game.state().time_step, game.over() ? ", the episode over" : ", the other agent's letters ended"));
}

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
  if (!v.is_string()) bad(where, "expected an operation id");
  const std::string& id = v.get_ref<const std::string&>();
  const OpIndex x = task.find(id);
  if (x < 0) bad(where, fmt::format("no operation '{}' in task '{}'", id, task.name));
  return x;
}

Work work_named(std::string_view s, const JsonPath& where) {
  for (Work w : {Work::free, Work::start, Work::mistake, Work::rework, Work::hold, Work::wait})
    if (name_of(w) == s) return w;
  bad(where, "expected free, start, mistake, rework, hold or wait");
}

OpStatus status_named(std::string_view s, const JsonPath& where) {
  for (OpStatus st : {OpStatus::todo, OpStatus::active, OpStatus::done, OpStatus::defective, OpStatus::reworking})
    if (name_of(st) == s) return st;
  bad(where, "expected todo, active, done, defective or reworking");
}

// One agent's work, with the length the rules would have given it.
AgentWork read_work(const Json& j, const AssemblyLayout& L, Agent a, const JsonPath& where) {
  AgentWork w;
  w.work = work_named(string_at(j, "work", where), where / "work");
  if (w.work == Work::free) return w;
  if (w.work == Work::wait) {
    w.length = w.remaining = 1;
    return w;
  }
  w.op = op_named(L.task, member(j, "operation", where), where / "operation");
  if (w.work != Work::hold && !L.can(a, w.op))
    bad(where / "operation", fmt::format("the {} cannot do '{}'", name_of(a), L.task.op(w.op).id));
  w.length = w.work == Work::rework ? L.rework_of(a, w.op) : w.work == Work::hold ? 1 : L.duration_of(a, w.op);
  w.remaining = int_at(j, "remaining", 1, w.length, where);
  return w;
}

}  // namespace

void read_assembly_state(const Json& state, const AssemblyLayout& L, AssemblyEpisode& ep, const AssemblyBuffers& b,
                         const JsonPath& where) {
  check_kind(state, "assembly", where);
  const AssemblyTask& task = L.task;
  ep = AssemblyEpisode{};
  ep.t = state.contains("t") ? int_at(state, "t", 0, kMaxTime, where) : 0;
  ep.mistakes_left = int_at(state, "mistakes_left", 0, kMaxBudget, where);
  ep.delay_left = int_at(state, "delay_left", 0, kMaxBudget, where);
  if (const auto it = state.find("held"); it != state.end() && !it->is_null()) ep.held = op_named(task, *it, where / "held");

  const Json& ops = member(state, "operations", where);
  const JsonPath ops_at = where / "operations";
  if (!ops.is_array() || ops.size() != static_cast<size_t>(L.n))
    bad(ops_at, fmt::format("expected an array of the task's {} operations", L.n));
  constexpr uint8_t kUnseen = 0xFF;  // not a status: an operation not given yet
  std::fill_n(b.status, L.n, kUnseen);
  for (size_t i = 0; i < ops.size(); ++i) {
    const JsonPath at = ops_at[i];
    const OpIndex x = op_named(task, member(ops[i], "id", at), at / "id");
    if (b.status[x] != kUnseen) bad(at / "id", fmt::format("'{}' is given twice", task.op(x).id));
    b.status[x] = static_cast<uint8_t>(status_named(string_at(ops[i], "status", at), at / "status"));
  }

  const Json& agents = member(state, "agents", where);
  const JsonPath agents_at = where / "agents";
  for (Agent a : kAgents)
    ep.agent[index_of(a)] = read_work(member(agents, name_of(a).data(), agents_at), L, a, agents_at / name_of(a));
  // The pieces must agree: work on an operation shows in its status, and the other way round.
  for (Agent a : kAgents) {
    const AgentWork& w = ep.agent[index_of(a)];
    if (w.op < 0) continue;
    const auto st = static_cast<OpStatus>(b.status[w.op]);
    const OpStatus want = w.work == Work::rework ? OpStatus::reworking : w.work == Work::hold ? OpStatus::todo : OpStatus::active;
    if (st != want)
      bad(agents_at / name_of(a),
          fmt::format("{} of '{}' while it is {} (expected {})", name_of(w.work), task.op(w.op).id, name_of(st), name_of(want)));
  }
  if (ep.agent[0].op >= 0 && ep.agent[0].op == ep.agent[1].op)
    bad(agents_at, fmt::format("both agents are on '{}'", task.op(ep.agent[0].op).id));
  for (OpIndex x = 0; x < L.n; ++x) {
    const auto st = static_cast<OpStatus>(b.status[x]);
    if (st == OpStatus::active || st == OpStatus::reworking) {
      const bool worked = (ep.agent[0].op == x && ep.agent[0].work != Work::hold) || (ep.agent[1].op == x && ep.agent[1].work != Work::hold);
      if (!worked) bad(ops_at, fmt::format("'{}' is {} but no agent works on it", task.op(x).id, name_of(st)));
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

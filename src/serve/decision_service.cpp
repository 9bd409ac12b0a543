#include "serve/decision_service.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "eval/assembly_eval.hpp"
#include "eval/evaluate.hpp"
#include "game/action.hpp"
#include "game/game.hpp"
#include "rl/trainer.hpp"
#include "task/task_file.hpp"
#include "util/input_error.hpp"
#include "util/random.hpp"
#include "util/text_file.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// A reply that is not 200: a JSON error with the status.
struct Refused {
  int status;
  std::string message;
};

ServiceReply reply(int status, const Json& j) { return {status, j.dump()}; }

std::optional<Agent> agent_named(const Json& v) {
  if (!v.is_string()) return std::nullopt;
  const std::string s = v.get<std::string>();
  if (s == "robot") return Agent::robot;
  if (s == "human") return Agent::human;
  return std::nullopt;
}

// One loaded run.
struct Policy {
  std::string name;
  TaskKind kind = TaskKind::grid;
  std::string task_name;
  std::unique_ptr<TrainedRun> grid;
  std::unique_ptr<AssemblyRun> assembly;
};

// The probabilities of the legal actions and the critic's value, for `next`.
Json decision_json(Learner& learner, std::span<const float> obs, std::span<const uint8_t> mask,
                   const std::function<std::string(int)>& name_of_action) {
  const Learner::Decision d = learner.decide(obs, mask);
  Json probs = Json::object();
  for (size_t a = 0; a < d.probabilities.size(); ++a)
    if (mask.empty() || mask[a]) probs[name_of_action(static_cast<int>(a))] = d.probabilities[a];
  return {{"action", name_of_action(d.action)}, {"probabilities", probs}, {"value", d.value}};
}

class Session {
 public:
  virtual ~Session() = default;
  virtual Json state() const = 0;
  // The action of `agent` given as text; the step's records when it was played.
  virtual Json act(Agent agent, const std::string& action) = 0;
  virtual Json next() = 0;
  virtual bool over() const = 0;
};

// A grid episode: a time step is played once every acting agent has reported its action.
class GridSession final : public Session {
 public:
  explicit GridSession(TrainedRun& run) : run_(run), game_(run.task, Mode::multi) {}

  Json state() const override {
    const EpisodeState& s = game_.state();
    Json agents = Json::object();
    for (Agent a : kAgents) {
      const AgentState& st = s.agent[index_of(a)];
      agents[std::string(name_of(a))] = {{"state", st.cell >= 0 ? Json(run_.task.state_at(st.cell)) : Json(nullptr)},
                                         {"done", st.done},
                                         {"acts", game_.acts(a)},
                                         {"reported", pending_[index_of(a)].has_value()}};
    }
    return {{"kind", "grid"}, {"step", s.time_step}, {"terminated", s.terminated}, {"truncated", s.truncated},
            {"agents", agents}};
  }

  Json act(Agent agent, const std::string& text) override {
    if (!game_.acts(agent))
      throw Refused{409, fmt::format("the {} does not act: {}", name_of(agent), game_.over() ? "the episode is over" : "it is done")};
    if (pending_[index_of(agent)])
      throw Refused{409, fmt::format("the {} has already acted in step {}; waiting for the {}", name_of(agent),
                                     game_.state().time_step, name_of(agent == Agent::robot ? Agent::human : Agent::robot))};
    const std::vector<Action> actions = parse_actions(text, "action");
    if (actions.size() != 1) throw Refused{400, "expected one action letter (U, D, L, R or W)"};
    pending_[index_of(agent)] = actions.front();
    Json out;
    for (Agent a : kAgents)
      if (game_.acts(a) && !pending_[index_of(a)]) {
        out["waiting_for"] = name_of(a);
        return out;
      }
    const int step = game_.state().time_step;
    const StepOutcome& o = game_.step(pending_[0].value_or(Action::wait), pending_[1].value_or(Action::wait));
    pending_[0].reset();
    pending_[1].reset();
    Json records = Json::array();
    for (Agent a : {Agent::human, Agent::robot}) {
      const AgentRecord& r = o.agent[index_of(a)];
      if (!r.acted) continue;
      records.push_back({{"step", step},
                         {"agent", name_of(a)},
                         {"action", std::string(1, letter_of(r.action))},
                         {"from", run_.task.state_at(r.from)},
                         {"to", run_.task.state_at(r.to)},
                         {"events", event_names(r)},
                         {"reward", r.reward}});
    }
    out["records"] = records;
    return out;
  }

  Json next() override {
    if (!game_.acts(Agent::robot)) return {{"action", nullptr}, {"why", game_.over() ? "the episode is over" : "the robot is done"}};
    return decision_json(*run_.robot, game_.observation(Agent::robot), {},
                         [](int a) { return std::string(1, letter_of(static_cast<Action>(a))); });
  }

  bool over() const override { return game_.over(); }

 private:
  TrainedRun& run_;
  Game game_;
  std::optional<Action> pending_[kNumAgents];
};

// An assembly episode: an action applies when its agent decides; under simultaneous turns an
// instant at which both decide is played once both have reported.
class AssemblySession final : public Session {
 public:
  explicit AssemblySession(AssemblyRun& run) : run_(run), game_(run.task) {}

  Json state() const override {
    const AssemblyEpisode& ep = game_.state();
    const AssemblyTask& t = run_.task;
    Json ops = Json::array();
    for (OpIndex x = 0; x < t.size(); ++x) ops.push_back({{"id", t.op(x).id}, {"status", name_of(game_.status(x))}});
    Json agents = Json::object();
    for (Agent a : kAgents) {
      const AgentWork& w = ep.agent[index_of(a)];
      agents[std::string(name_of(a))] = {{"work", name_of(w.work)},
                                         {"operation", w.op >= 0 ? Json(t.op(w.op).id) : Json(nullptr)},
                                         {"remaining", w.remaining},
                                         {"decides", game_.decides(a)},
                                         {"reported", pending_[index_of(a)].has_value()}};
    }
    return {{"kind", "assembly"}, {"t", ep.t}, {"terminated", ep.terminated}, {"truncated", ep.truncated},
            {"mistakes_left", ep.mistakes_left}, {"delay_left", ep.delay_left}, {"operations", ops}, {"agents", agents}};
  }

  Json act(Agent agent, const std::string& text) override {
    const std::vector<ScriptedAction> parsed = parse_assembly_actions(text, run_.task, "action");
    if (parsed.size() != 1) throw Refused{400, "expected one action: start:ID, rework:ID, hold:ID or wait"};
    const AssemblyAction action = parsed.front().action;
    if (pending_[index_of(agent)])
      throw Refused{409, fmt::format("the {} has already acted at t = {}", name_of(agent), game_.state().t)};
    if (const std::string why = game_.explain(agent, action); !why.empty()) throw Refused{409, why};
    pending_[index_of(agent)] = action;
    Json out;
    for (Agent a : kAgents)
      if (game_.decides(a) && !pending_[index_of(a)]) {
        out["waiting_for"] = name_of(a);
        return out;
      }
    const AssemblyStepOutcome& o = game_.step(pending_[0].value_or(AssemblyAction{}), pending_[1].value_or(AssemblyAction{}));
    pending_[0].reset();
    pending_[1].reset();
    Json records = Json::array();
    for (int i = 0; i < o.count; ++i) {
      const AssemblyRecord& r = o.records[i];
      records.push_back({{"t", r.t},
                         {"agent", name_of(r.agent)},
                         {"event", name_of(r.event)},
                         {"action", token_of(r.action, run_.task)},
                         {"conflict", r.conflict},
                         {"reward", r.reward}});
    }
    out["records"] = records;
    out["elapsed"] = o.elapsed;
    return out;
  }

  Json next() override {
    if (game_.over()) return {{"action", nullptr}, {"why", "the episode is over"}};
    if (!game_.decides(Agent::robot)) return {{"action", nullptr}, {"why", "the robot does not decide now (busy, or the human's turn)"}};
    const AssemblyTask& t = run_.task;
    const int n = t.size();
    return decision_json(*run_.robot, game_.observation(Agent::robot), game_.mask(Agent::robot),
                         [&t, n](int a) { return token_of(action_at(a, n), t); });
  }

  bool over() const override { return game_.over(); }

 private:
  AssemblyRun& run_;
  AssemblyGame game_;
  std::optional<AssemblyAction> pending_[kNumAgents];
};

std::vector<std::string_view> split_path(std::string_view path) {
  std::vector<std::string_view> parts;
  size_t i = 0;
  while (i < path.size()) {
    while (i < path.size() && path[i] == '/') ++i;
    const size_t j = path.find('/', i);
    const size_t end = j == std::string_view::npos ? path.size() : j;
    if (end > i) parts.push_back(path.substr(i, end - i));
    i = end;
  }
  return parts;
}

// The append-only record of accepted changes: one JSON object per line, flushed to the disk
// (fdatasync) before the service answers.
class Journal {
 public:
  explicit Journal(const fs::path& file) : path_(file) {}
  ~Journal() {
    if (f_) std::fclose(f_);
  }
  void open() {
    f_ = std::fopen(path_.c_str(), "ab");
    if (!f_) throw std::runtime_error("cannot append to " + path_.string());
  }
  void append(const Json& j) {
    const std::string line = j.dump() + "\n";
    if (std::fwrite(line.data(), 1, line.size(), f_) != line.size() || std::fflush(f_) != 0 || fdatasync(fileno(f_)) != 0)
      throw std::runtime_error("cannot write the journal " + path_.string());
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  FILE* f_ = nullptr;
};

}  // namespace

struct DecisionService::Impl {
  std::unique_ptr<Journal> journal;

  void record(const Json& j) {
    if (journal) journal->append(j);
  }

  // Opens a session of `policy` under `id` (a new one when empty); the policy must exist.
  std::string open_session(const std::string& policy, std::string id) {
    auto it = policies.find(policy);
    if (it == policies.end()) throw Refused{404, fmt::format("no policy '{}'", policy)};
    std::unique_ptr<Session> s;
    if (it->second.grid) s = std::make_unique<GridSession>(*it->second.grid);
    else s = std::make_unique<AssemblySession>(*it->second.assembly);
    if (id.empty())
      do id = fmt::format("{:016x}", ids.next());
      while (sessions.count(id));
    sessions[id] = {policy, std::move(s)};
    return id;
  }

  // Replays the journal; returns the damage found (empty if none) after cutting it off.
  std::string replay(const fs::path& file, size_t& restored) {
    std::string text;
    if (fs::exists(file)) text = read_text_file(file.string(), "journal");
    size_t good = 0, line_no = 0;
    std::string damage;
    while (good < text.size()) {
      ++line_no;
      const size_t end = text.find('\n', good);
      const std::string_view line(text.data() + good, (end == std::string::npos ? text.size() : end) - good);
      try {
        if (end == std::string::npos) throw std::runtime_error("it does not end (a write cut short)");
        const Json j = Json::parse(line);
        const std::string op = j.at("op").get<std::string>(), id = j.at("session").get<std::string>();
        if (op == "create") {
          open_session(j.at("policy").get<std::string>(), id);
        } else if (op == "action") {
          const std::optional<Agent> agent = agent_named(j.at("agent"));
          if (!agent) throw std::runtime_error("no such agent");
          session(id).act(*agent, j.at("action").get<std::string>());
        } else if (op == "delete") {
          session(id);
          sessions.erase(id);
        } else {
          throw std::runtime_error("unknown op '" + op + "'");
        }
      } catch (const Refused& r) {
        damage = fmt::format("line {}: {}", line_no, r.message);
      } catch (const std::exception& e) {
        damage = fmt::format("line {}: {}", line_no, e.what());
      }
      if (!damage.empty()) break;
      good = end + 1;
    }
    if (!damage.empty()) fs::resize_file(file, good);  // appends continue after the last good line
    restored = sessions.size();
    return damage;
  }

  std::map<std::string, Policy> policies;
  std::map<std::string, std::pair<std::string, std::unique_ptr<Session>>> sessions;  // id -> (policy, session)
  SplitMix64 ids{static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count())};

  Json policy_json(const Policy& p) const {
    const bool human = p.grid ? p.grid->human != nullptr : p.assembly->human != nullptr;
    return {{"name", p.name}, {"kind", name_of(p.kind)}, {"task", p.task_name},
            {"agents", human ? Json::array({"robot", "human"}) : Json::array({"robot"})}};
  }

  Json session_json(const std::string& id) const {
    const auto& [policy, s] = sessions.at(id);
    return {{"session", id}, {"policy", policy}, {"state", s->state()}};
  }

  Json parse_body(std::string_view body) const {
    Json j = Json::parse(body, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) throw Refused{400, "the body is not valid JSON"};
    if (!j.is_object()) throw Refused{400, "the body must be a JSON object"};
    return j;
  }

  Session& session(std::string_view id) {
    auto it = sessions.find(std::string(id));
    if (it == sessions.end()) throw Refused{404, fmt::format("no session '{}'", id)};
    return *it->second.second;
  }

  ServiceReply route(std::string_view method, std::string_view path, std::string_view body) {
    const auto parts = split_path(path);
    const auto is = [&](std::initializer_list<std::string_view> want) {
      if (parts.size() != want.size()) return false;
      size_t i = 0;
      for (std::string_view w : want) {
        if (w != "*" && parts[i] != w) return false;
        ++i;
      }
      return true;
    };
    if (is({"healthz"})) {
      if (method != "GET") throw Refused{405, "use GET"};
      return reply(200, {{"status", "ok"}, {"policies", policies.size()}, {"sessions", sessions.size()}});
    }
    if (is({"v1", "policies"})) {
      if (method != "GET") throw Refused{405, "use GET"};
      Json list = Json::array();
      for (const auto& [name, p] : policies) list.push_back(policy_json(p));
      return reply(200, {{"policies", list}});
    }
    if (is({"v1", "sessions"})) {
      if (method != "POST") throw Refused{405, "use POST"};
      const Json j = parse_body(body);
      if (!j.contains("policy") || !j["policy"].is_string()) throw Refused{400, "expected {\"policy\": NAME}"};
      const std::string name = j["policy"].get<std::string>();
      const std::string id = open_session(name, "");
      record({{"op", "create"}, {"session", id}, {"policy", name}});
      Json out = session_json(id);
      out["next"] = sessions[id].second->next();
      return reply(201, out);
    }
    if (is({"v1", "sessions", "*"})) {
      Session& s = session(parts[2]);
      if (method == "GET") return reply(200, session_json(std::string(parts[2])));
      if (method == "DELETE") {
        (void)s;
        sessions.erase(std::string(parts[2]));
        record({{"op", "delete"}, {"session", parts[2]}});
        return reply(200, {{"deleted", parts[2]}});
      }
      throw Refused{405, "use GET or DELETE"};
    }
    if (is({"v1", "sessions", "*", "actions"})) {
      Session& s = session(parts[2]);
      if (method != "POST") throw Refused{405, "use POST"};
      const Json j = parse_body(body);
      const std::optional<Agent> agent = j.contains("agent") ? agent_named(j["agent"]) : std::nullopt;
      if (!agent) throw Refused{400, "expected \"agent\": \"robot\" or \"human\""};
      if (!j.contains("action") || !j["action"].is_string()) throw Refused{400, "expected \"action\": a string"};
      Json out;
      const std::string action = j["action"].get<std::string>();
      try {
        out = s.act(*agent, action);
      } catch (const InputError& e) {
        throw Refused{400, e.problem() + (e.expected().empty() ? "" : " (" + e.expected() + ")")};
      }
      record({{"op", "action"}, {"session", parts[2]}, {"agent", name_of(*agent)}, {"action", action}});
      out["state"] = s.state();
      out["next"] = s.next();
      return reply(200, out);
    }
    if (is({"v1", "sessions", "*", "next"})) {
      Session& s = session(parts[2]);
      if (method != "GET") throw Refused{405, "use GET"};
      return reply(200, s.next());
    }
    throw Refused{404, fmt::format("no route {} {}", method, path)};
  }
};

DecisionService::DecisionService(const std::vector<fs::path>& runs, const fs::path& journal_dir)
    : impl_(std::make_unique<Impl>()) {
  for (const auto& dir : runs) {
    run_files::require_run(dir);
    Policy p;
    p.name = (dir.filename().empty() ? dir.parent_path().filename() : dir.filename()).string();
    if (impl_->policies.count(p.name))
      throw InputError({dir.string(), 0, 0}, "two runs are named '" + p.name + "'", "expected runs in folders of different names");
    const fs::path task = dir / run_files::kTask;
    p.kind = declared_kind(read_text_file(task.string(), "task"), task.string());
    if (p.kind == TaskKind::grid) {
      p.grid = std::make_unique<TrainedRun>(load_run(dir));
      p.task_name = p.grid->task.name;
    } else {
      p.assembly = std::make_unique<AssemblyRun>(load_assembly_run(dir));
      p.task_name = p.assembly->task.name;
    }
    impl_->policies.emplace(p.name, std::move(p));
  }
  if (!journal_dir.empty()) {
    fs::create_directories(journal_dir);
    const fs::path file = journal_dir / "journal.jsonl";
    journal_damage_ = impl_->replay(file, restored_);
    impl_->journal = std::make_unique<Journal>(file);
    impl_->journal->open();
  }
}

DecisionService::~DecisionService() = default;

size_t DecisionService::sessions() const {
  std::lock_guard lock(mutex_);
  return impl_->sessions.size();
}

ServiceReply DecisionService::handle(std::string_view method, std::string_view path, std::string_view body) {
  std::lock_guard lock(mutex_);
  try {
    return impl_->route(method, path, body);
  } catch (const Refused& r) {
    return reply(r.status, {{"error", r.message}});
  } catch (const std::exception& e) {
    // A bug, not bad input: said as such, and the server goes on.
    return reply(500, {{"error", std::string("internal error: ") + e.what()}});
  }
}

}  // namespace rarl

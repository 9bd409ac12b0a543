#include "serve/decision_service.hpp"

#include <chrono>
#include <map>
#include <mutex>
#include <optional>

#include <fmt/format.h>

#include "serve/journal.hpp"
#include "serve/served_policy.hpp"
#include "serve/service_metrics.hpp"
#include "util/input_error.hpp"
#include "util/random.hpp"
#include "util/text_file.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

// Text that is not UTF-8 (a path, an id) is replaced in the reply rather than failing it.
ServiceReply reply(int status, const Json& j) { return {status, j.dump(-1, ' ', false, Json::error_handler_t::replace)}; }

// The agent a request names: "robot" or "human"; empty for anything else.
std::optional<Agent> agent_in(const Json& v) {
  return v.is_string() ? agent_named(v.get_ref<const std::string&>()) : std::nullopt;
}

Json parse_body(std::string_view body) {
  Json j = Json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw Refused{400, "the body is not valid JSON"};
  if (!j.is_object()) throw Refused{400, "the body must be a JSON object"};
  return j;
}

std::string policy_named_in(const Json& body) {
  if (!body.contains("policy") || !body["policy"].is_string()) throw Refused{400, "expected \"policy\": NAME"};
  return body["policy"].get<std::string>();
}

// What a path asks for. `label` names the route's pattern for the metrics.
enum class Route { health, metrics, policies, sessions, session, actions, next, decide, none };
struct Matched {
  Route route = Route::none;
  std::string_view label = "unknown";
  std::string id;  // the session's, for routes under /v1/sessions/ID
  const char* methods = "";  // the methods the route takes, for 405
};

Matched match(std::string_view path) {
  std::vector<std::string_view> parts;
  for (size_t i = 0; i < path.size();) {
    while (i < path.size() && path[i] == '/') ++i;
    const size_t end = std::min(path.find('/', i), path.size());
    if (end > i) parts.push_back(path.substr(i, end - i));
    i = end;
  }
  const auto is = [&](std::initializer_list<std::string_view> want) {
    if (parts.size() != want.size()) return false;
    size_t i = 0;
    for (std::string_view w : want) {
      if (w != "*" && parts[i] != w) return false;
      ++i;
    }
    return true;
  };
  if (is({"healthz"})) return {Route::health, "/healthz", {}, "GET"};
  if (is({"metrics"})) return {Route::metrics, "/metrics", {}, "GET"};
  if (is({"v1", "policies"})) return {Route::policies, "/v1/policies", {}, "GET"};
  if (is({"v1", "sessions"})) return {Route::sessions, "/v1/sessions", {}, "POST"};
  if (is({"v1", "decide"})) return {Route::decide, "/v1/decide", {}, "POST"};
  if (is({"v1", "sessions", "*"})) return {Route::session, "/v1/sessions/{id}", std::string(parts[2]), "GET or DELETE"};
  if (is({"v1", "sessions", "*", "actions"})) return {Route::actions, "/v1/sessions/{id}/actions", std::string(parts[2]), "POST"};
  if (is({"v1", "sessions", "*", "next"})) return {Route::next, "/v1/sessions/{id}/next", std::string(parts[2]), "GET"};
  return {};
}

bool takes(const Matched& m, std::string_view method) {
  if (m.route == Route::session) return method == "GET" || method == "DELETE";
  return method == m.methods;
}

}  // namespace

struct DecisionService::Impl {
  std::map<std::string, std::unique_ptr<ServedPolicy>> policies;
  std::map<std::string, std::pair<std::string, std::unique_ptr<Session>>> sessions;  // id -> (policy, session)
  SplitMix64 ids{static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count())};
  std::unique_ptr<Journal> journal;
  ServiceMetrics metrics;
  mutable std::mutex mutex;  // guards all of the above but the metrics (their own lock)

  void record(const Json& j) {
    if (journal) journal->append(j);
  }

  ServedPolicy& policy(const std::string& name) {
    auto it = policies.find(name);
    if (it == policies.end()) throw Refused{404, fmt::format("no policy '{}'", name)};
    return *it->second;
  }

  Session& session(const std::string& id) {
    auto it = sessions.find(id);
    if (it == sessions.end()) throw Refused{404, fmt::format("no session '{}'", id)};
    return *it->second.second;
  }

  // Opens a session of `policy` under `id` (a new one when empty).
  std::string open(const std::string& name, std::string id) {
    std::unique_ptr<Session> s = policy(name).open_session();
    if (id.empty())
      do id = fmt::format("{:016x}", ids.next());
      while (sessions.count(id));
    sessions[id] = {name, std::move(s)};
    return id;
  }

  Json session_json(const std::string& id) const {
    const auto& [name, s] = sessions.at(id);
    return {{"session", id}, {"policy", name}, {"state", s->state()}};
  }

  // The robot's next action, counted when it decides.
  const Json& next_of(Session& s) {
    const Json& n = s.next();
    if (!n.at("action").is_null()) metrics.add_decisions(1);
    return n;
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
          open(j.at("policy").get<std::string>(), id);
        } else if (op == "action") {
          const std::optional<Agent> agent = agent_in(j.at("agent"));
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

  ServiceReply handle(std::string_view method, std::string_view path, std::string_view body, std::string_view& label) {
    const Matched m = match(path);
    label = m.label;
    if (m.route == Route::none) throw Refused{404, fmt::format("no route {} {}", method, path)};
    if (!takes(m, method)) throw Refused{405, fmt::format("use {}", m.methods)};
    // The body is parsed before the lock: it is the heavy part of a large /v1/decide.
    const bool has_body = m.route == Route::sessions || m.route == Route::actions || m.route == Route::decide;
    const Json j = has_body ? parse_body(body) : Json();
    std::lock_guard lock(mutex);
    switch (m.route) {
      case Route::health:
        return reply(200, {{"status", "ok"}, {"policies", policies.size()}, {"sessions", sessions.size()}});
      case Route::metrics:
        return {200, metrics.text(sessions.size(), policies.size()), "text/plain; version=0.0.4"};
      case Route::policies: {
        Json list = Json::array();
        for (const auto& [name, p] : policies) list.push_back(p->describe());
        return reply(200, {{"policies", list}});
      }
      case Route::sessions: {
        const std::string name = policy_named_in(j);
        const std::string id = open(name, "");
        record({{"op", "create"}, {"session", id}, {"policy", name}});
        Json out = session_json(id);
        out["next"] = next_of(*sessions[id].second);
        return reply(201, out);
      }
      case Route::session: {
        session(m.id);
        if (method == "GET") return reply(200, session_json(m.id));
        sessions.erase(m.id);
        record({{"op", "delete"}, {"session", m.id}});
        return reply(200, {{"deleted", m.id}});
      }
      case Route::actions: {
        Session& s = session(m.id);
        const std::optional<Agent> agent = j.contains("agent") ? agent_in(j["agent"]) : std::nullopt;
        if (!agent) throw Refused{400, "expected \"agent\": \"robot\" or \"human\""};
        if (!j.contains("action") || !j["action"].is_string()) throw Refused{400, "expected \"action\": a string"};
        const std::string action = j["action"].get<std::string>();
        Json out;
        try {
          out = s.act(*agent, action);
        } catch (const InputError& e) {
          throw Refused{400, e.problem() + (e.expected().empty() ? "" : " (" + e.expected() + ")")};
        }
        record({{"op", "action"}, {"session", m.id}, {"agent", name_of(*agent)}, {"action", action}});
        out["state"] = s.state();
        out["next"] = next_of(s);
        return reply(200, out);
      }
      case Route::next:
        return reply(200, next_of(session(m.id)));
      case Route::decide: {
        const std::string name = policy_named_in(j);
        ServedPolicy& p = policy(name);
        if (!j.contains("states")) throw Refused{400, "expected \"states\": [STATE, ...]"};
        Json decisions = p.decide(j["states"]);
        size_t decided = 0;
        for (const Json& d : decisions) decided += !d["action"].is_null();
        metrics.add_decisions(decided);
        return reply(200, {{"policy", name}, {"decisions", std::move(decisions)}});
      }
      case Route::none: break;
    }
    throw Refused{404, "no route"};
  }
};

DecisionService::DecisionService(const std::vector<fs::path>& runs, const ServiceOptions& options)
    : impl_(std::make_unique<Impl>()) {
  for (const auto& dir : runs) {
    auto p = std::make_unique<ServedPolicy>(dir, options.runs);
    if (impl_->policies.count(p->name()))
      throw InputError({dir.string(), 0, 0}, "two runs are named '" + p->name() + "'", "expected runs in folders of different names");
    impl_->policies.emplace(p->name(), std::move(p));
  }
  if (!options.journal_dir.empty()) {
    fs::create_directories(options.journal_dir);
    const fs::path file = options.journal_dir / "journal.jsonl";
    journal_damage_ = impl_->replay(file, restored_);
    impl_->journal = std::make_unique<Journal>(file);
  }
}

DecisionService::~DecisionService() = default;

size_t DecisionService::sessions() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->sessions.size();
}

std::string DecisionService::policies_json() const {
  std::lock_guard lock(impl_->mutex);
  Json list = Json::array();
  for (const auto& [name, p] : impl_->policies) list.push_back(p->describe());
  return list.dump();
}

void DecisionService::count_refused(int status, double seconds) { impl_->metrics.observe("unrouted", status, seconds); }

ServiceReply DecisionService::handle(std::string_view method, std::string_view path, std::string_view body) {
  const auto begin = std::chrono::steady_clock::now();
  std::string_view label = "unknown";
  ServiceReply r;
  try {
    r = impl_->handle(method, path, body, label);
  } catch (const Refused& e) {
    r = reply(e.status, {{"error", e.message}});
  } catch (const std::exception& e) {
    // A bug, not bad input: said as such, and the server goes on.
    r = reply(500, {{"error", std::string("internal error: ") + e.what()}});
  }
  impl_->metrics.observe(label, r.status, std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count());
  return r;
}

}  // namespace rarl

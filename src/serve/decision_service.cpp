#include "serve/decision_service.hpp"

#include <sys/random.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>

#include <fmt/format.h>

#include "serve/journal.hpp"
#include "serve/served_policy.hpp"
#include "serve/service_metrics.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

// Text that is not UTF-8 (a path, an id) is replaced in the reply rather than failing it.
ServiceReply reply(int status, const Json& j) {
  return {status, j.dump(-1, ' ', false, Json::error_handler_t::replace), "application/json", {}};
}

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
  std::string_view allow = "";  // the methods the route takes, as a 405's Allow header lists them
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
  if (is({"v1", "sessions", "*"})) return {Route::session, "/v1/sessions/{id}", std::string(parts[2]), "GET, DELETE"};
  if (is({"v1", "sessions", "*", "actions"})) return {Route::actions, "/v1/sessions/{id}/actions", std::string(parts[2]), "POST"};
  if (is({"v1", "sessions", "*", "next"})) return {Route::next, "/v1/sessions/{id}/next", std::string(parts[2]), "GET"};
  return {};
}

// A session's id: 128 bits from the kernel's cryptographic generator, so that no client can
// guess another's.
std::string new_session_id() {
  unsigned char bytes[16];
  for (size_t got = 0; got < sizeof bytes;) {
    const ssize_t n = getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0 && errno != EINTR) throw std::runtime_error(std::string("getrandom: ") + std::strerror(errno));
    if (n > 0) got += static_cast<size_t>(n);
  }
  std::string id;
  for (unsigned char b : bytes) id += fmt::format("{:02x}", b);
  return id;
}

using Clock = std::chrono::steady_clock;

int64_t now_ns() { return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(); }

bool takes(const Matched& m, std::string_view method) {
  for (size_t i = 0; i < m.allow.size();) {
    const size_t end = std::min(m.allow.find(", ", i), m.allow.size());
    if (m.allow.substr(i, end - i) == method) return true;
    i = end + 2;
  }
  return false;
}

}  // namespace

// One live session. Its lock orders its requests; `closed` tells one that waited for the lock
// while the session was deleted or expired that it is gone.
struct Entry {
  std::mutex mutex;
  std::string id, owner;
  ServedPolicy* policy = nullptr;
  std::unique_ptr<Session> session;
  uint64_t changes = 0;  // actions applied
  bool closed = false;
  std::atomic<int64_t> last_used{0};  // steady clock, ns
};

// A session found and locked.
struct Held {
  std::shared_ptr<Entry> entry;
  std::unique_lock<std::mutex> lock;
  Entry* operator->() const { return entry.get(); }
};

struct DecisionService::Impl {
  explicit Impl(const ServiceOptions& o) : options(o) {}

  ServiceOptions options;
  std::map<std::string, std::unique_ptr<ServedPolicy>> policies;  // fixed once started
  mutable std::mutex table_mutex;                                  // over `sessions` alone
  std::unordered_map<std::string, std::shared_ptr<Entry>> sessions;
  std::atomic<size_t> session_count{0};  // sessions held or being opened: the cap counts both
  std::atomic<uint64_t> expired{0};
  std::unique_ptr<Journal> journal;
  ServiceMetrics metrics;
  std::mutex more_mutex;
  std::function<void(std::vector<Reading>&)> more_readings;
  std::mutex reaper_mutex;
  std::condition_variable reaper_wake;
  bool stopping = false;
  std::thread reaper;

  void record(const Json& j) {
    if (!journal) return;
    try {
      journal->append(j);
    } catch (const JournalError& e) {
      throw Refused{503, std::string(e.what()) + "; nothing was changed: try again once the disk takes writes"};
    }
  }

  ServedPolicy& policy(const std::string& name) {
    auto it = policies.find(name);
    if (it == policies.end()) throw Refused{404, fmt::format("no policy '{}'", name)};
    return *it->second;
  }

  // The session `id` opened by `caller`, locked; to any other caller there is none. Without
  // `wait`, one that another request holds comes back empty.
  Held session(const std::string& id, std::string_view caller, bool wait = true) {
    std::shared_ptr<Entry> e;
    {
      std::lock_guard lock(table_mutex);
      if (auto it = sessions.find(id); it != sessions.end()) e = it->second;
    }
    if (!e || e->owner != caller) throw Refused{404, fmt::format("no session '{}'", id)};
    std::unique_lock lock(e->mutex, std::defer_lock);
    if (wait) lock.lock();
    else if (!lock.try_lock()) return {};
    if (e->closed) throw Refused{404, fmt::format("no session '{}'", id)};
    e->last_used = now_ns();
    return {std::move(e), std::move(lock)};
  }

  void insert(const std::shared_ptr<Entry>& e) {
    std::lock_guard lock(table_mutex);
    // 128 random bits do not repeat; if the generator ever failed, better refuse than replace.
    if (!sessions.emplace(e->id, e).second) throw std::runtime_error("a session id came twice: " + e->id);
  }

  void remove(Entry& e) {
    e.closed = true;
    std::lock_guard lock(table_mutex);
    sessions.erase(e.id);
    --session_count;
  }

  static Json session_json(const Entry& e) {
    return {{"session", e.id}, {"policy", e.policy->name()}, {"changes", e.changes}, {"state", e.session->state()}};
  }

  // The robot's next action, counted when it decides.
  Json next_of(Entry& e) {
    Json n = e.policy->next(*e.session);
    if (!n.at("action").is_null()) metrics.add_decisions(1);
    return n;
  }

  std::shared_ptr<Entry> make_entry(ServedPolicy& p, std::string id, std::string owner) {
    auto e = std::make_shared<Entry>();
    e->id = std::move(id);
    e->owner = std::move(owner);
    e->policy = &p;
    e->session = p.open_session();
    e->last_used = now_ns();
    return e;
  }

  Json create(const std::string& name, std::string_view caller) {
    ServedPolicy& p = policy(name);
    if (session_count.fetch_add(1) >= options.max_sessions) {
      --session_count;
      throw Refused{429, fmt::format("the service holds its limit of {} sessions: close one (DELETE /v1/sessions/ID) or "
                                     "wait for idle ones to expire",
                                     options.max_sessions)};
    }
    std::shared_ptr<Entry> e;
    try {
      e = make_entry(p, new_session_id(), std::string(caller));
      Json r = {{"op", "create"}, {"session", e->id}, {"policy", name}, {"product", p.product()}};
      if (!caller.empty()) r["owner"] = caller;
      record(r);
    } catch (...) {
      --session_count;
      throw;
    }
    std::unique_lock lock(e->mutex);
    insert(e);
    Json out = session_json(*e);
    out["next"] = next_of(*e);
    return out;
  }

  Json act(const std::string& id, std::string_view caller, const Json& j) {
    Held s = session(id, caller);
    const std::optional<Agent> agent = j.contains("agent") ? agent_in(j["agent"]) : std::nullopt;
    if (!agent) throw Refused{400, "expected \"agent\": \"robot\" or \"human\""};
    if (!j.contains("action") || !j["action"].is_string()) throw Refused{400, "expected \"action\": a string"};
    const std::string& action = j["action"].get_ref<const std::string&>();
    if (action.empty() || action.find_first_of(" \t\r\n") != std::string::npos)
      throw Refused{400, "expected \"action\": one action, without spaces"};
    try {
      s->session->check(*agent, action);
    } catch (const InputError& e) {
      throw Refused{400, e.problem() + (e.expected().empty() ? "" : " (" + e.expected() + ")")};
    }
    record({{"op", "action"}, {"session", id}, {"agent", name_of(*agent)}, {"action", action}});
    Json out = s->session->act(*agent, action);
    ++s->changes;
    out["state"] = s->session->state();
    out["changes"] = s->changes;
    out["next"] = next_of(*s.entry);
    return out;
  }

  // A record of the journal, applied at start-up (one thread, before any request).
  void apply(const Json& r) {
    const std::string& op = r.at("op").get_ref<const std::string&>();
    const std::string& id = r.at("session").get_ref<const std::string&>();
    if (op == "create") {
      const std::string name = r.at("policy").get<std::string>();
      if (!policies.count(name))
        throw Refused{404, fmt::format("session '{}' is of the run '{}', which is not served", id, name)};
      ServedPolicy& p = *policies.at(name);
      // Its moves are of the product it was opened on (older journals: the run's own task).
      if (r.contains("product") ? r["product"] != p.product() : !p.on_own_task())
        throw Refused{409, fmt::format("session '{}' was opened on the product {} of the run '{}', which is served on {} now: "
                                       "serve the run on that product again (--task)",
                                       id, r.value("product", std::string("of its own task")), name, p.product())};
      insert(make_entry(p, id, r.value("owner", std::string())));
      ++session_count;
      return;
    }
    auto it = sessions.find(id);
    if (it == sessions.end()) throw std::runtime_error("no session '" + id + "' is open at this record");
    const std::shared_ptr<Entry> held = it->second;  // alive through remove()
    Entry& e = *held;
    if (op == "action") {
      const std::optional<Agent> agent = agent_in(r.at("agent"));
      if (!agent) throw std::runtime_error("no such agent");
      e.session->act(*agent, r.at("action").get<std::string>());
      ++e.changes;
    } else {
      remove(e);
    }
  }

  size_t expire_idle() {
    const double idle = options.session_idle_seconds;
    if (idle <= 0) return 0;
    const int64_t before = now_ns() - static_cast<int64_t>(idle * 1e9);
    std::vector<std::shared_ptr<Entry>> stale;
    {
      std::lock_guard lock(table_mutex);
      for (const auto& [id, e] : sessions)
        if (e->last_used.load() < before) stale.push_back(e);
    }
    size_t closed = 0;
    for (const auto& e : stale) {
      std::unique_lock lock(e->mutex, std::try_to_lock);  // one in use is not idle
      if (!lock || e->closed || e->last_used.load() >= before) continue;
      try {
        record({{"op", "expire"}, {"session", e->id}});
      } catch (const Refused&) {
        continue;  // the disk refused: the session stays, and is tried again next time
      }
      remove(*e);
      ++closed;
    }
    expired += closed;
    return closed;
  }

  void reap() {
    // Often enough that a session outlives its limit by a quarter of it at most.
    const auto period = std::chrono::duration<double>(std::clamp(options.session_idle_seconds / 4, 0.01, 5.0));
    std::unique_lock lock(reaper_mutex);
    while (!reaper_wake.wait_for(lock, period, [&] { return stopping; })) {
      lock.unlock();
      expire_idle();
      lock.lock();
    }
  }

  std::vector<Reading> readings() {
    std::vector<Reading> r = {
        {"rarl_sessions", "gauge", "Live sessions.", static_cast<double>(session_count.load())},
        {"rarl_sessions_limit", "gauge", "Sessions the service holds at most (--max-sessions).",
         static_cast<double>(options.max_sessions)},
        {"rarl_session_idle_limit_seconds", "gauge", "A session untouched this long is closed (--session-idle); 0: never.",
         options.session_idle_seconds},
        {"rarl_sessions_expired_total", "counter", "Sessions closed for idleness.", static_cast<double>(expired.load())},
        {"rarl_policies", "gauge", "Loaded policies.", static_cast<double>(policies.size())},
    };
    if (journal) {
      const JournalStats s = journal->stats();
      r.push_back({"rarl_journal_records_total", "counter", "Changes kept by the journal since start-up.", static_cast<double>(s.appended)});
      r.push_back({"rarl_journal_refused_total", "counter", "Changes the disk refused (answered 503, not applied).",
                   static_cast<double>(s.failed)});
      r.push_back({"rarl_journal_snapshots_total", "counter", "Snapshots written since start-up.", static_cast<double>(s.snapshots)});
      r.push_back({"rarl_journal_file_bytes", "gauge", "Length of the journal's current file.", static_cast<double>(s.file_bytes)});
    }
    std::lock_guard lock(more_mutex);
    if (more_readings) more_readings(r);
    return r;
  }

  // The runs' descriptions (GET /v1/policies).
  Json policy_list() const {
    Json list = Json::array();
    for (const auto& [name, p] : policies) list.push_back(p->describe());
    return list;
  }

  ServiceReply health() const {
    return reply(200, {{"status", "ok"}, {"policies", policies.size()}, {"sessions", session_count.load()}});
  }

  std::optional<ServiceReply> at_once(std::string_view method, std::string_view path, std::string_view caller,
                                      std::string_view& label) {
    if (method != "GET") return std::nullopt;
    const Matched m = match(path);
    label = m.label;
    if (m.route == Route::health) return health();
    if (m.route != Route::session && m.route != Route::next) return std::nullopt;
    const Held s = session(m.id, caller, /*wait=*/false);
    if (!s.entry) return std::nullopt;
    if (m.route == Route::session) return reply(200, session_json(*s.entry));
    const Json* ready = s->session->ready_next();
    if (!ready) return std::nullopt;
    if (!ready->at("action").is_null()) metrics.add_decisions(1);
    return reply(200, *ready);
  }

  ServiceReply handle(std::string_view method, std::string_view path, std::string_view body, std::string_view caller,
                      std::string_view& label) {
    const Matched m = match(path);
    label = m.label;
    if (m.route == Route::none) throw Refused{404, fmt::format("no route {} {}", method, path)};
    if (!takes(m, method)) {
      ServiceReply r = reply(405, {{"error", fmt::format("{} {} is not served: use {}", method, m.label, m.allow)}});
      r.allow = m.allow;
      return r;
    }
    const bool has_body = m.route == Route::sessions || m.route == Route::actions || m.route == Route::decide;
    const Json j = has_body ? parse_body(body) : Json();
    switch (m.route) {
      case Route::health:
        return health();
      case Route::metrics:
        return {200, metrics.text(readings()), "text/plain; version=0.0.4", {}};
      case Route::policies:
        return reply(200, {{"policies", policy_list()}});
      case Route::sessions:
        return reply(201, create(policy_named_in(j), caller));
      case Route::session: {
        Held s = session(m.id, caller);
        if (method == "GET") return reply(200, session_json(*s.entry));
        record({{"op", "delete"}, {"session", m.id}});
        remove(*s.entry);
        return reply(200, {{"deleted", m.id}});
      }
      case Route::actions:
        return reply(200, act(m.id, caller, j));
      case Route::next: {
        Held s = session(m.id, caller);
        return reply(200, next_of(*s.entry));
      }
      case Route::decide: {
        const std::string name = policy_named_in(j);
        ServedPolicy& p = policy(name);
        if (!j.contains("states")) throw Refused{400, "expected \"states\": [STATE, ...]"};
        const Json& states = j["states"];
        if (states.is_array() && states.size() > options.max_decide_states)
          throw Refused{413, fmt::format("{} states: a decision batch holds at most {} (--max-decide); send several",
                                         states.size(), options.max_decide_states)};
        Json decisions = p.decide(states);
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
    : impl_(std::make_unique<Impl>(options)) {
  for (const auto& dir : runs) {
    auto p = std::make_unique<ServedPolicy>(dir, options.runs, options.product.get());
    if (impl_->policies.count(p->name()))
      throw InputError({dir.string(), 0, 0}, "two runs are named '" + p->name() + "'", "expected runs in folders of different names");
    impl_->policies.emplace(p->name(), std::move(p));
  }
  if (!options.journal_dir.empty()) {
    impl_->journal = std::make_unique<Journal>(options.journal_dir, options.journal, [this](const Json& r) { impl_->apply(r); });
    restored_ = impl_->sessions.size();
  }
  if (options.session_idle_seconds > 0) impl_->reaper = std::thread([this] { impl_->reap(); });
}

DecisionService::~DecisionService() {
  if (impl_->reaper.joinable()) {
    {
      std::lock_guard lock(impl_->reaper_mutex);
      impl_->stopping = true;
    }
    impl_->reaper_wake.notify_all();
    impl_->reaper.join();
  }
}

size_t DecisionService::sessions() const { return impl_->session_count.load(); }

size_t DecisionService::expire_idle() { return impl_->expire_idle(); }

JournalStats DecisionService::journal_stats() const { return impl_->journal ? impl_->journal->stats() : JournalStats{}; }

std::string DecisionService::policies_json() const { return impl_->policy_list().dump(); }

void DecisionService::count_refused(int status, double seconds) { impl_->metrics.observe("unrouted", status, seconds); }

void DecisionService::set_more_readings(std::function<void(std::vector<Reading>&)> more) {
  std::lock_guard lock(impl_->more_mutex);
  impl_->more_readings = std::move(more);
}

// Serves with `serve(label)`, turning refusals into their replies and counting what is answered.
template <class Serve>
std::optional<ServiceReply> answered(ServiceMetrics& metrics, const Serve& serve) {
  const auto begin = Clock::now();
  std::string_view label = "unknown";
  std::optional<ServiceReply> r;
  try {
    r = serve(label);
  } catch (const Refused& e) {
    r = reply(e.status, {{"error", e.message}});
  } catch (const std::exception& e) {
    // A bug, not bad input: said as such, and the server goes on.
    r = reply(500, {{"error", std::string("internal error: ") + e.what()}});
  }
  if (r) metrics.observe(label, r->status, std::chrono::duration<double>(Clock::now() - begin).count());
  return r;
}

ServiceReply DecisionService::handle(std::string_view method, std::string_view path, std::string_view body, std::string_view caller) {
  return *answered(impl_->metrics, [&](std::string_view& label) { return impl_->handle(method, path, body, caller, label); });
}

std::optional<ServiceReply> DecisionService::answer_at_once(std::string_view method, std::string_view path, std::string_view caller) {
  return answered(impl_->metrics, [&](std::string_view& label) { return impl_->at_once(method, path, caller, label); });
}

}  // namespace rarl

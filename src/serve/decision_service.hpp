#pragma once
// The decision service behind `rarl serve`: loaded runs (of any kind), live sessions (one
// episode of a workcell each), and the JSON API, as a function from a request (method, path,
// body, caller) to a reply (status, body). The HTTP server only carries requests to it, so every
// route and every error status is testable without a socket.
//   GET    /healthz
//   GET    /metrics                   Prometheus text
//   GET    /v1/policies
//   POST   /v1/sessions               {"policy": NAME}
//   GET    /v1/sessions/ID
//   DELETE /v1/sessions/ID
//   POST   /v1/sessions/ID/actions    {"agent": "human"|"robot", "action": "U" | "start:housing" | ...}
//   GET    /v1/sessions/ID/next
//   POST   /v1/decide                 {"policy": NAME, "states": [STATE, ...]}
// Threads: requests are served at once. Each session has its own lock (its actions apply in the
// order they arrive), each run its own (a learner is not safe to share), and the table of
// sessions a lock held only to look one up; /healthz takes none. A session belongs to the caller
// that opened it (the name of its token): to any other it does not exist.
// With a journal (serve/journal.hpp) every change — a session opened, an action applied, a
// session closed or expired — is on the disk before memory changes and before the reply; a
// write the disk refuses is 503 and changes nothing. A service started on the same journal has
// every session back, or refuses to start (InputError) naming the record it cannot apply.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/served_run.hpp"
#include "core/task_file.hpp"
#include "serve/journal.hpp"
#include "serve/service_metrics.hpp"

namespace rarl {

struct ServiceReply {
  int status = 200;
  std::string body;
  std::string content_type = "application/json";
  std::string allow;  // a 405's Allow header: the methods the route takes
};

struct ServiceOptions {
  std::filesystem::path journal_dir;  // empty: no journal
  JournalOptions journal{};
  ServeOptions runs{};                // for each run's kind (an assembly's certified bounds)
  // --task: every run is served on this product instead of its own (a graph policy's); each
  // session's journal records the product it was opened on, and is replayed on no other.
  std::shared_ptr<const TaskFile> product{};
  size_t max_sessions = 10'000;       // POST /v1/sessions is 429 beyond
  double session_idle_seconds = 24 * 3600.0;  // a session untouched this long is closed; 0: never
  size_t max_decide_states = 10'000;  // a larger /v1/decide is 413
};

class DecisionService {
 public:
  // Loads every run (InputError when one is not a finished run, or two share a name: a run is
  // named by its folder's last component), then replays the journal.
  explicit DecisionService(const std::vector<std::filesystem::path>& runs, const ServiceOptions& options = {});
  ~DecisionService();

  // `caller`: the name of the token the request carried (empty without tokens).
  ServiceReply handle(std::string_view method, std::string_view path, std::string_view body, std::string_view caller = {});
  // The reply to a GET that needs no lock another request holds and no forward pass — /healthz,
  // a free session's state, a free session's next action already worked out — or empty (then
  // handle() it). The HTTP server's reading thread answers these itself, a thread hop fewer.
  std::optional<ServiceReply> answer_at_once(std::string_view method, std::string_view path, std::string_view caller = {});
  // A request the HTTP layer answered itself (401 without the token, 413 over the size limit),
  // counted in the metrics.
  void count_refused(int status, double seconds);
  // What else /metrics reports, read at each scrape (the HTTP server's connections); empty: none.
  void set_more_readings(std::function<void(std::vector<Reading>&)> more);
  // Closes the sessions idle past the limit (the service does it every few seconds itself);
  // returns how many it closed.
  size_t expire_idle();

  size_t sessions() const;
  // Sessions restored from the journal, and what opening it found.
  size_t restored() const { return restored_; }
  JournalStats journal_stats() const;
  // The policies' descriptions (GET /v1/policies), for the command's start-up lines.
  std::string policies_json() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  size_t restored_ = 0;
};

}  // namespace rarl

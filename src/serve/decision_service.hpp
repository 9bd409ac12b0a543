#pragma once
// The decision service behind `rarl serve`: loaded runs (of any kind), live sessions (one
// episode of a workcell each), and the JSON API, as a function from a request (method, path,
// body) to a reply (status, body). The HTTP server only carries requests to it, so every route
// and every error status is testable without a socket.
//   GET    /healthz
//   GET    /metrics                   Prometheus text
//   GET    /v1/policies
//   POST   /v1/sessions               {"policy": NAME}
//   GET    /v1/sessions/ID
//   DELETE /v1/sessions/ID
//   POST   /v1/sessions/ID/actions    {"agent": "human"|"robot", "action": "U" | "start:housing" | ...}
//   GET    /v1/sessions/ID/next
//   POST   /v1/decide                 {"policy": NAME, "states": [STATE, ...]}
// Bodies are parsed outside the service's lock; the routes are then served one at a time (a
// mutex): a learner is not safe to share between threads, and one session's actions must apply
// in the order they arrive.
// With a journal (DIR/journal.jsonl) every accepted change — a session opened, an action
// applied, a session closed — is appended and flushed to disk before the reply; a service
// started on the same journal replays it and has every session back. A damaged or truncated
// tail (a line that does not parse, or does not end) is reported, cut off, and what precedes it
// kept.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/served_run.hpp"

namespace rarl {

struct ServiceReply {
  int status = 200;
  std::string body;
  std::string content_type = "application/json";
};

struct ServiceOptions {
  std::filesystem::path journal_dir;  // empty: no journal
  ServeOptions runs{};                // for each run's kind (an assembly's certified bounds)
};

class DecisionService {
 public:
  // Loads every run (InputError when one is not a finished run, or two share a name: a run is
  // named by its folder's last component).
  explicit DecisionService(const std::vector<std::filesystem::path>& runs, const ServiceOptions& options = {});
  ~DecisionService();

  ServiceReply handle(std::string_view method, std::string_view path, std::string_view body);
  // A request the HTTP layer answered itself (401 without the token, 413 over the size limit),
  // counted in the metrics.
  void count_refused(int status, double seconds);

  size_t sessions() const;
  // What replaying the journal found: sessions restored, and the damage cut off (empty if none).
  size_t restored() const { return restored_; }
  const std::string& journal_damage() const { return journal_damage_; }
  // The policies' descriptions (GET /v1/policies), for the command's start-up lines.
  std::string policies_json() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  size_t restored_ = 0;
  std::string journal_damage_;
};

}  // namespace rarl

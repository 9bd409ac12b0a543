#pragma once
// One trained run as the service serves it, of any kind: its description, and what its kind
// serves (core/served_run.hpp): decisions for batches of states, and sessions. Safe to call from
// several threads: a learner is not, so whatever reaches it is served one at a time, per run.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>

#include "core/json.hpp"
#include "core/kind.hpp"

namespace rarl {

class ServedPolicy {
 public:
  // Loads the run in `dir` (InputError when it is not a finished run, or cannot play `on`); its
  // kind prepares what it serves (an assembly searches the robot's worst case within
  // options.max_states). `on`: another product to serve it on (a graph policy's); null: its own.
  ServedPolicy(const std::filesystem::path& dir, const ServeOptions& options, const TaskFile* on = nullptr);
  ~ServedPolicy();

  const std::string& name() const { return name_; }
  // The product served, as the journal records it with each session: its name and a
  // fingerprint of its contents ("pump#5e1f...").
  const std::string& product() const { return product_; }
  bool on_own_task() const { return on_own_task_; }

  // {"name", "kind", "task", "agents"} and what the kind adds (an assembly: the certified
  // worst-case makespan).
  Json describe() const;
  // Refused (400) unless `states` is an array of the kind's states.
  Json decide(const Json& states);
  std::unique_ptr<Session> open_session();
  // The robot's next action in one of this run's sessions (Session::next).
  Json next(Session& session);

 private:
  std::mutex mutex_;  // over served_ and the learner it calls
  TrainedRun run_;
  std::string name_, product_;
  bool on_own_task_;
  std::unique_ptr<ServedRun> served_;
};

}  // namespace rarl

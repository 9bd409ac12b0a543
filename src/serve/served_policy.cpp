#include "serve/served_policy.hpp"

#include <fmt/format.h>

#include "rl/trained_run.hpp"
#include "util/fnv1a.hpp"

namespace rarl {

ServedPolicy::ServedPolicy(const std::filesystem::path& dir, const ServeOptions& options, const TaskFile* on)
    : run_(load_trained_run(dir, on)),
      name_(run_.folder.name()),
      product_(fmt::format("{}#{:016x}", run_.task().name(), fnv1a(run_.kind().to_yaml(run_.task())))),
      on_own_task_(on == nullptr),
      served_(run_.kind().serve(run_, options)) {}

ServedPolicy::~ServedPolicy() = default;

Json ServedPolicy::describe() const {
  Json j = {{"name", name_},
            {"kind", run_.kind().name()},
            {"task", run_.task().name()},
            {"product", product_},
            {"agents", run_.human ? Json::array({"robot", "human"}) : Json::array({"robot"})}};
  served_->describe(j);
  return j;
}

Json ServedPolicy::decide(const Json& states) {
  if (!states.is_array()) throw Refused{400, "states: expected an array of states"};
  std::lock_guard lock(mutex_);
  return served_->decide(states);
}

std::unique_ptr<Session> ServedPolicy::open_session() {
  std::lock_guard lock(mutex_);
  return served_->open_session();
}

Json ServedPolicy::next(Session& session) {
  if (const Json* ready = session.ready_next()) return *ready;  // no forward pass: no lock
  std::lock_guard lock(mutex_);
  return session.next();
}

}  // namespace rarl

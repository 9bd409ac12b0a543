#pragma once
// A session: one live episode of a workcell, fed the actions its agents report.
//   grid      a time step is played once every acting agent has reported its letter
//   assembly  an action applies when its agent decides; under simultaneous turns an instant
//             at which both decide is played once both have reported
// A refused action (out of turn, against the rules) is Refused (409) and changes nothing.
#include <memory>
#include <optional>
#include <string>

#include "game/action.hpp"
#include "serve/served_policy.hpp"
#include "serve/service_json.hpp"

namespace rarl {

class Session {
 public:
  virtual ~Session() = default;
  virtual Json state() const = 0;  // state_json.hpp's format
  // The action of `agent` given as text: the step's records when it was played, else
  // {"waiting_for": AGENT}.
  Json act(Agent agent, const std::string& action) {
    Json out = play(agent, action);
    next_.reset();  // accepted: the state may have changed
    return out;
  }
  // The robot's greedy action, the probabilities of its legal actions, the critic's value and
  // (assemblies) the certified bound; {"action": null, "why"} when it does not decide. Worked out
  // once per state: it is a function of the state, and a controller may ask again and again.
  const Json& next() {
    if (!next_) next_ = decide_next();
    return *next_;
  }

 protected:
  virtual Json play(Agent agent, const std::string& action) = 0;
  virtual Json decide_next() = 0;

 private:
  std::optional<Json> next_;
};

// A new episode of the policy's task; the session keeps a reference to the policy.
std::unique_ptr<Session> open_session(ServedPolicy& policy);

}  // namespace rarl

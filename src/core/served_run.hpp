#pragma once
// A trained run as the decision service serves it, the part each kind supplies: its actions'
// names, the robot's decisions for a batch of states in the kind's state format (POST
// /v1/decide, one forward pass), and sessions: live episodes of a workcell, fed the actions its
// agents report. A refused action or state is Refused (400, 409) and changes nothing.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/agents.hpp"
#include "core/json.hpp"
#include "core/policy.hpp"

namespace rarl {

class Session {
 public:
  virtual ~Session() = default;
  virtual Json state() const = 0;  // the kind's state format
  // Refused (400, 409) unless act(agent, action) would accept the action; changes nothing. The
  // service asks first, journals the action, and only then plays it.
  virtual void check(Agent agent, const std::string& action) const = 0;
  // The action of `agent` given as text: the step's records when it was played, else
  // {"waiting_for": AGENT}. Refused as check() is.
  Json act(Agent agent, const std::string& action) {
    Json out = play(agent, action);
    next_.reset();  // accepted: the state may have changed
    return out;
  }
  // The robot's greedy action, the probabilities of its legal actions, the critic's value and
  // what else the kind knows (an assembly's certified bound); {"action": null, "why"} when it does
  // not decide. Worked out once per state: it is a function of the state, and a controller may
  // ask again and again.
  const Json& next() {
    if (!next_) next_ = decide_next();
    return *next_;
  }
  // next() if it is worked out already, else null.
  const Json* ready_next() const { return next_ ? &*next_ : nullptr; }

 protected:
  virtual Json play(Agent agent, const std::string& action) = 0;
  virtual Json decide_next() = 0;

 private:
  std::optional<Json> next_;
};

// The actions the agents reported for the coming step, as both kinds' sessions gather them: the
// step is played once every agent that acts in it has reported; until then a report waits.
template <class Action>
class PendingStep {
 public:
  bool has(Agent a) const { return action_[index_of(a)].has_value(); }
  // Keeps `a`'s action; returns the agent still awaited (`acts(b)` and no report yet), if any.
  template <class Acts>
  std::optional<Agent> report(Agent a, Action action, const Acts& acts) {
    action_[index_of(a)] = action;
    for (Agent b : kAgents)
      if (acts(b) && !has(b)) return b;
    return std::nullopt;
  }
  // The step's actions (`idle` for an agent that did not report), forgotten once taken.
  std::pair<Action, Action> take(Action idle) {
    const std::pair<Action, Action> both{action_[0].value_or(idle), action_[1].value_or(idle)};
    action_[0].reset();
    action_[1].reset();
    return both;
  }
  // For the state's "reported" flags.
  void reported(bool out[kNumAgents]) const {
    for (Agent a : kAgents) out[index_of(a)] = has(a);
  }

 private:
  std::optional<Action> action_[kNumAgents];
};

// What a kind needs to know to serve a run.
struct ServeOptions {
  int64_t max_states = 1'000'000;  // the exact solver's limit for certified bounds; 0: none
};

class ServedRun {
 public:
  virtual ~ServedRun() = default;
  // What the kind adds to the run's description (GET /v1/policies), such as a certified bound.
  virtual void describe(Json& description) const { (void)description; }
  // An action index as the API names it ("U", "start:housing").
  virtual std::string action_name(int32_t action) const = 0;
  // The robot's greedy action for every state of the array `states`, decided as one batch:
  // [{"action", "value"}] or {"action": null, "why"} where the robot does not decide. Refused
  // (400) naming the first state that is not one.
  virtual Json decide(const Json& states) = 0;
  // A new episode of the run's task.
  virtual std::unique_ptr<Session> open_session() = 0;
};

// The states of one /v1/decide, observed by a kind into the rows of one batch and decided in one
// forward pass. Kept between requests, so a batch allocates nothing once its buffers have grown.
class DecisionBatch {
 public:
  // Room for `states` observations of `obs_size` floats and masks of `num_actions` (0: no masks).
  void start(size_t states, size_t obs_size, size_t num_actions);
  // The rows the next state is observed into.
  float* observation_row() { return observations_.data() + rows_ * obs_size_; }
  uint8_t* mask_row() { return num_actions_ ? masks_.data() + rows_ * num_actions_ : nullptr; }
  // The state just observed is one the robot decides in (its row is kept), or not, and why.
  void decides() { ++rows_, why_.push_back(nullptr); }
  void does_not(const char* why) { why_.push_back(why); }
  // [{"action", "value"}, or {"action": null, "why"}], a state each, in order.
  Json decide(const ServedRun& run, Policy& robot);

 private:
  size_t obs_size_ = 0, num_actions_ = 0, rows_ = 0;
  std::vector<float> observations_;
  std::vector<uint8_t> masks_;
  std::vector<int32_t> actions_;
  std::vector<float> values_;
  std::vector<const char*> why_;  // [state]: why the robot does not decide there; null where it does
};

// {"action", "probabilities" (of the legal actions, by name), "value"}: the robot's decision on
// one observation, from one forward pass.
Json decision_json(const ServedRun& run, Policy& robot, std::span<const float> observation, std::span<const uint8_t> mask);

}  // namespace rarl

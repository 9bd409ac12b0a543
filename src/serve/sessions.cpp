#include "serve/sessions.hpp"

#include <optional>

#include <fmt/format.h>

#include "game/assembly/assembly_action.hpp"
#include "game/game.hpp"
#include "serve/state_json.hpp"

namespace rarl {
namespace {

// The robot's greedy action, the probabilities of its legal actions and the critic's value,
// from one forward pass.
Json decision_json(const ServedPolicy& policy, Learner& robot, std::span<const float> obs, std::span<const uint8_t> mask) {
  const Learner::Decision d = robot.decide(obs, mask);
  Json probs = Json::object();
  for (size_t a = 0; a < d.probabilities.size(); ++a)
    if (mask.empty() || mask[a]) probs[policy.action_name(static_cast<int32_t>(a))] = d.probabilities[a];
  return {{"action", policy.action_name(d.action)}, {"probabilities", probs}, {"value", d.value}};
}

class GridSession final : public Session {
 public:
  explicit GridSession(ServedPolicy& policy) : policy_(policy), run_(policy.grid()), game_(run_.task, Mode::multi) {}

  Json state() const override {
    const bool reported[kNumAgents] = {pending_[0].has_value(), pending_[1].has_value()};
    return grid_state_json(game_, history_, reported);
  }

 private:
  Json play(Agent agent, const std::string& text) override {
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
      history_[index_of(a)] += letter_of(r.action);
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

  Json decide_next() override {
    if (!game_.acts(Agent::robot)) return {{"action", nullptr}, {"why", game_.over() ? "the episode is over" : "the robot is done"}};
    return decision_json(policy_, *run_.robot, game_.observation(Agent::robot), {});
  }

  const ServedPolicy& policy_;
  TrainedRun& run_;
  Game game_;
  std::optional<Action> pending_[kNumAgents];
  std::string history_[kNumAgents];  // the letters each agent played, for the state's history
};

class AssemblySession final : public Session {
 public:
  explicit AssemblySession(ServedPolicy& policy) : policy_(policy), run_(policy.assembly()), game_(run_.task) {}

  Json state() const override {
    const bool reported[kNumAgents] = {pending_[0].has_value(), pending_[1].has_value()};
    return assembly_state_json(game_, reported);
  }

 private:
  Json play(Agent agent, const std::string& text) override {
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

  Json decide_next() override {
    if (game_.over()) return {{"action", nullptr}, {"why", "the episode is over"}};
    Json out;
    if (!game_.decides(Agent::robot)) {
      out = {{"action", nullptr}, {"why", "the robot does not decide now (busy, or the human's turn)"}};
    } else {
      out = decision_json(policy_, *run_.robot, game_.observation(Agent::robot), game_.mask(Agent::robot));
    }
    out["bound"] = policy_.bound(game_);
    return out;
  }

  ServedPolicy& policy_;
  AssemblyRun& run_;
  AssemblyGame game_;
  std::optional<AssemblyAction> pending_[kNumAgents];
};

}  // namespace

std::unique_ptr<Session> open_session(ServedPolicy& policy) {
  if (policy.kind() == TaskKind::grid) return std::make_unique<GridSession>(policy);
  return std::make_unique<AssemblySession>(policy);
}

}  // namespace rarl

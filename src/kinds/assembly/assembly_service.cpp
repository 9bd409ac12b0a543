#include "kinds/assembly/assembly_service.hpp"

#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "kinds/assembly/assembly_eval.hpp"
#include "kinds/assembly/assembly_game.hpp"
#include "kinds/assembly/assembly_state_json.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"

namespace rarl {
namespace {

constexpr const char* kEpisodeOver = "the episode is over";
constexpr const char* kRobotWaits = "the robot does not decide now (busy, or the human's turn)";

class AssemblyServedRun final : public ServedRun {
 public:
  AssemblyServedRun(TrainedRun& run, int64_t max_states)
      : run_(run), layout_(std::make_shared<const AssemblyLayout>(assembly_task(run))), status_(layout_->n), missing_(layout_->n) {
    if (max_states <= 0) {
      no_bound_ = "bounds are off (--max-states 0)";
      return;
    }
    policy_ = learned_policy(*run_.robot);
    SolveRequest request;
    request.objective = Objective::worst_case;
    request.budget = task().human;
    request.policy = &policy_;
    request.max_states = max_states;
    worst_ = std::make_unique<ExactSolver>(task(), request);
    from_start_ = worst_->solve();
    if (!from_start_.exact) no_bound_ = from_start_.why_not;
  }

  // The certified worst-case makespan from the start.
  void describe(Json& j) const override {
    Json worst = {{"makespan", nullptr}};
    if (!no_bound_.empty()) worst["why"] = no_bound_;
    else if (from_start_.value == kUnbounded) worst["why"] = "a human within the budgets can keep this robot from ever finishing";
    else worst["makespan"] = from_start_.value;
    if (worst_) worst["states"] = from_start_.states;
    j["worst_case"] = worst;
  }

  std::string action_name(int32_t action) const override { return token_of(action_at(action, layout_->n), task()); }

  Json decide(const Json& states) override {
    batch_.start(states.size(), layout_->obs_size, layout_->num_actions);
    const JsonPath all{nullptr, "states"};
    for (size_t i = 0; i < states.size(); ++i) {
      AssemblyEpisode ep;
      const AssemblyBuffers b{status_.data(), missing_.data(), {batch_.observation_row(), nullptr}, {batch_.mask_row(), nullptr}};
      read_assembly_state(states[i], *layout_, ep, b, all[i]);
      if (ep.over()) batch_.does_not(kEpisodeOver);
      else if (!ep.decides(Agent::robot)) batch_.does_not(kRobotWaits);
      else batch_.decides();
    }
    return batch_.decide(*this, *run_.robot);
  }

  std::unique_ptr<Session> open_session() override;

  // The makespan still guaranteed for this robot from the live game's state against every human
  // within the budgets left: {"time_to_go", "finish_by"}, or {"time_to_go": null, "why"}.
  Json bound(const AssemblyGame& game) {
    if (!no_bound_.empty()) return {{"time_to_go", nullptr}, {"why", no_bound_}};
    int v = 0;
    try {
      v = worst_->value_of(game);
    } catch (const std::runtime_error& e) {
      return {{"time_to_go", nullptr}, {"why", e.what()}};
    }
    if (v == kUnbounded)
      return {{"time_to_go", nullptr}, {"why", "a human within the budgets left can keep this robot from ever finishing"}};
    return {{"time_to_go", v}, {"finish_by", game.state().t + v}};
  }

  Policy& robot() { return *run_.robot; }
  const AssemblyTask& task() const { return layout_->task; }
  const std::shared_ptr<const AssemblyLayout>& layout() const { return layout_; }

 private:
  TrainedRun& run_;
  std::shared_ptr<const AssemblyLayout> layout_;
  std::vector<uint8_t> status_;  // a state of decide()'s being read
  std::vector<int16_t> missing_;
  DecisionBatch batch_;
  // The worst-case solver of the robot (asks the network once per robot state).
  ObservedPolicy policy_;
  std::unique_ptr<ExactSolver> worst_;
  SolveResult from_start_;
  std::string no_bound_;  // why there is no bound (empty when there is)
};

class AssemblySession final : public Session {
 public:
  explicit AssemblySession(AssemblyServedRun& served) : served_(served), game_(served.layout()) {}

  Json state() const override {
    bool reported[kNumAgents];
    pending_.reported(reported);
    return assembly_state_json(game_, reported);
  }

  void check(Agent agent, const std::string& text) const override { checked(agent, text); }

 private:
  AssemblyAction checked(Agent agent, const std::string& text) const {
    const std::vector<ScriptedAction> parsed = parse_assembly_actions(text, served_.task(), "action");
    if (parsed.size() != 1) throw Refused{400, "expected one action: start:ID, rework:ID, hold:ID, wait or await"};
    const AssemblyAction action = parsed.front().action;
    if (pending_.has(agent))
      throw Refused{409, fmt::format("the {} has already acted at t = {}", name_of(agent), game_.state().t)};
    if (const std::string why = game_.explain(agent, action); !why.empty()) throw Refused{409, why};
    return action;
  }

  Json play(Agent agent, const std::string& text) override {
    if (const auto waiting = pending_.report(agent, checked(agent, text), [&](Agent a) { return game_.decides(a); }))
      return {{"waiting_for", name_of(*waiting)}};
    const auto [robot, human] = pending_.take(AssemblyAction{});
    const AssemblyStepOutcome& o = game_.step(robot, human);
    Json out, records = Json::array();
    for (int i = 0; i < o.count; ++i) {
      const AssemblyRecord& r = o.records[i];
      records.push_back({{"t", r.t},
                         {"agent", name_of(r.agent)},
                         {"event", name_of(r.event)},
                         {"action", token_of(r.action, served_.task())},
                         {"conflict", r.conflict},
                         {"reward", r.reward}});
    }
    out["records"] = records;
    out["elapsed"] = o.elapsed;
    return out;
  }

  Json decide_next() override {
    if (game_.over()) return {{"action", nullptr}, {"why", kEpisodeOver}};
    Json out;
    if (!game_.decides(Agent::robot))
      out = {{"action", nullptr}, {"why", kRobotWaits}};
    else
      out = decision_json(served_, served_.robot(), game_.observation(Agent::robot), game_.mask(Agent::robot));
    out["bound"] = served_.bound(game_);
    return out;
  }

  AssemblyServedRun& served_;
  AssemblyGame game_;
  PendingStep<AssemblyAction> pending_;
};

std::unique_ptr<Session> AssemblyServedRun::open_session() { return std::make_unique<AssemblySession>(*this); }

}  // namespace

std::unique_ptr<ServedRun> serve_assembly(TrainedRun& run, const ServeOptions& options) {
  return std::make_unique<AssemblyServedRun>(run, options.max_states);
}

}  // namespace rarl

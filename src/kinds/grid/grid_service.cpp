#include "kinds/grid/grid_service.hpp"

#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "kinds/grid/grid_game.hpp"
#include "kinds/grid/grid_state_json.hpp"

namespace rarl {
namespace {

// Why the robot does not act in `game` (it acts unless the episode is over or it is done).
const char* why_robot_waits(const GridGame& game) { return game.over() ? "the episode is over" : "the robot is done"; }

class GridServedRun final : public ServedRun {
 public:
  explicit GridServedRun(TrainedRun& run) : run_(run), task_(run.task().as<GridTask>()), replay_(task_, GridMode::multi) {}

  std::string action_name(int32_t action) const override { return std::string(1, letter_of(static_cast<GridAction>(action))); }

  Json decide(const Json& states) override {
    batch_.start(states.size(), replay_.layout().obs_size, 0);
    const JsonPath all{nullptr, "states"};
    for (size_t i = 0; i < states.size(); ++i) {
      replay_grid_state(states[i], replay_, all[i]);
      if (!replay_.acts(Agent::robot)) {
        batch_.does_not(why_robot_waits(replay_));
        continue;
      }
      const auto seen = replay_.observation(Agent::robot);
      std::copy(seen.begin(), seen.end(), batch_.observation_row());
      batch_.decides();
    }
    return batch_.decide(*this, *run_.robot);
  }

  std::unique_ptr<Session> open_session() override;

  TrainedRun& run() { return run_; }
  const GridTask& task() const { return task_; }

 private:
  TrainedRun& run_;
  const GridTask& task_;
  GridGame replay_;  // each state's history replayed
  DecisionBatch batch_;
};

class GridSession final : public Session {
 public:
  explicit GridSession(GridServedRun& served) : served_(served), game_(served.task(), GridMode::multi) {}

  Json state() const override {
    bool reported[kNumAgents];
    pending_.reported(reported);
    return grid_state_json(game_, history_, reported);
  }

  void check(Agent agent, const std::string& text) const override { checked(agent, text); }

 private:
  GridAction checked(Agent agent, const std::string& text) const {
    if (!game_.acts(agent))
      throw Refused{409, fmt::format("the {} does not act: {}", name_of(agent), game_.over() ? "the episode is over" : "it is done")};
    if (pending_.has(agent))
      throw Refused{409, fmt::format("the {} has already acted in step {}; waiting for the {}", name_of(agent),
                                     game_.state().time_step, name_of(other(agent)))};
    const std::vector<GridAction> actions = parse_actions(text, "action");
    if (actions.size() != 1) throw Refused{400, "expected one action letter (U, D, L, R or W)"};
    return actions.front();
  }

  Json play(Agent agent, const std::string& text) override {
    if (const auto waiting = pending_.report(agent, checked(agent, text), [&](Agent a) { return game_.acts(a); }))
      return {{"waiting_for", name_of(*waiting)}};
    const int step = game_.state().time_step;
    const auto [robot, human] = pending_.take(GridAction::wait);
    const GridStepOutcome& o = game_.step(robot, human);
    Json out, records = Json::array();
    for (Agent a : {Agent::human, Agent::robot}) {
      const GridRecord& r = o.agent[index_of(a)];
      if (!r.acted) continue;
      history_[index_of(a)] += letter_of(r.action);
      records.push_back({{"step", step},
                         {"agent", name_of(a)},
                         {"action", std::string(1, letter_of(r.action))},
                         {"from", served_.task().state_at(r.from)},
                         {"to", served_.task().state_at(r.to)},
                         {"events", event_names(r)},
                         {"reward", r.reward}});
    }
    out["records"] = records;
    return out;
  }

  Json decide_next() override {
    if (!game_.acts(Agent::robot)) return {{"action", nullptr}, {"why", why_robot_waits(game_)}};
    return decision_json(served_, *served_.run().robot, game_.observation(Agent::robot), {});
  }

  GridServedRun& served_;
  GridGame game_;
  PendingStep<GridAction> pending_;
  std::string history_[kNumAgents];  // the letters each agent played, for the state's history
};

std::unique_ptr<Session> GridServedRun::open_session() { return std::make_unique<GridSession>(*this); }

}  // namespace

std::unique_ptr<ServedRun> serve_grid(TrainedRun& run) { return std::make_unique<GridServedRun>(run); }

}  // namespace rarl

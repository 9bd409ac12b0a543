#include "kinds/grid/grid_rollout.hpp"

#include <cmath>
#include <ostream>

#include <fmt/format.h>

#include "core/json.hpp"
#include "kinds/grid/grid_game.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

// Rewards are sums of a few decimal task values; print them without binary noise (-0.9, not
// -0.8999999999999999).
double tidy(double v) {
  const double r = std::round(v * 1e9) / 1e9;
  return r == 0 ? 0.0 : r;
}

Json position(const GridTask& task, int cell) {
  const Cell c = task.cell_coords(cell);
  return Json::array({c.row + 1, c.col + 1});
}

Json record_json(const GridTask& task, int step, Agent agent, const GridRecord& rec) {
  Json j;
  j["step"] = step;
  j["agent"] = name_of(agent);
  j["action"] = std::string(1, letter_of(rec.action));
  j["from"] = position(task, rec.from);
  j["to"] = position(task, rec.to);
  j["state"] = task.state_at(rec.to);
  j["events"] = event_names(rec);
  j["reward"] = tidy(rec.reward);
  j["shaped_reward"] = tidy(rec.shaped_reward);
  j["terminated"] = rec.terminated;
  j["truncated"] = rec.truncated;
  return j;
}

// The same records as a table for people.
constexpr const char* kTextRow = "{:>4}  {:<5}  {:<6}  {:<11} {:<26} {:>6} {:>7}{}\n";
std::string record_text(const GridTask& task, int step, Agent agent, const GridRecord& rec) {
  std::string ev;
  for (const auto& e : event_names(rec)) ev += (ev.empty() ? "" : ",") + e;
  const std::string move = std::to_string(task.state_at(rec.from)) + " -> " + std::to_string(task.state_at(rec.to));
  return fmt::format(kTextRow, step, name_of(agent), std::string(1, letter_of(rec.action)),
                     move, ev, fmt::format("{:g}", tidy(rec.reward)), fmt::format("{:g}", tidy(rec.shaped_reward)),
                     rec.terminated ? "  terminated" : rec.truncated ? "  truncated" : "");
}

}  // namespace

void grid_rollout(const GridTask& t, const RolloutRequest& r, std::ostream& out) {
  const GridMode m = r.mode.empty() ? (r.human ? GridMode::multi : GridMode::single) : grid_mode_of(r.mode);
  const Location usage{"rollout", 0, 0};
  if (m == GridMode::single && r.human)
    throw InputError(usage, "--human was given with --mode single, where only the robot is on the grid",
                     "expected --mode multi, or no --human");
  if (m == GridMode::single_human && r.robot)
    throw InputError(usage, "--robot was given with --mode single-human", "expected only --human ACTIONS");
  if (m != GridMode::single_human && !r.robot) throw InputError(usage, "--robot ACTIONS is missing", "expected e.g. --robot DDRRDDD");
  if (m != GridMode::single && !r.human) throw InputError(usage, "--human ACTIONS is missing", "expected e.g. --human DRRDDD");
  const std::vector<GridAction> robot_actions = r.robot ? parse_actions(*r.robot, "--robot") : std::vector<GridAction>{};
  const std::vector<GridAction> human_actions = r.human ? parse_actions(*r.human, "--human") : std::vector<GridAction>{};

  if (r.text) out << fmt::format(kTextRow, "step", "agent", "action", "states", "events", "reward", "shaped", "");
  GridGame game(t, m);
  size_t next[kNumAgents] = {0, 0};
  const std::vector<GridAction>* script[kNumAgents] = {&robot_actions, &human_actions};
  while (!game.over()) {
    // A time step is played only when every agent that still acts has a letter left.
    bool ready = true;
    GridAction joint[kNumAgents] = {GridAction::wait, GridAction::wait};
    for (Agent a : kAgents) {
      if (!game.acts(a)) continue;
      const int i = index_of(a);
      if (next[i] >= script[i]->size()) ready = false;
      else joint[i] = (*script[i])[next[i]];
    }
    if (!ready) break;
    for (Agent a : kAgents)
      if (game.acts(a)) ++next[index_of(a)];
    const int step = game.state().time_step;
    const GridStepOutcome& o = game.step(joint[0], joint[1]);
    for (Agent a : {Agent::human, Agent::robot})
      if (o.agent[index_of(a)].acted)
        out << (r.text ? record_text(t, step, a, o.agent[index_of(a)]) : record_json(t, step, a, o.agent[index_of(a)]).dump() + "\n");
  }
  const GridEpisode& s = game.state();
  if (r.text) {
    std::string returns, shaped;
    for (Agent a : game.layout().agents()) {
      returns += fmt::format(" {} {:g}", name_of(a), tidy(s.returns[index_of(a)]));
      shaped += fmt::format(" {} {:g}", name_of(a), tidy(s.shaped_returns[index_of(a)]));
    }
    out << fmt::format("episode: {} steps, {}; returns{}; shaped returns{}\n", s.time_step,
                       s.terminated ? "terminated" : s.truncated ? "truncated" : "not finished (script ended)", returns, shaped);
    return;
  }
  Json returns = Json::object(), shaped = Json::object();
  for (Agent a : game.layout().agents()) {
    returns[std::string(name_of(a))] = tidy(s.returns[index_of(a)]);
    shaped[std::string(name_of(a))] = tidy(s.shaped_returns[index_of(a)]);
  }
  Json summary;
  summary["summary"] = true;
  summary["steps"] = s.time_step;
  summary["terminated"] = s.terminated;
  summary["truncated"] = s.truncated;
  summary["returns"] = returns;
  summary["shaped_returns"] = shaped;
  out << summary.dump() << std::endl;
}

}  // namespace rarl

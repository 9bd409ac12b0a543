#include "kinds/grid/grid_state_json.hpp"

#include <fmt/format.h>

#include "util/input_error.hpp"

namespace rarl {

Json grid_state_json(const GridGame& game, const std::string history[kNumAgents], const bool reported[kNumAgents]) {
  const GridEpisode& s = game.state();
  const GridTask& task = game.layout().task;
  Json agents = Json::object(), hist = Json::object();
  for (Agent a : kAgents) {
    const AgentState& st = s.agent[index_of(a)];
    agents[std::string(name_of(a))] = {{"state", st.cell >= 0 ? Json(task.state_at(st.cell)) : Json(nullptr)},
                                       {"done", st.done},
                                       {"acts", game.acts(a)},
                                       {"reported", reported[index_of(a)]}};
    hist[std::string(name_of(a))] = history[index_of(a)];
  }
  return {{"kind", "grid"}, {"step", s.time_step}, {"terminated", s.terminated}, {"truncated", s.truncated},
          {"agents", agents}, {"history", hist}};
}

void replay_grid_state(const Json& state, GridGame& game, const JsonPath& where) {
  check_state_kind(state, "grid", where);
  const Json& history = member_at(state, "history", where);
  const JsonPath at = where / "history";
  if (!history.is_object()) refuse_at(at, "expected {\"robot\": LETTERS, \"human\": LETTERS}");
  std::vector<GridAction> letters[kNumAgents];
  for (Agent a : kAgents) {
    const auto it = history.find(name_of(a));
    if (it == history.end()) continue;  // an agent that never acted
    if (!it->is_string()) refuse_at(at / name_of(a), "expected a string of the letters U D L R W");
    try {
      letters[index_of(a)] = parse_actions(it->get_ref<const std::string&>(), "history");
    } catch (const InputError& e) {
      refuse_at(at / name_of(a), e.problem() + (e.expected().empty() ? "" : " (" + e.expected() + ")"));
    }
  }
  game.reset();
  size_t used[kNumAgents] = {0, 0};
  const auto has_letter = [&](Agent a) { return !game.acts(a) || used[index_of(a)] < letters[index_of(a)].size(); };
  while (!game.over() && has_letter(Agent::robot) && has_letter(Agent::human)) {
    GridAction act[kNumAgents] = {GridAction::wait, GridAction::wait};
    for (Agent a : kAgents)
      if (game.acts(a)) act[index_of(a)] = letters[index_of(a)][used[index_of(a)]++];
    game.step(act[index_of(Agent::robot)], act[index_of(Agent::human)]);
  }
  for (Agent a : kAgents)
    if (const size_t left = letters[index_of(a)].size() - used[index_of(a)]; left > 0)
      refuse_at(at / name_of(a),
          fmt::format("{} letter{} past the steps the {} acts in ({} played{})", left, left == 1 ? "" : "s", name_of(a),
                      game.state().time_step, game.over() ? ", the episode over" : ", the other agent's letters ended"));
}

}  // namespace rarl

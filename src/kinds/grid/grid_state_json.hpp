#pragma once
// A grid episode's state as the service writes it (GET /v1/sessions/ID) and reads it back
// (POST /v1/decide), so a state taken from a session and sent to /v1/decide is decided exactly
// as the session's `next`. The observation remembers each agent's path, so the state carries the
// history that made it: {"kind": "grid", "history": {"robot": "RRD", "human": "LLU"}, ...}, the
// letters of the time steps each agent acted in. Reading it replays the history from the start.
#include <string>

#include "core/json.hpp"
#include "kinds/grid/grid_game.hpp"

namespace rarl {

// `history[a]` holds agent a's letters; `reported[a]`: a's action of the coming step is in.
Json grid_state_json(const GridGame& game, const std::string history[kNumAgents], const bool reported[kNumAgents]);
// Resets `game` and replays the history of `state`. Refused (400) naming `where` when the state
// is not one (wrong types, a letter that is no action, letters beyond the episode).
void replay_grid_state(const Json& state, GridGame& game, const JsonPath& where);

}  // namespace rarl

#pragma once
// The state of an episode as the service writes it (GET /v1/sessions/ID) and reads it back
// (POST /v1/decide): one format per kind of task, written and read here only, so a state taken
// from a session and sent to /v1/decide is decided exactly as the session's `next`.
//
// Grid: the observation remembers each agent's path, so the state carries the history that
// made it: {"kind": "grid", "history": {"robot": "RRD", "human": "LLU"}, ...}, the letters of
// the time steps each agent acted in. Reading it replays the history from the episode's start.
//
// Assembly: the state is what the rules keep: {"kind": "assembly", "t", "mistakes_left",
// "delay_left", "held", "operations": [{"id", "status"}], "agents": {"robot": {"work",
// "operation", "remaining"}, "human": {...}}}. Reading it checks the pieces agree (an active
// operation has its agent on it, ...) and observes it as the game would.
#include <cstddef>
#include <string>
#include <string_view>

#include "game/assembly/assembly_game.hpp"
#include "game/game.hpp"
#include "serve/service_json.hpp"

namespace rarl {

// Where a value sits in a request, as messages name it ("states[3].agents.human.work"), spelled
// out only when something there is wrong: reading the thousands of fields of a large /v1/decide
// formats none. A path refers to its parent: make a child for a call, or of a path that outlives it.
struct JsonPath {
  const JsonPath* parent = nullptr;
  std::string_view key;  // a member's name; empty for an array element
  size_t index = 0;      // the element's index, when `key` is empty

  JsonPath operator/(std::string_view member) const { return {this, member}; }
  JsonPath operator[](size_t element) const { return {this, {}, element}; }
  std::string str() const;
};

// `history[a]` holds agent a's letters; `reported[a]`: a's action of the coming step is in.
Json grid_state_json(const Game& game, const std::string history[kNumAgents], const bool reported[kNumAgents]);
// Resets `game` and replays the history of `state`. Refused (400) naming `where` when the state
// is not one (wrong types, a letter that is no action, letters beyond the episode).
void replay_grid_state(const Json& state, Game& game, const JsonPath& where);

Json assembly_state_json(const AssemblyGame& game, const bool reported[kNumAgents]);
// Sets `ep` and the statuses from `state` and observes it (who decides, observations, masks into
// `buffers`). Refused (400) naming `where` when the state is not one the rules can reach.
void read_assembly_state(const Json& state, const AssemblyLayout& layout, AssemblyEpisode& ep,
                         const AssemblyBuffers& buffers, const JsonPath& where);

}  // namespace rarl

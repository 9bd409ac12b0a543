#pragma once
// An assembly episode's state as the service writes it (GET /v1/sessions/ID) and reads it back
// (POST /v1/decide), so a state taken from a session and sent to /v1/decide is decided exactly
// as the session's `next`. The state is what the rules keep: {"kind": "assembly", "t",
// "mistakes_left", "delay_left", "held", "operations": [{"id", "status"}], "agents": {"robot":
// {"work", "operation", "remaining"}, "human": {...}}}. Reading it checks the pieces agree (an
// active operation has its agent on it, ...) and observes it as the game would.
#include "core/json.hpp"
#include "kinds/assembly/assembly_game.hpp"

namespace rarl {

Json assembly_state_json(const AssemblyGame& game, const bool reported[kNumAgents]);
// Sets `ep` and the statuses from `state` and observes it (who decides, observations, masks into
// `buffers`). Refused (400) naming `where` when the state is not one the rules can reach.
void read_assembly_state(const Json& state, const AssemblyLayout& layout, AssemblyEpisode& ep,
                         const AssemblyBuffers& buffers, const JsonPath& where);

}  // namespace rarl

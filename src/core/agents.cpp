#include "core/agents.hpp"

namespace rarl {

std::string_view name_of(Agent a) { return a == Agent::robot ? "robot" : "human"; }

std::optional<Agent> agent_named(std::string_view name) {
  for (Agent a : kAgents)
    if (name_of(a) == name) return a;
  return std::nullopt;
}
std::string_view name_of(Turns v) { return v == Turns::alternating ? "alternating" : "simultaneous"; }

}  // namespace rarl

#include "core/agents.hpp"

namespace rarl {

std::string_view name_of(Agent a) { return a == Agent::robot ? "robot" : "human"; }
std::string_view name_of(Turns v) { return v == Turns::alternating ? "alternating" : "simultaneous"; }

}  // namespace rarl

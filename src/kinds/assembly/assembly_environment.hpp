#pragma once
// One assembly game for programs that drive it step by step (the Python environments). Both
// agents stay live until the product is assembled (terminated) or max_time is reached
// (truncated); an agent that does not decide this step has only 0 (wait) in its mask and its
// action is ignored. With a scripted human (settings.human, or settings.alone = the robot) the
// robot is the one agent: between two of its decisions the human plays by itself, and the
// robot's reward sums over them.
#include <memory>

#include "core/environment.hpp"
#include "kinds/assembly/assembly_game.hpp"

namespace rarl {

// std::invalid_argument for a grid mode other than "multi", a human left alone, or a bad spec.
std::unique_ptr<Environment> make_assembly_environment(const AssemblyTask& task, const PlaySettings& settings);

// What an agent observes: assembly_observation_size floats, each at least 0, with an action mask.
ObservationSpec assembly_observation_spec(const AssemblyTask& task);

// The operations, their statuses and who works on what, as text.
std::string assembly_text(const AssemblyGame& game);

}  // namespace rarl

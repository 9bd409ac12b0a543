#pragma once
// Scripted assembly play for `rarl rollout` and `rarl assembly gantt`: one comma-separated list
// of action tokens per agent, taken in turn whenever that agent decides. An action the rules
// refuse is an InputError at the token's column, raised before anything of it happens.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "kinds/assembly/assembly_game.hpp"
#include "kinds/assembly/schedule.hpp"

namespace rarl {

struct ScriptResult {
  AssemblyEpisode end;
  Schedule schedule;
};

// Plays until the episode ends or a deciding agent's list is used up; `on_step` sees every
// step's outcome as it is applied.
ScriptResult play_script(const AssemblyTask& task, const std::optional<std::string>& robot,
                         const std::optional<std::string>& human,
                         const std::function<void(const AssemblyStepOutcome&)>& on_step = {});

}  // namespace rarl

#pragma once
// Small tasks for tests, written in the task format, and helpers to play scripted steps.
#include <string>

#include "kinds/grid/grid_game.hpp"
#include "kinds/grid/grid_kind.hpp"
#include "kinds/grid/grid_loader.hpp"

namespace rarl::testing {

// A 1 x 3 corridor: robot at 1, human at 3, the designated terminal 4 below the middle.
//   1 2 3
//   # 4 #
inline const char* kCorridor = R"(
name: corridor
grid:
  - "1 2 3"
  - "# 4 #"
terminals: [{state: 4, robot: 5, human: 1}]
designated: [4]
start: {robot: 1, human: 3}
)";

// A 3 x 3 open room with terminals in two corners, where collisions are frequent.
inline const char* kRoom = R"(
name: room
grid:
  - "1 2 3"
  - "4 5 6"
  - "7 8 9"
terminals: [{state: 1, robot: 2, human: 3}, {state: 9, robot: 4, human: -2}]
designated: [9]
start: {robot: 4, human: 6}
rewards:
  collision: {robot: 2, human: -3}
  explored: {robot: 0.25, human: -0.75}
)";

// Robot at 1 between a poor terminal 3 (+1) and a good one 2 (+5): one step decides.
inline const char* kBandit = R"(
name: bandit
grid: ["3 1 2", "# 4 #"]
terminals: [{state: 3, robot: 1, human: 1}, {state: 2, robot: 5, human: 1}]
designated: [2]
start: {robot: 1, human: 4}
)";

inline GridTask task_from(const char* text, std::initializer_list<Override> overrides = {}) {
  return load_grid_text(text, "<test task>", std::vector<Override>(overrides));
}

// The case study with some rules changed, e.g. with_rules({{"rules.turns", "simultaneous"}}).
inline GridTask workcell(std::initializer_list<Override> overrides = {}) {
  return builtin_grid_task(std::vector<Override>(overrides));
}

// A grid task as a task of any kind (what the trainer takes).
inline TaskFile file_of(GridTask task) { return grid_task_file(std::move(task)); }

inline StateId state_of(const GridGame& g, Agent a) {
  return g.cell(a) < 0 ? 0 : g.layout().task.state_at(g.cell(a));
}

}  // namespace rarl::testing

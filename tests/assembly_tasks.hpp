#pragma once
// Small assembly tasks for tests, written in the task format.
#include <initializer_list>
#include <string>
#include <vector>

#include "kinds/assembly/assembly_kind.hpp"
#include "kinds/assembly/assembly_loader.hpp"

namespace rarl::testing {

// The model's own example: housing, bearing, shaft (robot only), gear (human only), cover.
inline const char* kGearboxAssembly = R"(
kind: assembly
name: gearbox
operations:
  - {id: housing, robot: 4, human: 6}
  - {id: bearing, after: [housing], robot: 3, human: 2}
  - {id: shaft,   after: [housing], robot: 5}
  - {id: gear,    after: [bearing, shaft], human: 5}
  - {id: cover,   after: [gear], robot: 2, human: 3, rework: 4}
human: {mistakes: 1, delay: 3}
)";

// A diamond with one operation each agent alone can do, and short times, so that random play
// sees every event often.
inline const char* kDiamond = R"(
kind: assembly
name: diamond
operations:
  - {id: base, robot: 2, human: 1}
  - {id: left, after: [base], robot: 1}
  - {id: right, after: [base], human: 2, rework: 1}
  - {id: top, after: [left, right], robot: 1, human: 2}
rules: {max_time: 40}
)";

// Six operations in two short chains that meet, every one open to both agents.
inline const char* kTwoChains = R"(
kind: assembly
name: two-chains
operations:
  - {id: a1, robot: 1, human: 2}
  - {id: a2, after: [a1], robot: 2, human: 1}
  - {id: b1, robot: 2, human: 2}
  - {id: b2, after: [b1], robot: 1, human: 3}
  - {id: join, after: [a2, b2], robot: 2, human: 1, rework: 2}
  - {id: test, after: [join], robot: 1, human: 1}
rules: {max_time: 60}
)";

// Four operations where the robot must wait on purpose: with the cooperative human, starting
// `d` the moment it opens (what list scheduling does) ends at 9; waiting one unit for the human,
// who is faster at it, ends at 8 = T_nom.
inline const char* kWaitOnPurpose = R"(
kind: assembly
name: wait-on-purpose
operations:
  - {id: a, robot: 6, human: 6}
  - {id: b, robot: 6, human: 6}
  - {id: c, human: 1}
  - {id: d, after: [a, b], robot: 3, human: 1}
human: {mistakes: 0, delay: 0}
rules: {turns: alternating, robot_hold: false}
)";

// The robot must start `a` (only it can), then the human does `b` (only it can). By hand:
// T_nom = 2 + 3 = 5; with one unit of delay the human waits once when b opens: T_rob(0, 1) = 6.
// Every robot that starts a at once has these values, the baselines and the learned one alike.
inline const char* kRobotThenHuman = R"(
kind: assembly
name: pair
operations:
  - {id: a, robot: 2}
  - {id: b, after: [a], human: 3}
human: {mistakes: 0, delay: 1}
rules: {turns: alternating, robot_hold: false}
)";

// An assembly task as a task of any kind (what the trainer takes).
inline TaskFile file_of(AssemblyTask task) { return assembly_task_file(std::move(task)); }

inline AssemblyTask assembly_from(const char* text, std::initializer_list<Override> overrides = {}) {
  return load_assembly_text(text, "<test task>", std::vector<Override>(overrides));
}

inline AssemblyTask with_budget(const char* text, int mistakes, int delay, const char* turns = "alternating",
                                bool hold = true) {
  return assembly_from(text, {{"human.mistakes", std::to_string(mistakes)},
                              {"human.delay", std::to_string(delay)},
                              {"rules.turns", turns},
                              {"rules.robot_hold", hold ? "true" : "false"}});
}

}  // namespace rarl::testing

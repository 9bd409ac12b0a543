#pragma once
// The actions of the assembly game: `start X`, `rework X`, `hold X`, `wait` and `await`, as
// values, as indices into the action space the learner sees (wait, await, then start, rework
// and hold of each operation), and as the tokens of the command line and the service
// (`start:housing`, `wait`, `await`).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "kinds/assembly/assembly_task.hpp"

namespace rarl {

// `await`, the robot's only, while the human is at work that ends after the next instant: a wait
// until the unit before the human next decides (the last instant a hold still protects a part
// from it). It is that many one-unit waits with no decision of the human's between them, so it
// adds no strategy (T_rob is the same) and saves a policy thousands of decisions where task
// times run to thousands.
enum class Verb : uint8_t { wait = 0, start = 1, rework = 2, hold = 3, await = 4 };
std::string_view name_of(Verb v);

struct AssemblyAction {
  Verb verb = Verb::wait;
  OpIndex op = -1;  // -1 with wait and await
  bool operator==(const AssemblyAction&) const = default;
};

// The actions that name no operation (wait, await) come first, then a block of each verb's.
inline constexpr int kGlobalActions = 2;
inline int num_assembly_actions(int num_ops) { return kGlobalActions + 3 * num_ops; }
inline int32_t action_index(AssemblyAction a, int num_ops) {
  if (a.verb == Verb::wait) return 0;
  if (a.verb == Verb::await) return 1;
  return kGlobalActions + (static_cast<int>(a.verb) - 1) * num_ops + a.op;
}
inline AssemblyAction action_at(int32_t index, int num_ops) {
  if (index <= 0) return {};
  if (index == 1) return {Verb::await, -1};
  const int i = index - kGlobalActions;
  return {static_cast<Verb>(1 + i / num_ops), static_cast<OpIndex>(i % num_ops)};
}

// "start:housing", "wait", "await".
std::string token_of(AssemblyAction a, const AssemblyTask& task);

// "start:housing, wait,rework:gear" -> actions. An unknown verb or operation id is an
// InputError naming `source` and the token's column (1-based).
struct ScriptedAction {
  AssemblyAction action;
  int column = 0;  // where the token starts in the text, for messages about refused actions
};
std::vector<ScriptedAction> parse_assembly_actions(std::string_view text, const AssemblyTask& task,
                                                   std::string_view source);

}  // namespace rarl

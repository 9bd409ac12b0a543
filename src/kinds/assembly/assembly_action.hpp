#pragma once
// The actions of the assembly game: `start X`, `rework X`, `hold X` and `wait`, as values, as
// indices into the action space the learner sees (wait, then start, rework and hold of each
// operation), and as the tokens of the command line and the service (`start:housing`, `wait`).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "kinds/assembly/assembly_task.hpp"

namespace rarl {

enum class Verb : uint8_t { wait = 0, start = 1, rework = 2, hold = 3 };
std::string_view name_of(Verb v);

struct AssemblyAction {
  Verb verb = Verb::wait;
  OpIndex op = -1;  // -1 with wait
  bool operator==(const AssemblyAction&) const = default;
};

inline int num_assembly_actions(int num_ops) { return 1 + 3 * num_ops; }
inline int32_t action_index(AssemblyAction a, int num_ops) {
  return a.verb == Verb::wait ? 0 : 1 + (static_cast<int>(a.verb) - 1) * num_ops + a.op;
}
inline AssemblyAction action_at(int32_t index, int num_ops) {
  if (index <= 0) return {};
  const int i = index - 1;
  return {static_cast<Verb>(1 + i / num_ops), static_cast<OpIndex>(i % num_ops)};
}

// "start:housing", "wait".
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

#include "kinds/assembly/assembly_script.hpp"

#include "util/input_error.hpp"

namespace rarl {

ScriptResult play_script(const AssemblyTask& task, const std::optional<std::string>& robot,
                         const std::optional<std::string>& human,
                         const std::function<void(const AssemblyStepOutcome&)>& on_step) {
  const std::vector<ScriptedAction> script[kNumAgents] = {
      robot ? parse_assembly_actions(*robot, task, "--robot") : std::vector<ScriptedAction>{},
      human ? parse_assembly_actions(*human, task, "--human") : std::vector<ScriptedAction>{}};
  AssemblyGame game(task);
  ScheduleRecorder recorder;
  size_t next[kNumAgents] = {0, 0};
  while (!game.over()) {
    AssemblyAction joint[kNumAgents];
    bool ready = true;
    for (Agent a : kAgents) {
      if (!game.decides(a)) continue;
      const int i = index_of(a);
      if (next[i] >= script[i].size()) {
        ready = false;
        continue;
      }
      const ScriptedAction& s = script[i][next[i]];
      if (const Refusal r = game.refusal(a, s.action); r != Refusal::none) {
        std::string allowed;
        const auto mask = game.mask(a);
        for (int k = 0; k < game.layout().num_actions && allowed.size() < 200; ++k)
          if (mask[k]) allowed += (allowed.empty() ? "" : ", ") + token_of(action_at(k, game.layout().n), task);
        throw InputError({a == Agent::robot ? "--robot" : "--human", 1, s.column},
                         token_of(s.action, task) + " is refused at t = " + std::to_string(game.state().t) + ": " +
                             game.explain(a, s.action),
                         "expected an action the rules allow now: " + allowed);
      }
      joint[i] = s.action;
    }
    if (!ready) break;
    for (Agent a : kAgents)
      if (game.decides(a)) ++next[index_of(a)];
    const AssemblyStepOutcome& out = game.step(joint[0], joint[1]);
    recorder.add(out);
    if (on_step) on_step(out);
  }
  return {game.state(), recorder.finish(game.state())};
}

}  // namespace rarl

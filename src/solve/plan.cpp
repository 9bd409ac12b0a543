#include "solve/plan.hpp"

#include <climits>

namespace rarl {

PlayedEpisode play(const AssemblyTask& task, const Chooser& robot, const Chooser& human) {
  AssemblyGame game(task);
  ScheduleRecorder recorder;
  PlayedEpisode out;
  while (!game.over()) {
    AssemblyAction r, h;
    if (game.decides(Agent::robot)) r = robot(game, {});
    if (game.decides(Agent::human)) h = human(game, game.decides(Agent::robot) ? r : AssemblyAction{});
    const AssemblyStepOutcome& step = game.step(r, h);
    recorder.add(step);
    out.records.insert(out.records.end(), step.records, step.records + step.count);
  }
  out.schedule = recorder.finish(game.state());
  out.end = game.state();
  return out;
}

Chooser solver_robot(ExactSolver& solver) {
  return [&solver](const AssemblyGame& g, AssemblyAction) { return solver.best_robot(g); };
}

Chooser solver_human(ExactSolver& solver) {
  return [&solver](const AssemblyGame& g, AssemblyAction robot_now) { return solver.best_human(g, robot_now); };
}

Chooser rule_chooser(const PriorityRule& rule, Agent agent) {
  return [rule, agent](const AssemblyGame& g, AssemblyAction robot_now) {
    AssemblyAction best;
    int best_rank = INT_MAX;
    for (OpIndex x = 0; x < g.layout().n; ++x) {
      if (rule.rank[x] >= best_rank || (robot_now.verb != Verb::wait && robot_now.op == x)) continue;
      for (Verb v : {Verb::start, Verb::rework}) {
        const AssemblyAction a{v, x};
        // Open: allowed, and for a start, not a mistake.
        if (g.refusal(agent, a) == Refusal::none && (v == Verb::rework || g.missing(x) == 0)) {
          best = a;
          best_rank = rule.rank[x];
        }
      }
    }
    if (best.verb == Verb::wait && g.refusal(agent, best) != Refusal::none) {
      // With no delay left the human may not wait while work is open, yet the robot is taking
      // the work this instant: reaching for the same part is the wait it is allowed (it loses).
      const AssemblyAction same{robot_now.verb == Verb::rework ? Verb::rework : Verb::start, robot_now.op};
      if (robot_now.verb != Verb::wait && g.refusal(agent, same) == Refusal::none) return same;
      const auto mask = g.mask(agent);
      for (int i = 0; i < g.layout().num_actions; ++i)
        if (mask[i]) return action_at(i, g.layout().n);
    }
    return best;
  };
}

AssemblyTask planning_task(const AssemblyTask& task) {
  AssemblyTask t = task;
  t.human = {0, kMaxBudget};
  t.rules.max_time = kMaxTime;
  return t;
}

}  // namespace rarl

#include "kinds/assembly/solve/plan.hpp"

#include "kinds/assembly/assembly_humans.hpp"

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

Chooser solver_robot(ExactSolver& solver, ExactSolver::RobustTies ties) {
  return [&solver, ties](const AssemblyGame& g, AssemblyAction) { return solver.best_robot(g, ties); };
}

Chooser solver_human(ExactSolver& solver) {
  return [&solver](const AssemblyGame& g, AssemblyAction robot_now) { return solver.best_human(g, robot_now); };
}

Chooser rule_chooser(const PriorityRule& rule, Agent agent) {
  return [rule, agent](const AssemblyGame& g, AssemblyAction robot_now) {
    return priority_action({g.layout(), g.state(), g.view(), g.mask(agent), robot_now}, rule.rank);
  };
}

AssemblyTask planning_task(const AssemblyTask& task) {
  AssemblyTask t = task;
  t.human = {0, kMaxBudget};
  t.rules.max_time = kMaxTime;
  return t;
}

}  // namespace rarl

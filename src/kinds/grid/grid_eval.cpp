#include "kinds/grid/grid_eval.hpp"

#include "kinds/grid/grid_humans.hpp"

namespace rarl {

namespace {

void add_episode(AgentEvaluation& a, const GridEpisode& s, Agent who, int episodes) {
  const StateId terminal = s.agent[index_of(who)].last_terminal;
  if (terminal) ++a.terminals[terminal];
  else ++a.no_terminal;
  a.mean_return += s.returns[index_of(who)] / episodes;
  a.mean_length += static_cast<double>(s.time_step) / episodes;
}

}  // namespace

GridEvaluation evaluate_run(TrainedRun& run, const std::string& human_spec, int episodes, bool greedy, uint64_t seed) {
  const GridTask& task = run.task().as<GridTask>();
  const std::string model = !human_spec.empty() ? human_spec : run.human ? "trained" : "";
  if (model.empty()) return evaluate_robot_alone(task, *run.robot, episodes, greedy);
  auto human = make_grid_human(model, task, run.human.get(), greedy, seed, "--human");
  return evaluate_with_human(task, learner_policy(*run.robot, greedy), *human, episodes, greedy);
}

GridChooser learner_policy(Policy& learner, bool greedy, Agent who) {
  return [&learner, greedy, who](const GridGame& g) {
    int32_t action[1];
    float log_prob[1], value[1];
    learner.act(g.observation(who), {}, 1, greedy, action, log_prob, value);
    return static_cast<GridAction>(action[0]);
  };
}

// One loop for both: the robot alone (no human model) or against a human model.
static GridEvaluation play(const GridTask& task, const GridChooser& robot, GridHuman* human, int episodes, bool greedy) {
  GridEvaluation ev;
  ev.episodes = episodes;
  ev.greedy = greedy;
  ev.human_model = human ? human->name() : "";
  GridGame game(task, human ? GridMode::multi : GridMode::single);
  int completed = 0, collisions = 0, wrong = 0;
  double completion_steps = 0;
  for (int e = 0; e < episodes; ++e) {
    game.reset();
    if (human) human->reset();
    if (e == 0) ev.sequence.push_back(task.start.robot);
    while (!game.over()) {
      // Both choose on the state at the start of the time step; under alternating turns the
      // robot's choice is then played on the state the human's move produced, as a cell
      // controller that plans each step ahead would.
      const GridAction robot_action = game.acts(Agent::robot) ? robot(game) : GridAction::wait;
      const GridAction human_action = human && game.acts(Agent::human) ? human->act(game) : GridAction::wait;
      const int step = game.state().time_step;
      const GridStepOutcome& out = game.step(robot_action, human_action);
      for (Agent a : {Agent::human, Agent::robot}) {
        const GridRecord& rec = out.agent[index_of(a)];
        if (!rec.acted) continue;
        collisions += rec.events == kCollision;  // a blocked move: the collision and nothing else
        if (e == 0 && rec.to != rec.from) {
          ev.moves.push_back({step, a, task.state_at(rec.from), task.state_at(rec.to)});
          if (a == Agent::robot) ev.sequence.push_back(task.state_at(rec.to));
        }
      }
    }
    const GridEpisode& s = game.state();
    add_episode(ev.robot, s, Agent::robot, episodes);
    if (human) add_episode(ev.human, s, Agent::human, episodes);
    bool at_wrong = false;
    for (Agent a : game.layout().agents()) {
      const StateId t = s.agent[index_of(a)].last_terminal;
      at_wrong |= t != 0 && !task.is_designated(t);
    }
    wrong += at_wrong;
    bool all_done = s.terminated;
    for (Agent a : game.layout().agents()) all_done &= s.agent[index_of(a)].done;
    if (all_done) {
      ++completed;
      completion_steps += s.time_step;
    }
  }
  ev.completion_rate = static_cast<double>(completed) / episodes;
  ev.mean_steps_to_completion = completed ? completion_steps / completed : 0.0;
  ev.collisions_per_episode = static_cast<double>(collisions) / episodes;
  ev.wrong_product_rate = static_cast<double>(wrong) / episodes;
  return ev;
}

GridEvaluation evaluate_robot_alone(const GridTask& task, Policy& robot, int episodes, bool greedy) {
  return play(task, learner_policy(robot, greedy), nullptr, episodes, greedy);
}

GridEvaluation evaluate_with_human(const GridTask& task, const GridChooser& robot, GridHuman& human, int episodes, bool greedy) {
  return play(task, robot, &human, episodes, greedy);
}

}  // namespace rarl

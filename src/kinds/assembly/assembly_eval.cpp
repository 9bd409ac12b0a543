#include "kinds/assembly/assembly_eval.hpp"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

#include "kinds/assembly/assembly_humans.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"
#include "util/input_error.hpp"

namespace rarl {

static int32_t decide(Policy& learner, std::span<const float> observation, std::span<const uint8_t> mask, bool greedy) {
  if (greedy) return learner.greedy_action(observation, mask);
  int32_t action = 0;
  float log_prob = 0, value = 0;
  learner.act(observation, mask, 1, greedy, {&action, 1}, {&log_prob, 1}, {&value, 1});
  return action;
}

Chooser learned_chooser(Policy& learner, Agent agent, bool greedy) {
  return [&learner, agent, greedy](const AssemblyGame& g, AssemblyAction) {
    return action_at(decide(learner, g.observation(agent), g.mask(agent), greedy), g.layout().n);
  };
}

static AssemblyTask with_budget(AssemblyTask task, const HumanBudget& budget) {
  task.human = budget;
  return task;
}

WorstCase learned_worst_case(TrainedRun& run, const HumanBudget& budget, int64_t max_states, int threads) {
  WorstCase w;
  // The robot as it decides when it plays (one state at a time; batches only where a row's
  // answer cannot differ): the certificate is of the policy that is deployed.
  const ObservedPolicy policy = learned_policy(*run.robot);
  std::vector<std::unique_ptr<Policy>> copies;
  std::vector<Policy*> askers = {run.robot.get()};
  for (int t = 1; t < threads; ++t) askers.push_back(copies.emplace_back(run.robot->copy()).get());
  const ObservedPolicies batched = learned_policies_as_played(askers);
  SolveRequest request;
  request.objective = Objective::worst_case;
  request.budget = budget;
  request.policy = &policy;
  request.policies = &batched;
  request.max_states = max_states;
  request.bound_past_limit = true;
  const AssemblyTask task = with_budget(assembly_task(run), budget);
  ExactSolver solver(task, request);
  const SolveResult r = solver.solve();
  w.states = r.states;
  w.seconds = r.seconds;
  if (!r.exact) {
    w.why_not = r.why_not;
    if (r.upper > 0 && r.upper < kUnbounded) w.at_most = r.upper;
    return w;
  }
  if (r.value == kUnbounded) {
    w.unbounded = true;
    w.why_not = "a human within the budgets can keep this robot from ever finishing";
    return w;
  }
  w.value = r.value;
  w.episode = play(task, learned_chooser(*run.robot, Agent::robot, true), solver_human(solver));
  return w;
}

Chooser scripted_chooser(const std::string& spec, const AssemblyTask& task, uint64_t seed, const std::string& source) {
  std::shared_ptr<const ScriptedHuman> h;
  try {
    h = make_scripted_human(spec, task);
  } catch (const std::invalid_argument& e) {
    throw InputError({source, 0, 0}, e.what(), std::string("one of trained, worst-case, ") + kScriptedHumanNames);
  }
  auto rng = std::make_shared<SplitMix64>(seed);
  return [h, rng](const AssemblyGame& g, AssemblyAction robot_now) {
    return h->act({g.layout(), g.state(), g.view(), g.mask(Agent::human), robot_now}, *rng);
  };
}

std::string learned_worst_text(const Certificate& c) {
  const WorstCase& w = c.learned_worst;
  if (w.value) return std::to_string(*w.value);
  if (w.unbounded) return "unbounded";
  std::vector<std::string> known;
  if (c.learned_cut_off_at) known.push_back(fmt::format("did not finish ({}: cut off at {})", c.learned_cut_off_by, *c.learned_cut_off_at));
  else if (c.learned_worst_found) known.push_back(fmt::format(">= {} ({})", *c.learned_worst_found, c.learned_worst_found_by));
  if (w.at_most) known.push_back(fmt::format("<= {} (bound)", *w.at_most));
  std::string text;
  for (const std::string& k : known) text += (text.empty() ? "" : ", ") + k;
  return text.empty() ? "?" : text;
}

WorstFound worst_found(const AssemblyTask& task, const Chooser& robot, const std::vector<NamedChooser>& humans) {
  WorstFound w;
  for (const auto& h : humans)
    for (int e = 0; e < h.episodes; ++e) {
      const PlayedEpisode p = play(task, robot, h.choose);
      if (p.end.terminated && (!w.value || p.end.t > *w.value)) w.value = p.end.t, w.by = h.name;
      if (!p.end.terminated && !w.cut_off_at) w.cut_off_at = p.end.t, w.cut_off_by = h.name;
    }
  return w;
}

namespace {

// A human model by name, as a chooser.
Chooser human_chooser(TrainedRun& run, const std::string& spec, uint64_t seed, bool greedy, const std::string& source) {
  if (spec == "trained") {
    if (!run.human)
      throw InputError({source, 0, 0}, "this run has no trained human", "expected an adversarial run, or another model");
    return learned_chooser(*run.human, Agent::human, greedy);
  }
  return scripted_chooser(spec, assembly_task(run), seed, source);
}

// What a played episode used of the human's budgets.
void count_budget(const PlayedEpisode& e, int& mistakes, int& delay) {
  mistakes = delay = 0;
  for (const AssemblyRecord& r : e.records) {
    if (r.agent != Agent::human) continue;
    mistakes += r.event == AssemblyEvent::mistake;
    delay += r.event == AssemblyEvent::delay;
  }
}

}  // namespace

AssemblyEvaluation evaluate_assembly(TrainedRun& run, const std::string& spec_given, int episodes, bool greedy, uint64_t seed,
                                     int64_t max_states, const std::string& source, int threads) {
  const std::string spec = !spec_given.empty() ? spec_given : run.human ? "trained" : "cooperative";
  AssemblyEvaluation ev;
  ev.human = spec;
  double total = 0, mistakes = 0, delay = 0;
  auto tally = [&](const PlayedEpisode& played) {
    if (ev.episodes++ == 0) ev.first = played;
    int m = 0, d = 0;
    count_budget(played, m, d);
    mistakes += m;
    delay += d;
    if (!played.end.terminated) return;
    const int t = played.end.t;
    ev.best = ev.completed ? std::min(ev.best, t) : t;
    ev.worst = ev.completed ? std::max(ev.worst, t) : t;
    ++ev.completed;
    total += t;
  };
  if (spec == "worst-case") {
    // One episode: the robot is played greedily and the human's best response is exact.
    ev.worst_case = learned_worst_case(run, assembly_task(run).human, max_states, threads);
    if (!ev.worst_case->value) return ev;
    tally(ev.worst_case->episode);
  } else {
    const Chooser robot = learned_chooser(*run.robot, Agent::robot, greedy);
    const Chooser human = human_chooser(run, spec, seed, greedy, source);
    for (int e = 0; e < episodes; ++e) tally(play(assembly_task(run), robot, human));
  }
  ev.mean_makespan = ev.completed ? total / ev.completed : 0;
  ev.mean_mistakes = mistakes / ev.episodes;
  ev.mean_delay = delay / ev.episodes;
  return ev;
}

Certificate certify(TrainedRun& run, const ValueOptions& options) { return certify(run, compute_values(assembly_task(run), options), options); }

Certificate certify(TrainedRun& run, const AssemblyValues& values, const ValueOptions& options) {
  Certificate c;
  c.values = values;
  const AssemblyTask task = with_budget(assembly_task(run), options.budget);
  const Chooser robot = learned_chooser(*run.robot, Agent::robot, true);
  const PlayedEpisode nominal = play(task, robot, scripted_chooser("cooperative", task, 1, "certify"));
  c.learned_nominal = nominal.end.t;
  c.learned_nominal_complete = nominal.end.terminated;
  c.learned_worst = learned_worst_case(run, options.budget, options.max_states, options.threads);
  if (!c.learned_worst.value && !c.learned_worst.unbounded) {
    // Past the solver: the worst the other humans find is a lower bound on T_worst.
    std::vector<NamedChooser> humans;
    if (run.human) humans.push_back({"trained", learned_chooser(*run.human, Agent::human, true), 1});
    for (const char* m : {"random", "sloppy", "slow"}) humans.push_back({m, scripted_chooser(m, task, 1, "certify"), 20});
    const WorstFound w = worst_found(task, robot, humans);
    if (!w.cut_off_at) c.learned_worst_found = w.value;  // a figure of finished episodes would hide it
    c.learned_worst_found_by = w.by;
    c.learned_cut_off_at = w.cut_off_at;
    c.learned_cut_off_by = w.cut_off_by;
  }
  return c;
}

}  // namespace rarl

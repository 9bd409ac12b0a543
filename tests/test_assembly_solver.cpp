// Exact values: hand-computed figures on tiny tasks, the brute force of the plain reference
// (one time unit at a time, no memoised jumps, no pruning) on every rule setting, the order
// T_nom <= T_rob(0,0) <= T_rob(K,D) <= T_worst(baseline), and plans played through the game.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <ostream>
#include <random>
#include <sstream>
#include <type_traits>
#include <utility>

#include "assembly_reference.hpp"
#include "assembly_tasks.hpp"
#include "assembly_values.hpp"
#include "kinds/assembly/assembly_eval.hpp"
#include "kinds/assembly/learned_robot.hpp"
#include "kinds/assembly/assembly_humans.hpp"
#include "kinds/assembly/product_import.hpp"
#include "kinds/assembly/solve/baselines.hpp"
#include "kinds/assembly/solve/bounds.hpp"
#include "kinds/assembly/solve/plan.hpp"
#include "kinds/assembly/solve/values.hpp"
#include "util/deep_stack.hpp"

namespace rarl {
namespace {

using testing::assembly_from;
using testing::with_budget;

using testing::nominal;
using testing::robust;
using testing::worst;

// A chain a -> b -> c; the robot takes 2 per operation, the human 3.
const char* kChain = R"(
kind: assembly
name: chain
operations:
  - {id: a, robot: 2, human: 3}
  - {id: b, after: [a], robot: 2, human: 3}
  - {id: c, after: [b], robot: 2, human: 3}
)";

TEST(AssemblySolver, AChain) {
  const AssemblyTask t = assembly_from(kChain);
  EXPECT_EQ(nominal(t), 6);  // the robot alone: the human is slower and a chain cannot be shared
  // d = 0: the human must take what is open. It starts a at t = 0 (no hold can stop that), so
  // a ends at 3; the robot holds b at t = 2, which blocks the human at t = 3, and does b itself
  // (3..5); the human must then start c at t = 5, ending at 8.
  EXPECT_EQ(robust(t, 0, 0), 8);
}

TEST(AssemblySolver, HoldLowersTheRobustMakespan) {
  // The chain without holds: the human takes every operation, 3 + 3 + 3.
  EXPECT_EQ(robust(assembly_from(kChain, {{"rules.robot_hold", "false"}}), 0, 0), 9);
  EXPECT_EQ(robust(assembly_from(kChain), 0, 0), 8);
  // The critical-path robot never holds: its worst case is the human taking everything, 9. The
  // cooperative human, deciding first at every instant both are free and never idle while work
  // is open, takes each operation as it opens too: 9 as well.
  const AssemblyTask chain = assembly_from(kChain);
  EXPECT_EQ(worst(chain, critical_path_rule(chain), 0, 0), 9);
  EXPECT_EQ(cooperative_makespan(chain, critical_path_rule(chain)), 9);
}

// Where the robust robot's best move is to wait for the human's long work, it names the await
// (the same play, in one decision instead of 999), under either tie-break; a hold at the unit
// before the human decides is still its own move.
TEST(AssemblySolver, TheRobustRobotAwaitsWhereItWouldWait) {
  const AssemblyTask t = assembly_from(R"(
kind: assembly
name: long
rules: {max_time: 5000}
human: {mistakes: 1, delay: 0}
operations:
  - {id: a, human: 1000}
  - {id: b, after: [a], robot: 5, human: 5}
  - {id: c, after: [b], robot: 5, human: 5}
)");
  SolveRequest r;
  r.budget = t.human;
  ExactSolver solver(t, r);
  ASSERT_TRUE(solver.solve().exact);
  AssemblyGame g(t);
  g.step({}, {Verb::start, t.find("a")});
  for (auto ties : {ExactSolver::RobustTies::first, ExactSolver::RobustTies::fastest})
    EXPECT_EQ(solver.best_robot(g, ties), (AssemblyAction{Verb::await, -1}));
  g.step({Verb::await, -1}, {});
  ASSERT_EQ(g.state().t, 999);
  // Now the hold of c keeps the human from erring on it at 1000; nothing is left to await.
  EXPECT_EQ(solver.best_robot(g), (AssemblyAction{Verb::hold, t.find("c")}));
}

TEST(AssemblySolver, TwoIndependentOperations) {
  const AssemblyTask t = assembly_from(R"(
kind: assembly
name: pair
operations:
  - {id: x, robot: 3, human: 3}
  - {id: y, robot: 3, human: 3}
)");
  EXPECT_EQ(nominal(t), 3);
  EXPECT_EQ(robust(t, 0, 0), 3);  // the human must start one at once; the robot takes the other
  EXPECT_EQ(robust(t, 2, 0), 3);  // nothing comes before anything: no start can be a mistake
  // One unit of delay: the human waits at t = 0, the robot starts x, and the human must start
  // y at t = 1 (the robot is busy and cannot hold it): 1 + 3.
  EXPECT_EQ(robust(t, 0, 1), 4);
}

TEST(AssemblySolver, AnOperationOnlyOneAgentCanDo) {
  const AssemblyTask human_only = assembly_from("kind: assembly\nname: h\noperations: [{id: z, human: 4}]\n");
  EXPECT_EQ(nominal(human_only), 4);
  EXPECT_EQ(robust(human_only, 0, 0), 4);
  EXPECT_EQ(robust(human_only, 0, 2), 6);  // the human dawdles its whole delay budget first
  EXPECT_EQ(robust(human_only, 3, 2), 6);  // and no start of a lone operation is a mistake
  const AssemblyTask robot_only = assembly_from("kind: assembly\nname: r\noperations: [{id: z, robot: 4}]\n");
  EXPECT_EQ(robust(robot_only, 2, 5), 4);  // the human cannot touch it
}

// B is critical and opens only when the human has done A; C is the robot's, or very slow work.
const char* kIdle = R"(
kind: assembly
name: idle
operations:
  - {id: A, human: 1}
  - {id: B, after: [A], robot: 5}
  - {id: C, robot: 6, human: 20}
  - {id: D, after: [B], human: 5}
)";

TEST(AssemblySolver, IdlingOnPurposeIsOptimal) {
  // At t = 0 the robot could start C, but it should wait one unit for B, the critical one:
  // robot B 1..6, C 6..12; human A 0..1, D 6..11 -> 12. Starting C at once gives 16, which is
  // what the never-idle critical-path rule does.
  const AssemblyTask t = assembly_from(kIdle);
  EXPECT_EQ(nominal(t), 12);
  EXPECT_EQ(cooperative_makespan(t, critical_path_rule(t)), 16);
}

TEST(AssemblySolver, AMistakeCostsItsDurationPlusItsRework) {
  // Only the human can work. With one mistake it starts b before a (t = 0..3), must rework it
  // (3..5), then does a and b: T_nom + 3 + 2.
  const AssemblyTask t = assembly_from(R"(
kind: assembly
name: mistake
operations:
  - {id: a, human: 2}
  - {id: b, after: [a], human: 3, rework: 2}
)");
  EXPECT_EQ(nominal(t), 5);
  EXPECT_EQ(robust(t, 0, 0), 5);
  EXPECT_EQ(robust(t, 1, 0), 5 + 3 + 2);
}

TEST(AssemblySolver, TheFreeChoiceAmongCorrectWorkIsADisturbance) {
  // With d = 0 the human must work, but it picks what: C takes it 20 units.
  const AssemblyTask t = assembly_from(kIdle);
  EXPECT_EQ(robust(t, 0, 0), 20 + 1 + 5 + 5);
}

// The brute force agrees with the solver on every small task and rule setting.
struct BruteCase {
  std::string name;
  AssemblyTask task;
  int k, d;
};

void PrintTo(const BruteCase& c, std::ostream* os) { *os << c.name; }

AssemblyTask random_task(uint64_t seed) {
  std::mt19937_64 rng(seed);
  GeneratorSettings g;
  g.ops = 3 + static_cast<int>(rng() % 2);
  g.order_strength = (rng() % 4) * 0.25;
  g.max_time = 3;
  g.seed = seed;
  AgentAssignment who;
  who.human_only = 0.25 * (rng() % 2);
  who.robot_only = 0.25 * (rng() % 2);
  who.robot_factor = (rng() % 2) ? 1.0 : 0.5;
  who.seed = seed;
  AssemblyTask t = to_assembly(generate_product(g), who);
  t.operations[rng() % t.size()].rework = 1 + static_cast<int>(rng() % 3);
  return t;
}

std::vector<BruteCase> brute_cases() {
  std::vector<std::pair<std::string, AssemblyTask>> tasks = {
      {"chain", assembly_from(kChain)}, {"diamond", assembly_from(testing::kDiamond)},
      {"gearbox", assembly_from(testing::kGearboxAssembly)}};
  for (uint64_t seed = 1; seed <= 6; ++seed) tasks.push_back({"random" + std::to_string(seed), random_task(seed)});
  std::vector<BruteCase> out;
  for (const auto& [name, task] : tasks)
    for (const char* turns : {"alternating", "simultaneous"})
      for (bool hold : {true, false})
        for (auto [k, d] : {std::pair{0, 0}, {1, 0}, {0, 2}, {1, 1}, {2, 1}}) {
          AssemblyTask t = task;
          t.rules.turns = std::string(turns) == "alternating" ? Turns::alternating : Turns::simultaneous;
          t.rules.robot_hold = hold;
          t.human = {k, d};
          out.push_back({name + "_" + turns + (hold ? "_hold" : "_nohold") + "_K" + std::to_string(k) + "_D" + std::to_string(d), t, k, d});
        }
  return out;
}

int horizon_of(const AssemblyTask& t) {
  int h = t.human.delay + 4;
  for (const auto& op : t.operations)
    h += (t.human.mistakes + 1) * (std::max(op.duration.robot, op.duration.human) + std::max(op.rework_time(Agent::robot), op.rework_time(Agent::human)));
  return h;
}

// A priority rule that reads only what a learned robot sees: the open-to-me features of the
// observation (which must agree with the mask) and the mask itself.
int worst_of_observed(const AssemblyTask& t, const PriorityRule& rule, int k, int d) {
  const int n = t.size();
  const ObservedPolicy policy = [&](std::span<const float> obs, std::span<const uint8_t> mask) {
    int32_t best = 0, best_rank = INT_MAX;
    for (int x = 0; x < n; ++x) {
      const bool open = obs[static_cast<size_t>(x) * kOpFeatures + kOpOpenToMe] > 0.5f;
      const int32_t start = action_index({Verb::start, x}, n), rework = action_index({Verb::rework, x}, n);
      const bool legal = mask[start] || mask[rework];
      EXPECT_EQ(open, legal) << "operation " << x;
      if (open && rule.rank[x] < best_rank) best_rank = rule.rank[x], best = mask[start] ? start : rework;
    }
    return best;
  };
  SolveRequest r;
  r.objective = Objective::worst_case;
  r.budget = {k, d};
  r.policy = &policy;
  ExactSolver solver(t, r);
  const SolveResult result = solver.solve();
  EXPECT_TRUE(result.exact);
  return result.value;
}

class AssemblyBruteForce : public ::testing::TestWithParam<BruteCase> {};

TEST_P(AssemblyBruteForce, SolverEqualsTheReference) {
  const BruteCase& c = GetParam();
  const int h = horizon_of(c.task);
  reference::Game start(c.task);

  reference::BruteForce nom(c.task, reference::Goal::nominal, h);
  const int t_nom = nominal(c.task);
  ASSERT_LT(t_nom, h);
  EXPECT_EQ(t_nom, nom.value(start));

  reference::BruteForce rob(c.task, reference::Goal::robust, h);
  const int t_rob = robust(c.task, c.k, c.d);
  ASSERT_LT(t_rob, h) << "the horizon is too short for this case";
  EXPECT_EQ(t_rob, rob.value(start));

  const PriorityRule rule = critical_path_rule(c.task);
  reference::BruteForce wc(c.task, reference::Goal::worst, h, rule.rank);
  const int t_worst = worst(c.task, rule, c.k, c.d);
  ASSERT_LT(t_worst, h);
  EXPECT_EQ(t_worst, wc.value(start));

  EXPECT_LE(t_nom, t_rob);
  EXPECT_LE(t_rob, t_worst);

  // Under the shield (the robot's stalling moves left out), the same T_rob under alternating
  // turns, at most one unit more under simultaneous ones (WhatTheShieldCosts).
  {
    SolveRequest r;
    r.budget = {c.k, c.d};
    r.shield = true;
    const int shielded = ExactSolver(c.task, r).solve().value;
    if (c.task.rules.turns == Turns::alternating) EXPECT_EQ(shielded, t_rob);
    else EXPECT_LE(shielded, t_rob + 1);
  }

  // The root value alone, by threshold search between T_nom and the rule's worst case.
  {
    SolveRequest r;
    r.budget = {c.k, c.d};
    if (t_worst < kUnbounded) {
      EXPECT_EQ(ExactSolver(c.task, r).root_value_between(t_nom, t_worst).value, t_rob);
    }
  }

  // The robust-then-fast robot: the brute force's pair, and played through the game with the
  // cooperative human it ends at its makespan, never after the plain robust robot.
  {
    SolveRequest r;
    r.budget = {c.k, c.d};
    ExactSolver solver(c.task, r);
    const SolveResult res = solver.solve();
    ASSERT_TRUE(res.fastest_cooperative.has_value());
    reference::LexBruteForce lex(c.task, cooperative_human_rule(c.task).rank, h);
    const auto [lex_worst, lex_cooperative] = lex.value(start);
    EXPECT_EQ(lex_worst, t_rob);
    EXPECT_EQ(*res.fastest_cooperative, lex_cooperative);
    const Chooser coop = rule_chooser(cooperative_human_rule(c.task), Agent::human);
    const PlayedEpisode fast = play(c.task, solver_robot(solver, ExactSolver::RobustTies::fastest), coop);
    EXPECT_EQ(fast.end.t, *res.fastest_cooperative);
    EXPECT_LE(fast.end.t, play(c.task, solver_robot(solver), coop).end.t);
    EXPECT_LE(fast.end.t, t_rob);
  }

  // The same rule seen through the robot's observation and mask, as a learned policy is asked:
  // the solver builds the observation from its own state, and the value must not move.
  EXPECT_EQ(worst_of_observed(c.task, rule, c.k, c.d), t_worst);
}

INSTANTIATE_TEST_SUITE_P(SmallTasks, AssemblyBruteForce, ::testing::ValuesIn(brute_cases()),
                         [](const ::testing::TestParamInfo<BruteCase>& info) { return info.param.name; });

TEST(AssemblySolver, RobustMakespanGrowsWithTheBudgets) {
  for (const char* text : {testing::kGearboxAssembly, testing::kTwoChains, kChain}) {
    const AssemblyTask t = assembly_from(text);
    const int t_nom = nominal(t);
    int previous_k = 0;
    for (int k = 0; k <= 2; ++k) {
      int previous_d = 0;
      for (int d = 0; d <= 3; ++d) {
        const int v = robust(t, k, d);
        EXPECT_GE(v, t_nom) << t.name << " K=" << k << " D=" << d;
        EXPECT_GE(v, previous_d) << t.name << " K=" << k << " D=" << d;  // non-decreasing in D
        if (d == 0) {
          EXPECT_GE(v, previous_k) << t.name << " K=" << k;  // non-decreasing in K
          previous_k = v;
        }
        previous_d = v;
      }
    }
  }
}

// Played through the game, the solver's robot against the solver's worst human ends exactly
// at T_rob; the nominal plan ends at T_nom; a baseline against its worst human at T_worst.
TEST(AssemblySolver, PlansPlayedThroughTheGameEndAtTheirValues) {
  for (const char* turns : {"alternating", "simultaneous"}) {
    const AssemblyTask t = with_budget(testing::kGearboxAssembly, 1, 2, turns);
    SolveRequest rob;
    rob.budget = t.human;
    ExactSolver robust_solver(t, rob);
    const int t_rob = robust_solver.solve().value;
    const PlayedEpisode line = play(t, solver_robot(robust_solver), solver_human(robust_solver));
    EXPECT_TRUE(line.end.terminated);
    EXPECT_EQ(line.end.t, t_rob) << turns;
    EXPECT_EQ(line.schedule.end_time, t_rob);

    SolveRequest nom;
    nom.objective = Objective::nominal;
    ExactSolver nominal_solver(t, nom);
    const int t_nom = nominal_solver.solve().value;
    const PlayedEpisode plan = play(planning_task(t), solver_robot(nominal_solver), solver_human(nominal_solver));
    EXPECT_EQ(plan.end.t, t_nom) << turns;

    const PriorityRule rule = critical_path_rule(t);
    SolveRequest wc;
    wc.objective = Objective::worst_case;
    wc.budget = t.human;
    wc.robot = &rule;
    ExactSolver worst_solver(t, wc);
    const int t_worst = worst_solver.solve().value;
    const PlayedEpisode against = play(t, rule_chooser(rule, Agent::robot), solver_human(worst_solver));
    EXPECT_EQ(against.end.t, t_worst) << turns;
    // Any other human does no worse for the robot than the worst one.
    const PlayedEpisode cooperative = play(t, rule_chooser(rule, Agent::robot), rule_chooser(rule, Agent::human));
    EXPECT_LE(cooperative.end.t, t_worst);
  }
}

// An agent taking any legal action, uniformly.
Chooser random_legal(Agent agent, std::mt19937_64& rng) {
  return [agent, &rng](const AssemblyGame& g, AssemblyAction) {
    std::vector<int> legal;
    const auto mask = g.mask(agent);
    for (int i = 0; i < g.layout().num_actions; ++i)
      if (mask[i]) legal.push_back(i);
    return action_at(legal[rng() % legal.size()], g.layout().n);
  };
}

// The guarantee itself: against any human within the budgets (here: random ones, and the
// cooperative one), the robust robot finishes by T_rob.
TEST(AssemblySolver, TheRobustRobotFinishesByTRobAgainstAnyHuman) {
  std::mt19937_64 rng(11);
  for (const char* text : {testing::kGearboxAssembly, testing::kDiamond, testing::kTwoChains})
    for (const char* turns : {"alternating", "simultaneous"})
      for (auto [k, d] : {std::pair{0, 0}, std::pair{1, 2}}) {
        const AssemblyTask t = with_budget(text, k, d, turns);
        SolveRequest r;
        r.budget = t.human;
        ExactSolver solver(t, r);
        const int t_rob = solver.solve().value;
        const Chooser random_human = random_legal(Agent::human, rng);
        for (int episode = 0; episode < 30; ++episode) {
          const PlayedEpisode e = play(t, solver_robot(solver), random_human);
          ASSERT_TRUE(e.end.terminated);
          EXPECT_LE(e.end.t, t_rob) << t.name << " " << turns << " K=" << k << " D=" << d;
        }
        const PlayedEpisode cooperative = play(t, solver_robot(solver), rule_chooser(cooperative_human_rule(t), Agent::human));
        EXPECT_TRUE(cooperative.end.terminated);
        EXPECT_LE(cooperative.end.t, t_rob);
      }
}

// Past the exact programme a robot's worst case is looked for by playing humans against it. A
// robot that does not finish against one of them is said so (the episode cut off at max_time),
// where only the finished episodes used to count, giving an "at least" figure of the others.
TEST(AssemblySolver, AnEpisodeCutOffAtMaxTimeIsReportedAsNotFinished) {
  AssemblyTask t = assembly_from(testing::kGearboxAssembly);
  t.rules.max_time = 60;
  const Chooser cooperative = rule_chooser(cooperative_human_rule(t), Agent::human);
  const Chooser idle_robot = [](const AssemblyGame&, AssemblyAction) { return AssemblyAction{}; };  // only it can do the shaft
  const std::vector<NamedChooser> humans{{"cooperative", cooperative, 1}};
  const WorstFound stalled = worst_found(t, idle_robot, humans);
  EXPECT_FALSE(stalled.value.has_value());
  ASSERT_TRUE(stalled.cut_off_at.has_value());
  EXPECT_EQ(*stalled.cut_off_at, 60);
  EXPECT_EQ(stalled.cut_off_by, "cooperative");
  const WorstFound working = worst_found(t, rule_chooser(critical_path_rule(t), Agent::robot), humans);
  EXPECT_FALSE(working.cut_off_at.has_value());
  ASSERT_TRUE(working.value.has_value());
  EXPECT_EQ(*working.value, cooperative_makespan(t, critical_path_rule(t)));
}

TEST(AssemblySolver, ReportsWhenTheStateLimitIsReached) {
  SolveRequest r;
  r.budget = {1, 2};
  r.max_states = 10;
  const AssemblyTask t = assembly_from(testing::kGearboxAssembly);
  ExactSolver solver(t, r);
  const SolveResult res = solver.solve();
  EXPECT_FALSE(res.exact);
  EXPECT_NE(res.why_not.find("more than 10 states"), std::string::npos) << res.why_not;
  // A stopped search leaves no usable table: asked again, the solver says the same, and it
  // refuses to advise a game rather than answer from half-computed states.
  const SolveResult again = solver.solve();
  EXPECT_FALSE(again.exact);
  EXPECT_EQ(again.why_not, res.why_not);
  EXPECT_THROW(solver.best_robot(AssemblyGame(t)), std::runtime_error);
}

// A random task of 4 to 7 operations under any rule setting (turns, holds, who can do what,
// a rework time), for the checks of one search against another on hundreds of tasks.
AssemblyTask random_rules_task(std::mt19937_64& rng, uint64_t seed) {
  GeneratorSettings g;
  g.ops = 4 + static_cast<int>(rng() % 4);
  g.order_strength = 0.15 * static_cast<double>(rng() % 5);
  g.max_time = 2 + static_cast<int>(rng() % 4);
  g.seed = seed;
  AgentAssignment who;
  who.human_only = 0.2 * (rng() % 2);
  who.robot_only = 0.2 * (rng() % 2);
  who.robot_factor = std::array{0.5, 1.0, 1.5}[rng() % 3];
  who.turns = rng() % 2 ? Turns::simultaneous : Turns::alternating;
  who.seed = seed;
  AssemblyTask t = to_assembly(generate_product(g), who);
  t.rules.robot_hold = rng() % 3 != 0;
  t.operations[rng() % t.size()].rework = 1 + static_cast<int>(rng() % 3);
  return t;
}

// The same with a budget of K <= 1 mistakes and 1 <= D <= 2 delay units.
AssemblyTask random_budgeted_task(std::mt19937_64& rng, uint64_t seed) {
  AssemblyTask t = random_rules_task(rng, seed);
  t.human = {static_cast<int>(rng() % 2), 1 + static_cast<int>(rng() % 2)};
  return t;
}

// The rest of an episode from `g`: each side's choices from its chooser.
int finished_at(AssemblyGame g, const Chooser& robot, const Chooser& human) {
  while (!g.over()) {
    const AssemblyAction r = g.decides(Agent::robot) ? robot(g, {}) : AssemblyAction{};
    g.step(r, g.decides(Agent::human) ? human(g, r) : AssemblyAction{});
  }
  return g.state().t;
}

// The guided teacher's move: the critical-path rule's, replaced by the exact robot's only where
// the rule's would lose the worst case from that state. Against the worst-case human it ends at
// exactly T_rob on random tasks (both turn rules, holds, reworks), many of them tasks where the
// rule alone does worse; and where it departs from the rule, the rule's move (then the robust
// robot) against the worst-case human ends later than the state's value: it departs only there.
TEST(AssemblySolver, TheRuleCorrectedWhereItWouldLoseTheGuaranteeStillGuaranteesTRob) {
  std::mt19937_64 rng(5);
  int rule_worse = 0, tasks = 0, corrections = 0;
  for (uint64_t seed = 1; seed <= 150; ++seed) {
    const AssemblyTask t = random_budgeted_task(rng, seed);
    SolveRequest r;
    r.budget = t.human;
    ExactSolver solver(t, r);
    const SolveResult v = solver.solve();
    if (!v.exact) continue;
    const PriorityRule rule = critical_path_rule(t);
    const Chooser worst_human = solver_human(solver);
    const Chooser guided = [&](const AssemblyGame& g, AssemblyAction) {
      const AssemblyAction mine = priority_action({g.layout(), g.state(), g.view(), g.mask(Agent::robot), {}}, rule.rank);
      const AssemblyAction a = solver.robust_or(g.state(), g.view(), mine);
      if (a != mine) {
        ++corrections;
        bool first = true;
        const Chooser rule_first = [&](const AssemblyGame& h, AssemblyAction) {
          if (!std::exchange(first, false)) return solver.best_robot(h);
          return mine;
        };
        EXPECT_GT(finished_at(g, rule_first, worst_human), solver.value_of(g)) << seed;
      }
      return a;
    };
    const PlayedEpisode e = play(t, guided, worst_human);
    ASSERT_TRUE(e.end.terminated) << seed;
    EXPECT_EQ(e.end.t, v.value) << seed;
    rule_worse += worst(t, rule, t.human.mistakes, t.human.delay) > v.value;
    ++tasks;
  }
  EXPECT_GT(tasks, 100);
  EXPECT_GT(rule_worse, 10) << "too few tasks where the rule needs correcting";
  EXPECT_GT(corrections, 10);
}

// The rule with lookahead (SolveRequest::lookahead): at each decision the move whose worst case,
// with the robot of one step less after it, is least. On random tasks of every rule setting its
// worst case lies between T_rob and the rule's, each step of lookahead no worse than the one
// before, and better than the rule on many; played through the game, its moves against the worst
// human of its own search end exactly at that worst case, and random humans never past it.
TEST(AssemblySolver, TheRuleWithLookaheadIsNoWorseThanTheRuleAndEndsAtItsWorstCase) {
  std::mt19937_64 rng(17);
  int better = 0, better_again = 0;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const AssemblyTask t = random_budgeted_task(rng, seed);
    SolveRequest robust;
    robust.budget = t.human;
    const SolveResult t_rob = ExactSolver(t, robust).solve();
    ASSERT_TRUE(t_rob.exact) << t_rob.why_not;
    const PriorityRule rule = critical_path_rule(t);
    SolveRequest r;
    r.objective = Objective::worst_case;
    r.budget = t.human;
    r.robot = &rule;
    int worst[3];
    for (int steps = 0; steps <= 2; ++steps) {
      r.lookahead = steps;
      const SolveResult w = ExactSolver(t, r).solve();
      ASSERT_TRUE(w.exact) << w.why_not;
      worst[steps] = w.value;
    }
    const std::string where = "seed " + std::to_string(seed);
    EXPECT_LE(t_rob.value, worst[2]) << where;
    EXPECT_LE(worst[2], worst[1]) << where;
    EXPECT_LE(worst[1], worst[0]) << where;
    better += worst[1] < worst[0];
    better_again += worst[2] < worst[1];
    r.lookahead = 1;
    ExactSolver looking(t, r);
    const Chooser robot = [&](const AssemblyGame& g, AssemblyAction) { return looking.fixed_robot(g); };
    const PlayedEpisode against = play(t, robot, solver_human(looking));
    ASSERT_TRUE(against.end.terminated) << where;
    EXPECT_EQ(against.end.t, worst[1]) << where;
    const Chooser random_human = random_legal(Agent::human, rng);
    for (int episode = 0; episode < 5; ++episode) {
      const PlayedEpisode e = play(t, robot, random_human);
      ASSERT_TRUE(e.end.terminated) << where;
      EXPECT_LE(e.end.t, worst[1]) << where;
    }
  }
  EXPECT_GT(better, 50);        // measured: 74 of 200
  EXPECT_GT(better_again, 20);  // 36
}

// Under simultaneous turns both agents choose at once. The nominal search orders the two choices
// of an instant as it likes; played through the game, its human must answer the robot's choice
// of the same instant. Here the robot starts a (2 units) and the human, answering, starts b
// (4): T_nom = 4. A human choosing as if the robot had not chosen also picks a, loses it to the
// robot, and starts b one unit late: 5.
TEST(AssemblySolver, TheNominalPlanAnswersTheRobotOfTheSameInstant) {
  const AssemblyTask t = assembly_from(R"(
kind: assembly
name: two-at-once
operations:
  - {id: a, robot: 2, human: 4}
  - {id: b, robot: 3, human: 4}
rules: {turns: simultaneous}
)");
  SolveRequest nom;
  nom.objective = Objective::nominal;
  ExactSolver solver(t, nom);
  EXPECT_EQ(solver.solve().value, 4);
  const PlayedEpisode plan = play(planning_task(t), solver_robot(solver), solver_human(solver));
  EXPECT_EQ(plan.end.t, 4);
}

// The nominal plan `assembly solve` prints (and the nominal-plan baseline ranks by) ends at
// T_nom, under both turn rules, on hundreds of random tasks: through the exact programme, and
// through the list schedule where the bounds meet.
TEST(AssemblySolver, TheNominalPlanEndsAtTNomUnderBothTurnRules) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 150; ++seed) {
    std::mt19937_64 rng(seed);
    const AssemblyTask task = random_rules_task(rng, seed);
    for (Turns turns : {Turns::alternating, Turns::simultaneous}) {
      AssemblyTask t = task;
      t.rules.turns = turns;
      SolveRequest nom;
      nom.objective = Objective::nominal;
      ExactSolver solver(t, nom);
      const int t_nom = solver.solve().value;
      const PlayedEpisode plan = play(planning_task(t), solver_robot(solver), solver_human(solver));
      EXPECT_EQ(plan.end.t, t_nom) << "seed " << seed << (turns == Turns::simultaneous ? " simultaneous" : " alternating");
      Schedule printed;
      const ValueBounds v = nominal_makespan(t, ValueOptions{}, printed);
      ASSERT_TRUE(v.exact());
      EXPECT_EQ(*v.value, t_nom);
      EXPECT_EQ(printed.end_time, t_nom) << "seed " << seed;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 300);
}

// The threshold search's T_rob equals the full programme's on hundreds of random tasks of
// 4 to 7 operations, every rule setting, searched between T_nom and the critical-path rule's
// worst case, with fewer states; and with too few, the interval it proved holds T_rob. With
// half the states its questions need, every search still ends exact (its cache gives up the
// entries cheapest to prove again and goes on); stopped by a sixteenth of them, those that
// stop have narrowed the end their easier questions move toward.
TEST(AssemblySolver, TheThresholdSearchEqualsTheFullProgramme) {
  int checked = 0, stopped = 0, exact_at_half = 0;
  int raised[2] = {0, 0}, lowered[2] = {0, 0};  // at a sixteenth, easier questions toward [upper, lower]
  int64_t full_states = 0, threshold_states = 0;
  for (uint64_t seed = 1; seed <= 240; ++seed) {
    std::mt19937_64 rng(seed * 7919);
    const AssemblyTask t = random_rules_task(rng, seed);
    const HumanBudget budget{static_cast<int>(rng() % 3), static_cast<int>(rng() % 4)};
    SolveRequest r;
    r.budget = budget;
    ExactSolver full(t, r);
    const SolveResult exact = full.solve();
    ASSERT_TRUE(exact.exact) << exact.why_not;
    const PriorityRule rule = critical_path_rule(t);
    const int upper = worst(t, rule, budget.mistakes, budget.delay);
    if (upper == kUnbounded) continue;
    const SolveResult root = ExactSolver(t, r).root_value_between(nominal(t), upper);
    ASSERT_TRUE(root.exact) << root.why_not;
    EXPECT_EQ(root.value, exact.value) << "seed " << seed;
    using Narrow = ExactSolver::Narrow;
    const std::pair<int64_t, Narrow> stops[] = {
        {root.states / 2, Narrow::upper}, {root.states / 16, Narrow::upper}, {root.states / 16, Narrow::lower}};
    for (const auto& [limit, narrow] : stops) {
      SolveRequest small = r;
      small.max_states = std::max<int64_t>(2, limit);
      const SolveResult part = ExactSolver(t, small).root_value_between(nominal(t), upper, narrow);
      if (part.exact) {
        EXPECT_EQ(part.value, exact.value) << "seed " << seed;
        exact_at_half += limit == root.states / 2;
        continue;
      }
      EXPECT_LE(part.lower, exact.value) << "seed " << seed;
      EXPECT_GE(part.upper, exact.value) << "seed " << seed;
      EXPECT_GE(part.lower, nominal(t));
      EXPECT_LE(part.upper, upper);
      if (limit == root.states / 2) continue;
      const int toward_lower = narrow == Narrow::lower;
      stopped += !toward_lower;
      raised[toward_lower] += part.lower > nominal(t);
      lowered[toward_lower] += part.upper < upper;
    }
    full_states += exact.states;
    threshold_states += root.states;
    ++checked;
  }
  EXPECT_GE(checked, 200);
  EXPECT_LT(threshold_states, full_states);  // measured 214,446 against 773,809
  // Measured: all 240 exact at half the states (139 of 480 searches at a half and three
  // quarters when a full table stopped a question); at a sixteenth, 227 of 240 stop; of those,
  // 13 raise the lower end and 44 lower the upper one with easier questions toward the upper
  // end, 118 and 10 toward the lower end.
  EXPECT_GE(exact_at_half, checked * 9 / 10);
  EXPECT_GT(stopped, 100);
  EXPECT_GT(raised[0], 5) << "the stopped searches' lower bounds are no better than T_nom";
  EXPECT_GT(lowered[0], 25);
  EXPECT_GT(raised[1], raised[0]);
  EXPECT_GT(lowered[0], lowered[1]);
}

// Past the state limit T_rob's interval holds the exact value, with its lower end raised above
// T_nom's by the games with the human restricted to one of its budgets (exact, or the threshold
// search's lower end), on random tasks whose searches are stopped at a fortieth of the
// programme's states (at a third the threshold search ends exact on every one).
TEST(AssemblySolver, TheHumanRestrictedToOneBudgetBoundsTRobFromBelow) {
  int stopped = 0, raised = 0;
  for (uint64_t seed = 1; seed <= 150; ++seed) {
    std::mt19937_64 rng(seed * 6007);
    const AssemblyTask t = random_rules_task(rng, seed);
    const HumanBudget budget{1 + static_cast<int>(rng() % 2), 1 + static_cast<int>(rng() % 3)};
    SolveRequest r;
    r.budget = budget;
    const SolveResult exact = ExactSolver(t, r).solve();
    ASSERT_TRUE(exact.exact) << exact.why_not;
    ValueOptions o;
    o.budget = budget;
    o.max_states = std::max<int64_t>(2, exact.states / 40);
    const AssemblyValues v = compute_values(t, o);
    if (v.robust.method == "dynamic programme") continue;  // (solved within the limit after all)
    EXPECT_LE(v.robust.lower, exact.value) << "seed " << seed;
    if (v.robust.upper) {
      EXPECT_GE(*v.robust.upper, exact.value) << "seed " << seed;
    }
    if (v.robust.exact()) {
      EXPECT_EQ(*v.robust.value, exact.value) << "seed " << seed;
    }
    ++stopped;
    // Raised: above T_nom's lower bound and the threshold search's proven lower end.
    int before = v.nominal.lower;
    if (const size_t at = v.robust.method.find("the threshold search proved ["); at != std::string::npos)
      before = std::max(before, std::stoi(v.robust.method.substr(at + 29)));
    raised += v.robust.method.rfind("threshold search", 0) != 0 && v.robust.lower > before;
  }
  EXPECT_GT(stopped, 50);
  EXPECT_GT(raised, 20) << "the restricted games never raised the lower end";  // measured 87 of 150
}

// Solved past a state limit of one state, a quarter and half of those needed, a worst case that
// bounds what it does not search is never below the exact one, nor unbounded; counts the
// bounded searches, and those within twice the exact value.
struct BoundsPastLimits {
  int bounded = 0, tight = 0;
};
void check_bounds_past_limits(const AssemblyTask& t, SolveRequest r, uint64_t seed, BoundsPastLimits& count) {
  r.bound_past_limit = true;
  const SolveResult exact = ExactSolver(t, r).solve();
  ASSERT_TRUE(exact.exact) << exact.why_not;
  ASSERT_LT(exact.value, kUnbounded) << "seed " << seed;
  for (int64_t limit : {int64_t{1}, exact.states / 4, exact.states / 2}) {
    if (limit < 1 || limit >= exact.states) continue;
    r.max_states = limit;
    const SolveResult b = ExactSolver(t, r).solve();
    ASSERT_FALSE(b.exact) << "seed " << seed;
    EXPECT_GE(b.upper, exact.value) << "seed " << seed << ", limit " << limit;
    EXPECT_LT(b.upper, kUnbounded) << "seed " << seed;
    ++count.bounded;
    count.tight += b.upper < 2 * exact.value;
  }
}

// The per-state lower bound of the threshold search (lower_bound_of) never exceeds the exact
// time to go, at every decision of random episodes (both sides playing any legal move) on
// hundreds of random tasks of every rule setting and budget, for T_rob and for a rule's T_worst;
// and it is exact at more than a quarter of them (5,451 of 14,142), so that a bound one unit
// stronger fails here.
TEST(AssemblySolver, TheLowerBoundOfAStateNeverExceedsItsValue) {
  int64_t checked = 0, tight = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    std::mt19937_64 rng(seed * 4409);
    AssemblyTask t = random_rules_task(rng, seed);
    t.human = {static_cast<int>(rng() % 3), static_cast<int>(rng() % 4)};
    const PriorityRule rule = critical_path_rule(t);
    SolveRequest r;
    r.budget = t.human;
    if (seed % 2 == 0) r.objective = Objective::worst_case, r.robot = &rule;
    ExactSolver solver(t, r);
    ASSERT_TRUE(solver.solve().exact);
    const auto check = [&](const AssemblyGame& g) {
      const int value = solver.value_of(g), lower = solver.lower_bound_of(g);
      EXPECT_LE(lower, value) << "seed " << seed << " at t=" << g.state().t;
      ++checked;
      tight += lower == value;
    };
    // Both sides any legal move, the bound checked at every decision of either.
    const auto checking = [&check](Chooser any) {
      return [&check, any](const AssemblyGame& g, AssemblyAction now) {
        check(g);
        return any(g, now);
      };
    };
    const Chooser robot = checking(random_legal(Agent::robot, rng)), human = checking(random_legal(Agent::human, rng));
    for (int episode = 0; episode < 3; ++episode) play(t, robot, human);
  }
  EXPECT_GT(checked, 10000);
  EXPECT_GT(tight, checked / 4);
}

// The worst case of a fixed robot (a rule, or a policy) against a random budget of K <= 2, D <= 3.
template <class Robot>
SolveRequest worst_case_of(const Robot& robot, std::mt19937_64& rng) {
  SolveRequest r;
  r.objective = Objective::worst_case;
  r.budget = {static_cast<int>(rng() % 3), static_cast<int>(rng() % 4)};
  if constexpr (std::is_same_v<Robot, PriorityRule>) r.robot = &robot;
  else r.policy = &robot;
  return r;
}

// Past the state limit a rule's worst case is bounded, not searched (by the work left), on
// hundreds of random tasks; with room enough the search is exact as before.
TEST(AssemblySolver, TheBoundedWorstCaseOfARuleIsAnUpperBound) {
  BoundsPastLimits count;
  for (uint64_t seed = 1; seed <= 400; ++seed) {
    std::mt19937_64 rng(seed * 104729);
    const AssemblyTask t = random_rules_task(rng, seed);
    const PriorityRule rule = critical_path_rule(t);
    check_bounds_past_limits(t, worst_case_of(rule, rng), seed, count);
  }
  EXPECT_GT(count.bounded, 200);
}

// A policy that stalls wherever its mask lets it: it holds a part (the first or the last
// listed), else waits, else works.
ObservedPolicy idler(int n, bool last_part_first) {
  return [n, last_part_first](std::span<const float>, std::span<const uint8_t> mask) {
    for (int i = 0; i < n; ++i)
      if (const int32_t hold = action_index({Verb::hold, last_part_first ? n - 1 - i : i}, n); mask[hold]) return hold;
    if (mask[0]) return 0;
    for (int i = action_index({Verb::rework, n - 1}, n); i >= kGlobalActions; --i)  // every rework and start, last first
      if (mask[i]) return i;
    return 0;
  };
}

// The same for a policy under the shield, which may hold and wait: bounded past the limit by
// the work, the starts and the delay left plus one (work_bound; with half the starts' term it
// fails, as with the rule's bound).
TEST(AssemblySolver, TheBoundedWorstCaseOfAShieldedPolicyIsAnUpperBound) {
  BoundsPastLimits count;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    std::mt19937_64 rng(seed * 7919);
    const AssemblyTask t = random_rules_task(rng, seed);
    const ObservedPolicy policy = idler(t.size(), seed % 2 == 0);
    check_bounds_past_limits(t, worst_case_of(policy, rng), seed, count);
  }
  EXPECT_GT(count.bounded, 200);
  EXPECT_GT(count.tight, 0);
}

// The worst case of a fixed robot by threshold search (the root value alone, each state's work
// bound cutting the questions it already answers) equals the full programme's, for the
// critical-path rule and for a policy under the shield that idles wherever it may, on hundreds
// of random tasks of every rule setting, with fewer states for the rule; stopped by the state
// limit at a quarter of the states it needs (its one question may meet twice the limit), the
// interval it proved holds the value.
TEST(AssemblySolver, TheWorstCaseByThresholdSearchEqualsTheFullProgramme) {
  int checked = 0, stopped = 0;
  int64_t full_states = 0, threshold_states = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    std::mt19937_64 rng(seed * 3571);
    const AssemblyTask t = random_rules_task(rng, seed);
    const PriorityRule rule = critical_path_rule(t);
    const ObservedPolicy policy = idler(t.size(), seed % 2 == 1);
    for (const bool of_rule : {true, false}) {
      const SolveRequest r = of_rule ? worst_case_of(rule, rng) : worst_case_of(policy, rng);
      const SolveResult exact = ExactSolver(t, r).solve();
      ASSERT_TRUE(exact.exact) << exact.why_not;
      const std::string where = "seed " + std::to_string(seed) + (of_rule ? " rule" : " policy");
      const SolveResult root = ExactSolver(t, r).root_value_between(0, kUnbounded);
      ASSERT_TRUE(root.exact) << root.why_not;
      EXPECT_EQ(root.value, exact.value) << where;
      SolveRequest small = r;
      small.max_states = std::max<int64_t>(2, root.states / 4);
      if (const SolveResult part = ExactSolver(t, small).root_value_between(0, kUnbounded); !part.exact) {
        EXPECT_LE(part.lower, exact.value) << where;
        EXPECT_GE(part.upper, exact.value) << where;
        ++stopped;
      }
      if (of_rule) full_states += exact.states, threshold_states += root.states;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 600);
  EXPECT_GT(stopped, 100);
  EXPECT_LT(threshold_states, full_states);
}

// What the shield costs: nothing under alternating turns (T_nom, T_rob and the robust-then-fast
// robot's cooperative makespan the same with the robot's moves shielded, on hundreds of random
// tasks of every rule setting and budget); under simultaneous turns T_rob may rise where the
// robust robot would hold part after part to take each from the human at the instant it
// reaches for it, which the shield allows once in a row: measured 3 of 300 cases, one unit.
TEST(AssemblySolver, WhatTheShieldCosts) {
  int checked = 0, dearer = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    std::mt19937_64 rng(seed * 6151);
    const AssemblyTask t = random_rules_task(rng, seed);
    for (Objective objective : {Objective::nominal, Objective::robust}) {
      SolveRequest r;
      r.objective = objective;
      r.budget = {static_cast<int>(rng() % 3), static_cast<int>(rng() % 4)};
      const SolveResult plain = ExactSolver(t, r).solve();
      r.shield = true;
      const SolveResult shielded = ExactSolver(t, r).solve();
      ASSERT_TRUE(plain.exact && shielded.exact);
      const std::string where = "seed " + std::to_string(seed) + (objective == Objective::nominal ? " nominal" : " robust");
      if (t.rules.turns == Turns::alternating || objective == Objective::nominal) {
        EXPECT_EQ(shielded.value, plain.value) << where;
        EXPECT_EQ(shielded.fastest_cooperative, plain.fastest_cooperative) << where;
      } else {
        EXPECT_GE(shielded.value, plain.value) << where;
        EXPECT_LE(shielded.value, plain.value + 1) << where;
        dearer += shielded.value > plain.value || shielded.fastest_cooperative != plain.fastest_cooperative;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 600);
  EXPECT_LE(dearer, 6);
}

// A policy asked in batches (SolveRequest::policies, as the worst-case oracle asks a network):
// the programme gathers the states it will meet first and asks the robot's decisions a wave
// at a time, so that the one-state policy is never asked; the worst case and the worst human's
// moves are those of the one-state search, on hundreds of random tasks of every rule setting.
// A policy that reads its observation (the last open operation, or holds when it may) tells
// apart states that a wrong observation would confuse.
TEST(AssemblySolver, APolicyAskedInBatchesHasTheSameWorstCase) {
  int past_limit = 0;
  int64_t batched_states = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    std::mt19937_64 rng(seed * 2741);
    const AssemblyTask t = random_rules_task(rng, seed);
    const int n = t.size();
    const bool holds = seed % 3 == 0;
    const ObservedPolicy one = [n, holds](std::span<const float> obs, std::span<const uint8_t> mask) {
      const auto index = [n](Verb v, OpIndex x) { return action_index({v, x}, n); };
      if (holds)
        for (OpIndex x = 0; x < n; ++x)
          if (mask[index(Verb::hold, x)]) return index(Verb::hold, x);
      for (OpIndex x = n - 1; x >= 0; --x)
        if (obs[static_cast<size_t>(x) * kOpFeatures + kOpOpenToMe] > 0.5f)
          return mask[index(Verb::start, x)] ? index(Verb::start, x) : index(Verb::rework, x);
      for (int i = 0; i < num_assembly_actions(n); ++i)
        if (mask[i]) return i;
      return 0;
    };
    int single_calls = 0, batch_calls = 0;
    const ObservedPolicy counted = [&](std::span<const float> obs, std::span<const uint8_t> mask) {
      ++single_calls;
      return one(obs, mask);
    };
    const size_t obs_size = assembly_observation_size(n), actions = static_cast<size_t>(num_assembly_actions(n));
    const ObservedPolicies batched = [&](std::span<const float> obs, std::span<const uint8_t> masks, int count,
                                         std::span<int32_t> out) {
      ++batch_calls;
      ASSERT_EQ(obs.size(), count * obs_size);
      ASSERT_EQ(masks.size(), count * actions);
      for (int i = 0; i < count; ++i) out[i] = one(obs.subspan(i * obs_size, obs_size), masks.subspan(i * actions, actions));
    };
    SolveRequest r = worst_case_of(one, rng);
    // Some searches past a small limit: they stop as the one-state search stops, or, with
    // bounds past the limit, end at its bound (asking one state at a time what was not gathered).
    if (seed % 5 == 0) r.max_states = 40, r.bound_past_limit = seed % 10 == 0;
    const SolveResult plain = ExactSolver(t, r).solve();
    r.policy = &counted;
    r.policies = &batched;
    ExactSolver solver(t, r);
    const SolveResult gathered = solver.solve();
    ASSERT_EQ(plain.exact, gathered.exact) << "seed " << seed;
    EXPECT_EQ(gathered.value, plain.value) << "seed " << seed;
    EXPECT_EQ(gathered.upper, plain.upper) << "seed " << seed;
    EXPECT_EQ(gathered.why_not, plain.why_not) << "seed " << seed;
    // (a search that would stop is stopped before it starts: no states memoised)
    if (plain.exact || r.bound_past_limit) {
      EXPECT_EQ(gathered.states, plain.states) << "seed " << seed;
    }
    if (plain.exact) {
      EXPECT_EQ(single_calls, 0) << "seed " << seed;
    }
    past_limit += !plain.exact;
    EXPECT_GE(batch_calls, 1) << "seed " << seed;
    // The worst human's first move, asked of a live game as the oracle asks it.
    if (plain.exact && plain.value < kUnbounded && r.max_states > 40) {
      AssemblyGame g(t);
      SolveRequest single = r;
      single.policy = &one;
      single.policies = nullptr;
      const AssemblyAction a = ExactSolver(t, single).best_human(g), b = ExactSolver(t, r).best_human(g);
      EXPECT_EQ(action_index(a, n), action_index(b, n)) << "seed " << seed;
    }
    batched_states += gathered.states;
  }
  EXPECT_GT(batched_states, 30000);
  EXPECT_GT(past_limit, 30);
}

// A policy whose batched answer departs from its one-state answer at a near tie, as a network's
// may by rounding: the first observation float is its greedy action's probability in a batch;
// asked alone it takes action 1 only above one half, else action 2.
class RoundingPolicy final : public Policy {
 public:
  int alone = 0, rows = 0;  // asked alone; rows asked in batches
  void act(std::span<const float> observations, std::span<const uint8_t>, int n, bool, std::span<int32_t> actions,
           std::span<float> log_probs, std::span<float>) override {
    rows += n;
    for (int i = 0; i < n; ++i) {
      actions[i] = 1;
      if (!log_probs.empty()) log_probs[i] = std::log(observations[static_cast<size_t>(i) * kObs]);
    }
  }
  int32_t greedy_action(std::span<const float> observation, std::span<const uint8_t>) override {
    ++alone;
    return observation[0] > 0.5f ? 1 : 2;
  }
  Decision decide(std::span<const float>, std::span<const uint8_t>) override { return {}; }
  int num_actions() const override { return 3; }
  int observation_size() const override { return kObs; }
  std::string save_policy() const override { return {}; }
  void load_policy(std::string_view) override {}
  std::unique_ptr<Policy> copy() const override { return std::make_unique<RoundingPolicy>(); }
  static constexpr size_t kObs = 2;
};

// A certificate's batched asks answer as the robot plays, one state at a time: every row equals
// its one-state answer, and only the rows near a tie are asked again alone.
TEST(AssemblySolver, ACertificatesBatchedAsksAnswerAsTheRobotPlays) {
  RoundingPolicy policy;
  const ObservedPolicies as_played = learned_policies_as_played(policy);
  const std::vector<float> p = {0.2f, 0.49f, 0.5f, 0.505f, 0.52f, 0.7f, 0.99f, 1.0f};
  const int n = static_cast<int>(p.size());
  std::vector<float> observations;
  for (float x : p) observations.insert(observations.end(), {x, 0.0f});
  const std::vector<uint8_t> masks(static_cast<size_t>(n) * 3, 1);
  std::vector<int32_t> actions(static_cast<size_t>(n), -1);
  as_played(observations, masks, n, actions);
  EXPECT_EQ(policy.alone, 4);  // 0.2, 0.49, 0.5 and 0.505: within the margin of one half
  for (int i = 0; i < n; ++i) {
    const std::span<const float> row(&observations[static_cast<size_t>(i) * RoundingPolicy::kObs], RoundingPolicy::kObs);
    EXPECT_EQ(actions[i], policy.greedy_action(row, {})) << "probability " << p[i];
  }
}

// Spread over copies of the robot, one thread each, a batch's rows still answer as one state at a
// time, each copy asked a share; a batch too small to be worth a thread stays with the first.
TEST(AssemblySolver, ACertificatesAsksSpreadOverThreadsAnswerAsOne) {
  RoundingPolicy copies[3];
  const ObservedPolicies spread = learned_policies_as_played(std::vector<Policy*>{&copies[0], &copies[1], &copies[2]});
  for (const int n : {100, 40}) {
    std::vector<float> observations;
    for (int i = 0; i < n; ++i) observations.insert(observations.end(), {0.45f + 0.1f * static_cast<float>(i % 11) / 10.0f, 0.0f});
    const std::vector<uint8_t> masks(static_cast<size_t>(n) * 3, 1);
    std::vector<int32_t> actions(static_cast<size_t>(n), -1);
    for (RoundingPolicy& c : copies) c.rows = 0;
    spread(observations, masks, n, actions);
    for (int i = 0; i < n; ++i) {
      RoundingPolicy alone;
      EXPECT_EQ(actions[i], alone.greedy_action(std::span(observations).subspan(static_cast<size_t>(i) * 2, 2), {})) << "row " << i;
    }
    EXPECT_EQ(copies[0].rows + copies[1].rows + copies[2].rows, n);
    if (n == 100) {
      EXPECT_EQ(copies[0].rows, 33);
      EXPECT_EQ(copies[2].rows, 34);
    } else {
      EXPECT_EQ(copies[0].rows, 40);
    }
  }
}

// Under the shield no robot policy can keep the assembly from finishing: a policy that holds
// whenever its mask lets it, else waits, else takes the last legal move, has a finite worst
// case on every random task (without the shield it is stalled for ever by a human who waits).
TEST(AssemblySolver, NoShieldedPolicyIsUnbounded) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    std::mt19937_64 rng(seed * 3571);
    const AssemblyTask t = random_rules_task(rng, seed);
    const ObservedPolicy policy = idler(t.size(), seed % 2 == 0);
    const SolveResult worst_case = ExactSolver(t, worst_case_of(policy, rng)).solve();
    ASSERT_TRUE(worst_case.exact) << worst_case.why_not;
    EXPECT_LT(worst_case.value, kUnbounded) << "seed " << seed;
    ++checked;
  }
  EXPECT_EQ(checked, 300);
}

// Task times in the thousands make episodes of tens of thousands of decisions (a wait lasts one
// unit), and the search recursed once per decision: on Scholl's ARC83 and ARC111 it outgrew
// the 8 MB stack and the command died of SIGSEGV. Here it runs on a thread of 1 MiB and must
// still finish, exact, continuing on stacks of its own.
TEST(AssemblySolver, TaskTimesInTheThousandsDoNotOverflowTheStack) {
  GeneratorSettings g;
  g.ops = 20;
  g.order_strength = 0.9;
  g.min_time = 1000;
  g.max_time = 3700;
  g.seed = 1;
  AgentAssignment who;
  who.human = {0, 0};
  const AssemblyTask t = to_assembly(generate_product(g), who);
  SolveResult nominal_result, robust_result;
  run_on_new_stack(size_t{1} << 20, [&] {
    SolveRequest nom;
    nom.objective = Objective::nominal;
    nominal_result = ExactSolver(t, nom).solve();
    SolveRequest rob;
    rob.budget = {0, 0};
    rob.max_states = 1'000'000;
    robust_result = ExactSolver(t, rob).solve();
  });
  ASSERT_TRUE(nominal_result.exact) << nominal_result.why_not;
  ASSERT_TRUE(robust_result.exact) << robust_result.why_not;
  EXPECT_GE(nominal_result.value, critical_path_bound(t));
  EXPECT_LE(nominal_result.value, robust_result.value);
  EXPECT_GT(robust_result.value, 20'000);  // an episode of tens of thousands of time units
}

// Past the limit the states bounded are those a breadth-first gathering of half the limit did
// not reach, so no leaf stays next to the root: on hundreds of random tasks, what the bound adds
// to the exact worst case is far less than what the root's own bound adds (measured 0.71 of it;
// bounding whatever a depth-first search meets once its table is full, with all the states,
// 0.95).
TEST(AssemblySolver, PastTheLimitTheBoundedStatesAreABreadthFirstFrontier) {
  int64_t slack = 0, root_slack = 0;
  int cases = 0;
  for (uint64_t seed = 1; seed <= 400; ++seed) {
    std::mt19937_64 rng(seed * 104729);
    const AssemblyTask t = random_rules_task(rng, seed);
    const PriorityRule rule = critical_path_rule(t);
    SolveRequest r = worst_case_of(rule, rng);
    r.bound_past_limit = true;
    const SolveResult exact = ExactSolver(t, r).solve();
    ASSERT_TRUE(exact.exact) << "seed " << seed;
    if (exact.value >= kUnbounded || exact.states < 8) continue;
    r.max_states = 1;  // nothing gathered: the root itself is bounded
    const int64_t at_root = ExactSolver(t, r).solve().upper;
    r.max_states = exact.states / 2;
    const int64_t bounded = ExactSolver(t, r).solve().upper;
    ASSERT_GE(bounded, exact.value) << "seed " << seed;
    slack += bounded - exact.value, root_slack += at_root - exact.value, ++cases;
  }
  EXPECT_GT(cases, 300);
  EXPECT_LT(static_cast<double>(slack), 0.8 * static_cast<double>(root_slack)) << slack << " against " << root_slack;
}

}  // namespace

}  // namespace rarl

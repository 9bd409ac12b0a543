// Bounds and conventional optimisers for T_nom: every lower bound is at most the exact value,
// every list schedule is a valid schedule no shorter than it, and the MILP (CBC) proves the
// exact value where the bounds leave a gap.
#include <gtest/gtest.h>

#include <chrono>
#include <climits>
#include <random>

#include "assembly_tasks.hpp"
#include "assembly_values.hpp"
#include "kinds/assembly/product_import.hpp"
#include "kinds/assembly/solve/bounds.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"
#include "kinds/assembly/solve/milp.hpp"
#include "kinds/assembly/solve/nominal_search.hpp"

namespace rarl {
namespace {

AssemblyTask random_task(int ops, double os, uint64_t seed) {
  std::mt19937_64 rng(seed);
  GeneratorSettings g{ops, os, 1, 9, seed};
  AgentAssignment who;
  who.robot_factor = 0.5 + (rng() % 4) * 0.5;
  who.human_only = 0.1 * (rng() % 3);
  who.robot_only = 0.1 * (rng() % 3);
  who.seed = seed;
  return to_assembly(generate_product(g), who);
}

using testing::nominal;

// A schedule of every operation once, by an agent that can do it, for its duration, after its
// predecessors end and never two at once on one agent.
void expect_valid(const AssemblyTask& t, const TimedPlan& p) {
  std::vector<int> begin(t.size(), -1), end(t.size(), -1);
  for (const auto& w : p.schedule.work) {
    ASSERT_EQ(begin[w.op], -1) << "operation scheduled twice";
    ASSERT_TRUE(t.op(w.op).can(w.agent));
    ASSERT_EQ(w.end - w.start, t.op(w.op).duration[w.agent]);
    begin[w.op] = w.start;
    end[w.op] = w.end;
    ASSERT_LE(w.end, p.makespan);
  }
  for (int x = 0; x < t.size(); ++x) {
    ASSERT_GE(begin[x], 0) << "operation never scheduled";
    for (OpIndex q : t.op(x).after) ASSERT_LE(end[q], begin[x]);
  }
  for (const auto& a : p.schedule.work)
    for (const auto& b : p.schedule.work)
      if (&a != &b && a.agent == b.agent) {
        ASSERT_TRUE(a.end <= b.start || b.end <= a.start);
      }
}

TEST(Bounds, BracketTheExactNominalMakespan) {
  int closed = 0;
  for (uint64_t seed = 1; seed <= 24; ++seed) {
    const AssemblyTask t = random_task(6 + static_cast<int>(seed % 5), 0.2 + 0.1 * (seed % 6), seed);
    const int exact = nominal(t);
    const NominalBounds b = nominal_bounds(t);
    EXPECT_LE(b.critical_path, exact) << seed;
    EXPECT_LE(b.load, exact) << seed;
    EXPECT_LE(b.energetic, exact) << seed;
    EXPECT_LE(b.lower, exact) << seed;
    EXPECT_GE(b.upper(), exact) << seed;
    expect_valid(t, b.best);
    closed += b.closed();
  }
  EXPECT_GT(closed, 0);  // on most small products the bounds meet
}

TEST(Bounds, HandComputedBounds) {
  // The chain a(2|3) -> b(2|3) -> c(2|3): the critical path at the faster agent is 6.
  const AssemblyTask chain = testing::assembly_from(
      "kind: assembly\nname: c\noperations: [{id: a, robot: 2, human: 3}, {id: b, after: [a], robot: 2, human: 3}, {id: c, after: [b], robot: 2, human: 3}]\n");
  EXPECT_EQ(critical_path_bound(chain), 6);
  // Four independent operations of 3, both agents alike: half the work, 6.
  const AssemblyTask four = testing::assembly_from(
      "kind: assembly\nname: f\noperations: [{id: a, robot: 3, human: 3}, {id: b, robot: 3, human: 3}, {id: c, robot: 3, human: 3}, {id: d, robot: 3, human: 3}]\n");
  EXPECT_EQ(load_bound(four), 6);
  // One the robot must do alone (10) beside one either can do: the load is 10.
  const AssemblyTask alone = testing::assembly_from("kind: assembly\nname: a\noperations: [{id: a, robot: 10}, {id: b, robot: 4, human: 4}]\n");
  EXPECT_EQ(load_bound(alone), 10);
  EXPECT_EQ(energetic_bound(four, 1, 100), 6);
}

// The best whole load split, against every assignment of up to 12 operations; its agents can do
// their operations and carry exactly that load; it is never below the fractional load bound, and
// above it on some tasks (where the fractional assignment splits an operation).
TEST(Bounds, TheBestLoadSplitIsTheBestOfEveryAssignment) {
  int above_fractional = 0;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const AssemblyTask t = random_task(3 + static_cast<int>(seed % 10), 0.3, seed);
    const int n = t.size();
    int best = INT_MAX;
    for (uint32_t robot = 0; robot < (1u << n); ++robot) {
      int load[2] = {0, 0};
      bool ok = true;
      for (int x = 0; x < n && ok; ++x) {
        const Agent a = (robot >> x & 1) ? Agent::robot : Agent::human;
        ok = t.op(x).can(a);
        load[index_of(a)] += t.op(x).duration[a];
      }
      if (ok) best = std::min(best, std::max(load[0], load[1]));
    }
    const LoadSplit split = best_load_split(t, list_schedule(t).makespan);
    ASSERT_EQ(split.makespan, best) << seed;
    int load[2] = {0, 0};
    for (int x = 0; x < n; ++x) {
      ASSERT_TRUE(t.op(x).can(split.agents[x])) << seed;
      load[index_of(split.agents[x])] += t.op(x).duration[split.agents[x]];
    }
    EXPECT_EQ(std::max(load[0], load[1]), best) << seed;
    EXPECT_GE(best, load_bound(t)) << seed;
    above_fractional += best > load_bound(t);
  }
  EXPECT_GT(above_fractional, 0);
}

// Energetic reasoning is stronger than the critical path and the load: on Jackson's graph it
// reaches the exact 28 where they give 25 and 23.
TEST(Bounds, EnergeticReasoningClosesJackson) {
  const AssemblyTask t = to_assembly(read_precedence_file(RARL_TEST_SOURCE_DIR "/tests/products/JACKSON.IN2"), {});
  const NominalBounds b = nominal_bounds(t);
  EXPECT_EQ(b.critical_path, 25);
  EXPECT_EQ(b.load, 23);
  EXPECT_EQ(b.energetic, 28);
  EXPECT_EQ(nominal(t), 28);
  EXPECT_TRUE(b.closed());
}

TEST(Bounds, TheMilpProvesTheOptimumWhereTheBoundsLeaveAGap) {
  int proved = 0;
  for (uint64_t seed = 1; seed <= 40 && proved < 3; ++seed) {
    const AssemblyTask t = random_task(8, 0.3, seed);
    const NominalBounds b = nominal_bounds(t);
    if (b.closed()) continue;
    const int exact = nominal(t);
    const MilpResult m = solve_nominal_milp(t, b.best, b.lower, 20);
    ASSERT_TRUE(m.optimal) << m.status;
    EXPECT_EQ(m.upper, exact) << seed;
    EXPECT_EQ(m.lower, exact) << seed;
    expect_valid(t, m.plan);
    ++proved;
  }
  EXPECT_GT(proved, 0) << "no task with a gap was found to test the MILP on";
}

// CBC keeps its time limit between branch-and-bound nodes only (its root LP on a 297-operation
// product ran 4-8 s past a 3 s limit): the programme's wall time is bounded all the same, and what
// it reports when stopped is still a sound interval around the schedule it returns.
TEST(Bounds, TheMilpKeepsItsTimeLimitOnAProductOfHundredsOfOperations) {
  GeneratorSettings g{297, 0.6, 100, 3000, 3};
  AgentAssignment who;
  who.robot_factor = 1.5, who.human_only = 0.1, who.robot_only = 0.1, who.seed = 3;
  const AssemblyTask t = to_assembly(generate_product(g), who);
  const NominalBounds b = nominal_bounds(t);
  const auto start = std::chrono::steady_clock::now();
  const MilpResult m = solve_nominal_milp(t, b.best, b.lower, 1.0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 2.5) << m.status;  // the limit, the half second CBC is given to stop in, a margin
  // (in the process itself CBC took 8.8 s here)
  EXPECT_FALSE(m.optimal);
  EXPECT_GE(m.lower, b.lower);
  EXPECT_LE(m.lower, m.upper);
  EXPECT_LE(m.upper, b.best.makespan);
  EXPECT_EQ(m.upper, m.plan.makespan);
  expect_valid(t, m.plan);
}

// The branch and bound is exact: from the critical-path list schedule and no useful lower bound
// (so that it must prove the optimum itself), it ends at the exact programme's T_nom on
// hundreds of random tasks, with a valid schedule; with task times in the thousands too.
TEST(NominalBranchAndBound, EqualsTheExactProgramme) {
  int improved = 0, tasks = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    const bool long_times = seed % 20 == 0;  // the exact programme walks time unit by unit: small tasks
    AssemblyTask t = random_task(long_times ? 4 : 4 + static_cast<int>(seed % 6), 0.1 * static_cast<double>(seed % 9), seed);
    if (long_times)
      for (auto& op : t.operations) op.duration.robot *= 997, op.duration.human *= 1009;
    const std::vector<int> tail = tail_lengths(t);
    const TimedPlan first = serial_schedule(t, std::vector<double>(tail.begin(), tail.end()));
    const NominalSearch s = nominal_branch_and_bound(t, first, 0, 50'000'000, 60);
    ASSERT_TRUE(s.proven) << seed;
    const int exact = nominal(t);
    EXPECT_EQ(s.best.makespan, exact) << "seed " << seed;
    EXPECT_EQ(s.lower, exact) << "seed " << seed;
    expect_valid(t, s.best);
    improved += first.makespan > exact;
    ++tasks;
  }
  EXPECT_EQ(tasks, 300);
  EXPECT_GT(improved, 10) << "too few tasks where the first schedule is not optimal: the search is hardly tested";
}

// Stopped by its node limit it proves nothing, and says so, keeping the schedule it was given
// or a better one and the lower bound it was given.
TEST(NominalBranchAndBound, StopsUnprovenAtItsLimit) {
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const AssemblyTask t = random_task(12, 0.2, seed);
    const std::vector<int> tail = tail_lengths(t);
    const TimedPlan first = serial_schedule(t, std::vector<double>(tail.begin(), tail.end()));
    const int lower = critical_path_bound(t);
    if (first.makespan == lower) continue;
    const NominalSearch s = nominal_branch_and_bound(t, first, lower, 3, 60);
    EXPECT_FALSE(s.proven);
    EXPECT_EQ(s.lower, lower);
    EXPECT_LE(s.best.makespan, first.makespan);
    expect_valid(t, s.best);
    return;
  }
  FAIL() << "every task's first schedule met the critical path";
}

}  // namespace
}  // namespace rarl

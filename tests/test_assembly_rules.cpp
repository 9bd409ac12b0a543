// The pinned details of the assembly rules (docs/assembly-model.md, "Pinned details"), each
// played through the game.
#include <gtest/gtest.h>

#include "assembly_tasks.hpp"
#include "kinds/assembly/assembly_game.hpp"
#include "kinds/assembly/assembly_state_json.hpp"

namespace rarl {
namespace {

using testing::assembly_from;
using testing::with_budget;

AssemblyAction start(const AssemblyGame& g, const char* id) { return {Verb::start, g.task().find(id)}; }
AssemblyAction rework(const AssemblyGame& g, const char* id) { return {Verb::rework, g.task().find(id)}; }
AssemblyAction hold(const AssemblyGame& g, const char* id) { return {Verb::hold, g.task().find(id)}; }
constexpr AssemblyAction kWait{};

// One agent's decision; the other must not be deciding (its action would be ignored).
const AssemblyStepOutcome& act(AssemblyGame& g, Agent a, AssemblyAction action) {
  EXPECT_TRUE(g.decides(a)) << name_of(a) << " at t = " << g.state().t;
  EXPECT_FALSE(g.decides(other(a))) << name_of(other(a)) << " also decides at t = " << g.state().t;
  EXPECT_EQ(g.refusal(a, action), Refusal::none) << g.explain(a, action);
  return a == Agent::robot ? g.step(action, {}) : g.step({}, action);
}

OpStatus status(const AssemblyGame& g, const char* id) { return g.status(g.task().find(id)); }

TEST(AssemblyRules, WorkEndsAtStartPlusDurationAndSuccessorsMayStartThen) {
  AssemblyGame g(assembly_from(R"(
kind: assembly
name: t
operations:
  - {id: a, robot: 2}
  - {id: b, after: [a], robot: 1}
  - {id: c, human: 5}
)"));
  act(g, Agent::human, start(g, "c"));  // both free at t = 0: the human decides first
  const AssemblyStepOutcome& out = act(g, Agent::robot, start(g, "a"));
  EXPECT_EQ(out.elapsed, 2);
  EXPECT_EQ(g.state().t, 2);
  EXPECT_EQ(status(g, "a"), OpStatus::done);
  EXPECT_TRUE(g.decides(Agent::robot));  // free at the instant its work ends
  EXPECT_EQ(g.refusal(Agent::robot, start(g, "b")), Refusal::none);  // and b may start at once
  act(g, Agent::robot, start(g, "b"));
  EXPECT_EQ(g.state().t, 3);
  EXPECT_EQ(status(g, "b"), OpStatus::done);
  act(g, Agent::robot, kWait);
  act(g, Agent::robot, kWait);
  EXPECT_EQ(g.state().t, 5);
  EXPECT_TRUE(g.state().terminated);
  EXPECT_EQ(g.state().returns[0], -5);  // the return is minus the makespan
  EXPECT_EQ(g.state().returns[1], 5);   // the adversary's is its negation
}

const char* kPair = R"(
kind: assembly
name: pair
operations:
  - {id: a, robot: 2, human: 2}
  - {id: b, after: [a], robot: 2, human: 2}
)";

TEST(AssemblyRules, NoHoldCanStopAMistakeAtTimeZero) {
  AssemblyGame g(assembly_from(kPair, {{"human.mistakes", "1"}}));
  // Alternating turns: the human acts first at t = 0, before the robot could hold anything.
  EXPECT_FALSE(g.decides(Agent::robot));
  const AssemblyStepOutcome& out = act(g, Agent::human, start(g, "b"));
  ASSERT_EQ(out.count, 1);
  EXPECT_EQ(out.records[0].event, AssemblyEvent::mistake);
  EXPECT_EQ(g.state().mistakes_left, 0);
}

TEST(AssemblyRules, AHoldProtectsTheNextInstantNotThisOne) {
  AssemblyGame g(assembly_from(kPair));
  act(g, Agent::human, start(g, "a"));  // 0..2
  act(g, Agent::robot, kWait);          // t = 1
  EXPECT_EQ(g.state().t, 1);
  act(g, Agent::robot, hold(g, "b"));   // decided at 1, protects the human's decision at 2
  EXPECT_EQ(g.state().t, 2);
  EXPECT_EQ(status(g, "a"), OpStatus::done);
  EXPECT_EQ(g.state().held, g.task().find("b"));
  EXPECT_EQ(g.refusal(Agent::human, start(g, "b")), Refusal::held);
  // Its only correct work is held, so the human waits for free, even with no delay budget.
  EXPECT_EQ(g.state().delay_left, 0);
  const AssemblyStepOutcome& wait = act(g, Agent::human, kWait);
  EXPECT_EQ(wait.records[0].event, AssemblyEvent::wait);
  act(g, Agent::robot, start(g, "b"));  // the robot takes the held part itself, at t = 2
  EXPECT_EQ(g.state().agent[0].work, Work::start);
}

TEST(AssemblyRules, AHoldWhileTheHumanIsBusyChangesNothing) {
  AssemblyGame g(assembly_from(R"(
kind: assembly
name: busy
operations:
  - {id: a, human: 3}
  - {id: b, after: [a], robot: 2, human: 2}
)"));
  act(g, Agent::human, start(g, "a"));  // 0..3
  act(g, Agent::robot, hold(g, "b"));   // ends at 1; the human is still busy then
  act(g, Agent::robot, kWait);          // 1..2
  act(g, Agent::robot, kWait);          // 2..3
  EXPECT_EQ(g.state().t, 3);
  EXPECT_EQ(g.state().held, -1);
  EXPECT_EQ(g.refusal(Agent::human, start(g, "b")), Refusal::none);
}

// An await is the waits up to the unit before the human decides, in one step: the robot then
// decides at that unit, where its hold still protects the human's next decision.
TEST(AssemblyRules, AnAwaitEndsTheUnitBeforeTheHumanDecides) {
  const char* kLong = R"(
kind: assembly
name: long
rules: {max_time: 5000}
operations:
  - {id: a, human: 1000}
  - {id: b, after: [a], robot: 2, human: 2}
  - {id: c, human: 1}
)";
  AssemblyGame g(assembly_from(kLong, {{"human.mistakes", "1"}}));
  constexpr AssemblyAction kAwait{Verb::await, -1};
  EXPECT_EQ(g.refusal(Agent::human, kAwait), Refusal::human_cannot_await);
  act(g, Agent::human, start(g, "a"));  // 0..1000
  EXPECT_EQ(g.mask(Agent::robot)[action_index(kAwait, g.layout().n)], 1);
  EXPECT_EQ(g.observation(Agent::robot)[kOpFeatures * g.layout().n + kObsOtherEndsNext], 0.0f);
  const AssemblyStepOutcome& out = act(g, Agent::robot, kAwait);
  EXPECT_EQ(out.elapsed, 999);
  EXPECT_EQ(out.records[0].event, AssemblyEvent::wait);
  EXPECT_EQ(g.state().t, 999);
  EXPECT_TRUE(g.decides(Agent::robot));
  EXPECT_EQ(g.observation(Agent::robot)[kOpFeatures * g.layout().n + kObsOtherEndsNext], 1.0f);
  // One unit is left of the human's work: nothing to await, and the mask says so.
  EXPECT_EQ(g.refusal(Agent::robot, kAwait), Refusal::nothing_to_await);
  EXPECT_EQ(g.mask(Agent::robot)[action_index(kAwait, g.layout().n)], 0);
  act(g, Agent::robot, hold(g, "b"));  // protects the human's decision at 1000
  EXPECT_EQ(g.state().t, 1000);
  EXPECT_EQ(g.refusal(Agent::human, start(g, "b")), Refusal::held);
  // The human's wait lasts one unit: there is nothing to await while it runs.
  act(g, Agent::human, start(g, "c"));  // 1000..1001
  EXPECT_EQ(g.refusal(Agent::robot, kAwait), Refusal::nothing_to_await);

  // The same as 999 one-unit waits: the states reached agree.
  AssemblyGame w(assembly_from(kLong, {{"human.mistakes", "1"}}));
  act(w, Agent::human, start(w, "a"));
  for (int i = 0; i < 999; ++i) act(w, Agent::robot, kWait);
  AssemblyGame a(assembly_from(kLong, {{"human.mistakes", "1"}}));
  act(a, Agent::human, start(a, "a"));
  act(a, Agent::robot, kAwait);
  EXPECT_EQ(a.state().t, w.state().t);
  EXPECT_EQ(a.state().agent[1].remaining, w.state().agent[1].remaining);
  const auto vec = [](auto span) { return std::vector(span.begin(), span.end()); };
  EXPECT_EQ(vec(a.observation(Agent::robot)), vec(w.observation(Agent::robot)));
  EXPECT_EQ(vec(a.mask(Agent::robot)), vec(w.mask(Agent::robot)));

  // A service state with the robot mid-await (a wait of many units) reads back as written.
  AssemblyGame busy(assembly_from(kLong, {{"human.mistakes", "1"}}));
  act(busy, Agent::human, start(busy, "a"));
  const bool reported[kNumAgents] = {false, false};
  AssemblyEpisode ep;
  std::vector<uint8_t> status(busy.layout().n), mask(busy.layout().num_actions);
  std::vector<int16_t> missing(busy.layout().n);
  std::vector<float> obs(busy.layout().obs_size);
  Json state = assembly_state_json(busy, reported);
  state["agents"]["robot"] = {{"work", "wait"}, {"operation", nullptr}, {"remaining", 998}};
  read_assembly_state(state, busy.layout(), ep, {status.data(), missing.data(), {obs.data(), nullptr}, {mask.data(), nullptr}}, {});
  EXPECT_EQ(ep.agent[0].work, Work::wait);
  EXPECT_EQ(ep.agent[0].remaining, 998);
}

TEST(AssemblyRules, TheRobotMayHoldCorrectWork) {
  AssemblyGame g(assembly_from("kind: assembly\nname: two\noperations: [{id: x, robot: 2, human: 2}, {id: y, robot: 2, human: 1}]\n"));
  act(g, Agent::human, start(g, "x"));
  EXPECT_EQ(g.refusal(Agent::robot, hold(g, "y")), Refusal::none);  // y is open, correct work
  act(g, Agent::robot, hold(g, "y"));
  EXPECT_EQ(g.state().t, 1);
  act(g, Agent::robot, start(g, "y"));
}

TEST(AssemblyRules, WithNoDelayLeftTheHumanMustTakeOpenWork) {
  AssemblyGame g(assembly_from(kPair, {{"human.mistakes", "1"}}));
  EXPECT_EQ(g.refusal(Agent::human, kWait), Refusal::must_work);
  EXPECT_EQ(g.refusal(Agent::human, start(g, "a")), Refusal::none);  // correct work
  EXPECT_EQ(g.refusal(Agent::human, start(g, "b")), Refusal::none);  // or, while k > 0, a mistake
  AssemblyGame d(assembly_from(kPair, {{"human.delay", "1"}}));
  const AssemblyStepOutcome& out = act(d, Agent::human, kWait);
  EXPECT_EQ(out.records[0].event, AssemblyEvent::delay);  // waiting with work open uses d
  EXPECT_EQ(d.state().delay_left, 0);
}

TEST(AssemblyRules, EachMistakeUsesOneUnitEvenOnTheSameOperation) {
  AssemblyGame g(assembly_from(R"(
kind: assembly
name: twice
operations:
  - {id: a, robot: 9}
  - {id: b, after: [a], human: 1}
human: {mistakes: 2, delay: 5}
)"));
  act(g, Agent::human, start(g, "b"));  // a mistake: 0..1
  act(g, Agent::robot, kWait);
  EXPECT_EQ(g.state().mistakes_left, 1);
  EXPECT_EQ(status(g, "b"), OpStatus::defective);
  act(g, Agent::human, rework(g, "b"));  // 1..2; rework needs no predecessors
  act(g, Agent::robot, kWait);
  EXPECT_EQ(status(g, "b"), OpStatus::todo);
  act(g, Agent::human, start(g, "b"));  // the same mistake again
  EXPECT_EQ(g.state().mistakes_left, 0);
  act(g, Agent::robot, kWait);
  act(g, Agent::human, rework(g, "b"));
  act(g, Agent::robot, kWait);
  EXPECT_EQ(g.refusal(Agent::human, start(g, "b")), Refusal::no_mistakes_left);
}

TEST(AssemblyRules, AMistakeIsDefectiveEvenIfItsPredecessorsGetDoneMeanwhile) {
  AssemblyGame g(assembly_from(R"(
kind: assembly
name: meanwhile
operations:
  - {id: a, robot: 1}
  - {id: b, after: [a], robot: 2, human: 3}
  - {id: c, after: [b], robot: 1, human: 1}
human: {mistakes: 1}
)"));
  act(g, Agent::human, start(g, "b"));  // 0..3, out of order
  act(g, Agent::robot, start(g, "a"));  // 0..1
  EXPECT_EQ(status(g, "a"), OpStatus::done);
  act(g, Agent::robot, kWait);
  act(g, Agent::robot, kWait);
  EXPECT_EQ(g.state().t, 3);
  EXPECT_EQ(status(g, "b"), OpStatus::defective);
  // Its successors can be started only as mistakes: the human has none left.
  EXPECT_EQ(g.refusal(Agent::human, start(g, "c")), Refusal::no_mistakes_left);
  // A rework open to it is work: with d = 0 the human may not wait.
  EXPECT_EQ(g.refusal(Agent::human, kWait), Refusal::must_work);
  act(g, Agent::human, rework(g, "b"));
  EXPECT_EQ(g.refusal(Agent::robot, start(g, "c")), Refusal::predecessors_open);
}

TEST(AssemblyRules, ReworkTakesTheGivenTimeOrTheReworkersOwn) {
  AssemblyGame g(assembly_from(R"(
kind: assembly
name: rework
operations:
  - {id: a, robot: 1}
  - {id: b, after: [a], robot: 5, human: 3}
  - {id: c, after: [a], robot: 4, human: 2, rework: 1}
human: {mistakes: 2}
)"));
  act(g, Agent::human, start(g, "b"));  // mistake, 0..3
  act(g, Agent::robot, start(g, "a"));  // 0..1
  EXPECT_EQ(g.refusal(Agent::robot, start(g, "c")), Refusal::none);
  act(g, Agent::robot, kWait);
  act(g, Agent::robot, kWait);  // t = 3: b is defective, both free
  ASSERT_EQ(g.state().t, 3);
  act(g, Agent::human, start(g, "c"));   // 3..5
  act(g, Agent::robot, rework(g, "b"));  // no rework time given: the robot's own 5, 3..8
  EXPECT_EQ(g.state().t, 5);
  EXPECT_EQ(g.state().agent[0].work, Work::rework);
  EXPECT_EQ(g.state().agent[0].length, 5);
  EXPECT_EQ(g.state().agent[0].remaining, 3);
  EXPECT_EQ(g.layout().rework_of(Agent::human, g.task().find("b")), 3);
  // A given rework time applies to both agents.
  EXPECT_EQ(g.layout().rework_of(Agent::robot, g.task().find("c")), 1);
  EXPECT_EQ(g.layout().rework_of(Agent::human, g.task().find("c")), 1);
}

TEST(AssemblyRules, SimultaneousConflictsFavourTheRobot) {
  const char* single = "kind: assembly\nname: s\noperations: [{id: x, robot: 2, human: 2}, {id: y, after: [x], robot: 1, human: 1}]\n"
                       "rules: {turns: simultaneous}\n";
  // With delay left, the lost action is a wait that uses it (correct work was open at the start).
  AssemblyGame g(assembly_from(single, {{"human.delay", "1"}}));
  ASSERT_TRUE(g.decides(Agent::robot) && g.decides(Agent::human));
  const AssemblyStepOutcome& out = g.step(start(g, "x"), start(g, "x"));
  ASSERT_EQ(out.count, 2);
  EXPECT_EQ(out.records[0].agent, Agent::robot);
  EXPECT_EQ(out.records[0].event, AssemblyEvent::start);
  EXPECT_EQ(out.records[1].event, AssemblyEvent::delay);
  EXPECT_TRUE(out.records[1].conflict);
  EXPECT_EQ(g.state().delay_left, 0);
  // With none left it is free.
  AssemblyGame free_wait(assembly_from(single));
  const AssemblyStepOutcome& lost = free_wait.step(start(free_wait, "x"), start(free_wait, "x"));
  EXPECT_EQ(lost.records[1].event, AssemblyEvent::wait);
  EXPECT_TRUE(lost.records[1].conflict);
  // A mistake lost to the robot's hold uses no mistake.
  AssemblyGame m(assembly_from(single, {{"human.mistakes", "1"}}));
  const AssemblyStepOutcome& held = m.step(hold(m, "y"), start(m, "y"));
  EXPECT_EQ(held.records[1].event, AssemblyEvent::wait);
  EXPECT_EQ(m.state().mistakes_left, 1);
}

TEST(AssemblyRules, EpisodesAreTruncatedAtMaxTime) {
  AssemblyGame g(assembly_from("kind: assembly\nname: long\noperations: [{id: a, robot: 10}]\nrules: {max_time: 4}\n"));
  act(g, Agent::human, kWait);  // nothing is open to it: a free wait
  const AssemblyStepOutcome& out = act(g, Agent::robot, start(g, "a"));
  EXPECT_EQ(out.elapsed, 1);  // the human's wait ends at 1 ...
  while (!g.over()) act(g, Agent::human, kWait);
  EXPECT_EQ(g.state().t, 4);  // ... and the episode ends at max_time with a still running
  EXPECT_EQ(g.state().returns[0], -4);
  EXPECT_TRUE(g.state().truncated);
}

TEST(AssemblyRules, ActionsMasksAndObservations) {
  AssemblyGame g(assembly_from(testing::kGearboxAssembly));
  const int n = g.layout().n;
  EXPECT_EQ(g.layout().num_actions, 2 + 3 * n);
  EXPECT_EQ(g.layout().obs_size, kOpFeatures * n + kGlobalFeatures);
  for (int i = 0; i < g.layout().num_actions; ++i) EXPECT_EQ(action_index(action_at(i, n), n), i);
  // The robot does not decide at t = 0 (alternating): its mask is wait only.
  const auto robot_mask = g.mask(Agent::robot);
  EXPECT_EQ(std::count(robot_mask.begin(), robot_mask.end(), 1), 1);
  EXPECT_EQ(robot_mask[0], 1);
  // The human may start housing (correct), or out of order anything it can do while k = 1.
  const auto human_mask = g.mask(Agent::human);
  EXPECT_EQ(human_mask[action_index(start(g, "housing"), n)], 1);
  EXPECT_EQ(human_mask[action_index(start(g, "gear"), n)], 1);   // a mistake
  EXPECT_EQ(human_mask[action_index(start(g, "shaft"), n)], 0);  // the human cannot do shaft
  EXPECT_EQ(human_mask[action_index(hold(g, "cover"), n)], 0);   // only the robot holds
  EXPECT_EQ(human_mask[0], 1);                                   // d = 3: it may dawdle
  const auto obs = g.observation(Agent::human);
  const float* housing = obs.data() + g.task().find("housing") * kOpFeatures;
  EXPECT_EQ(housing[kOpTodo], 1.0f);
  EXPECT_EQ(housing[kOpOpenToMe], 1.0f);
  EXPECT_EQ(obs[n * kOpFeatures + kObsMistakesLeft], 1.0f);
  EXPECT_EQ(obs[n * kOpFeatures + kObsDelayLeft], 3.0f);
  act(g, Agent::human, start(g, "housing"));
  EXPECT_EQ(g.observation(Agent::robot)[g.task().find("housing") * kOpFeatures + kOpHumanOn], 1.0f);
  EXPECT_EQ(g.observation(Agent::robot)[g.task().find("housing") * kOpFeatures + kOpTimeLeft], 1.0f);
}

// kOpLongestOpen marks the critical-path rule's choice for each observer: every open operation
// with the longest path to the end (ties all marked, so list order does not show), no other.
TEST(AssemblyRules, TheLongestOpenOperationsAreMarkedForEachObserver) {
  AssemblyGame g(assembly_from(R"(
kind: assembly
name: three
operations:
  - {id: a, robot: 3, human: 3}
  - {id: b, robot: 3, human: 3}
  - {id: c, robot: 2, human: 2}
  - {id: d, after: [c], robot: 2}
human: {mistakes: 0, delay: 0}
)"));
  const auto marked = [&](Agent who) {
    std::string ids;
    const auto obs = g.observation(who);
    for (OpIndex x = 0; x < g.layout().n; ++x)
      if (obs[static_cast<size_t>(x) * kOpFeatures + kOpLongestOpen] == 1.0f) ids += g.task().op(x).id;
    return ids;
  };
  EXPECT_EQ(marked(Agent::human), "c");    // c's path (c, d) is 4, a's and b's 3; d is not open
  act(g, Agent::human, start(g, "c"));
  EXPECT_EQ(marked(Agent::robot), "ab");   // tied: both
  act(g, Agent::robot, start(g, "b"));
  EXPECT_EQ(marked(Agent::robot), "a");
  EXPECT_EQ(marked(Agent::human), "a");
}

// The shield (robot_stalls): the robot's mask leaves out exactly the moves that change nothing
// but the clock, and the rules still allow them. Each state is built by playing to it.
bool in_mask(const AssemblyGame& g, AssemblyAction a) { return g.mask(Agent::robot)[action_index(a, g.layout().n)] != 0; }

// a is the robot's, b (after a) anybody's: at t = 0 no correct work is open to the human, who
// can only wait or, with k = 1, start b as a mistake.
const char* kRobotFirst = R"(
kind: assembly
name: robot-first
operations:
  - {id: a, robot: 2}
  - {id: b, after: [a], robot: 2, human: 2}
human: {mistakes: 1, delay: 0}
)";

TEST(AssemblyShield, RemovesWaitAndHoldsWhileTheHumanCanOnlyWait) {
  AssemblyGame g(with_budget(kRobotFirst, 1, 0, "alternating", true));
  act(g, Agent::human, kWait);  // a free wait: nothing correct is open
  for (AssemblyAction a : {kWait, hold(g, "a"), hold(g, "b")}) {
    EXPECT_FALSE(in_mask(g, a)) << token_of(a, g.task());
    EXPECT_TRUE(robot_stalls(g.layout(), g.state(), g.view(), a));
    EXPECT_EQ(g.refusal(Agent::robot, a), Refusal::none) << "the rules still allow it";
  }
  EXPECT_TRUE(in_mask(g, start(g, "a")));
  EXPECT_FALSE(robot_stalls(g.layout(), g.state(), g.view(), start(g, "a")));
  const auto mask = g.mask(Agent::robot);
  EXPECT_EQ(std::count(mask.begin(), mask.end(), 1), 1) << "start a alone";
}

// Under simultaneous turns a hold takes the part from the human deciding at the same instant:
// once, it may stop a mistake (b, started before a is done); the instant after, b is protected
// by the hold and a second hold would only stall.
TEST(AssemblyShield, UnderSimultaneousTurnsAHoldMayStopAMistakeOnce) {
  AssemblyGame g(with_budget(kRobotFirst, 1, 0, "simultaneous", true));
  ASSERT_TRUE(g.decides(Agent::robot) && g.decides(Agent::human));
  EXPECT_FALSE(in_mask(g, kWait));
  EXPECT_FALSE(in_mask(g, hold(g, "a"))) << "the human cannot start a: holding it stalls";
  EXPECT_TRUE(in_mask(g, hold(g, "b")));
  g.step(hold(g, "b"), start(g, "b"));  // the human's mistake is lost to the hold
  EXPECT_EQ(g.state().mistakes_left, 1);
  ASSERT_TRUE(g.decides(Agent::robot));
  EXPECT_FALSE(in_mask(g, hold(g, "b")));
  EXPECT_FALSE(in_mask(g, kWait));
  EXPECT_TRUE(in_mask(g, start(g, "a")));
}

// With d = 0 a mistake lost to a hold is a free wait too: a robot holding y, then z, then y...
// each at the instant the human reaches for it out of order would keep the human idle for ever
// while correct work (a) stays open to it. After the first such hold the next is a stall.
TEST(AssemblyShield, HoldingPartAfterPartTheHumanReachesForOutOfOrderIsAStall) {
  AssemblyGame g(with_budget(R"(
kind: assembly
name: out-of-order
operations:
  - {id: a, human: 5}
  - {id: r, robot: 3}
  - {id: y, after: [a], robot: 2, human: 2}
  - {id: z, after: [a], robot: 2, human: 2}
)", 1, 0, "simultaneous", true));
  ASSERT_TRUE(g.decides(Agent::robot) && g.decides(Agent::human));
  EXPECT_TRUE(in_mask(g, hold(g, "y"))) << "once: it may stop a mistake";
  g.step(hold(g, "y"), start(g, "y"));  // the human's mistake is lost to the hold: a free wait
  ASSERT_EQ(g.state().mistakes_left, 1);
  ASSERT_EQ(g.state().delay_left, 0);
  ASSERT_TRUE(g.decides(Agent::robot) && g.decides(Agent::human));
  EXPECT_FALSE(in_mask(g, hold(g, "z")));
  EXPECT_TRUE(robot_stalls(g.layout(), g.state(), g.view(), hold(g, "z")));
  EXPECT_EQ(g.refusal(Agent::robot, hold(g, "z")), Refusal::none) << "the rules still allow it";
  EXPECT_TRUE(in_mask(g, hold(g, "y"))) << "y is held: the human must take a, or err on z";
  EXPECT_TRUE(in_mask(g, kWait));
  EXPECT_TRUE(in_mask(g, start(g, "r")));
}

TEST(AssemblyShield, KeepsEveryMoveWhileSomethingIsUnderWayOrOpenToTheHuman) {
  // The human busy on a start: the robot may idle on purpose (optimal schedules do) or hold.
  {
    AssemblyGame g(assembly_from(R"(
kind: assembly
name: busy
operations:
  - {id: a, robot: 2, human: 2}
  - {id: b, after: [a], robot: 2, human: 2}
  - {id: c, robot: 1}
)"));
    act(g, Agent::human, start(g, "a"));
    for (AssemblyAction a : {kWait, hold(g, "b"), hold(g, "c"), start(g, "c")}) {
      EXPECT_TRUE(in_mask(g, a)) << token_of(a, g.task());
      EXPECT_FALSE(robot_stalls(g.layout(), g.state(), g.view(), a));
    }
  }
  // The human waiting while correct work is open to it (a unit of d): it may take the work next.
  {
    AssemblyGame g(assembly_from(R"(
kind: assembly
name: open
operations:
  - {id: a, human: 2}
  - {id: b, robot: 3}
human: {mistakes: 0, delay: 2}
)"));
    act(g, Agent::human, kWait);
    for (AssemblyAction a : {kWait, hold(g, "a"), start(g, "b")}) EXPECT_TRUE(in_mask(g, a)) << token_of(a, g.task());
  }
}

// The human's only work is held and the robot has none: holding again is the stall, waiting
// hands the part over.
TEST(AssemblyShield, KeepsTheWaitWhenTheRobotHasNoWork) {
  AssemblyGame g(assembly_from(R"(
kind: assembly
name: held
operations:
  - {id: a, human: 2}
human: {mistakes: 0, delay: 1}
)"));
  act(g, Agent::human, kWait);  // uses d: a is open
  ASSERT_TRUE(in_mask(g, hold(g, "a")));
  act(g, Agent::robot, hold(g, "a"));
  act(g, Agent::human, kWait);  // a is held: a free wait
  EXPECT_TRUE(in_mask(g, kWait));
  EXPECT_FALSE(robot_stalls(g.layout(), g.state(), g.view(), kWait));
  EXPECT_FALSE(in_mask(g, hold(g, "a")));
  EXPECT_TRUE(robot_stalls(g.layout(), g.state(), g.view(), hold(g, "a")));
  act(g, Agent::robot, kWait);
  act(g, Agent::human, start(g, "a"));  // no longer held
  EXPECT_EQ(status(g, "a"), OpStatus::active);
}

}  // namespace
}  // namespace rarl

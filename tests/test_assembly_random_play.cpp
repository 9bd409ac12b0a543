// The random-play harness for the assembly game (OpenSpiel style): thousands of episodes under
// both turn rules, hold on and off and budgets 0..2, checking every step, mask and observation
// against the plain reference implementation, which plays one time unit at a time.
#include <gtest/gtest.h>

#include <ostream>
#include <random>
#include <sstream>
#include <string>

#include "assembly_reference.hpp"
#include "assembly_tasks.hpp"
#include "kinds/assembly/assembly_game.hpp"

namespace rarl {
namespace {

struct Setting {
  const char* task_name;
  const char* task;
  const char* turns;
  bool hold;
  int mistakes, delay;
};

void PrintTo(const Setting& s, std::ostream* os) {
  *os << s.task_name << "_" << s.turns << (s.hold ? "_hold" : "_nohold") << "_K" << s.mistakes << "_D" << s.delay;
}

std::vector<Setting> every_setting() {
  std::vector<Setting> all;
  const std::pair<const char*, const char*> tasks[] = {
      {"gearbox", testing::kGearboxAssembly}, {"diamond", testing::kDiamond}, {"two_chains", testing::kTwoChains}};
  for (const auto& [name, text] : tasks)
    for (const char* turns : {"alternating", "simultaneous"})
      for (bool hold : {true, false})
        for (int k = 0; k <= 2; ++k)
          for (int d = 0; d <= 2; ++d) all.push_back({name, text, turns, hold, k, d});
  return all;
}

constexpr int kEpisodesPerSetting = 60;  // 108 settings: 6,480 episodes

reference::Act to_reference(AssemblyAction a) { return {static_cast<int>(a.verb), a.op}; }

// Everything the game shows must equal what the reference computes from scratch.
void expect_same(const AssemblyGame& g, const reference::Game& ref, const std::string& where) {
  const AssemblyEpisode& ep = g.state();
  ASSERT_EQ(ep.t, ref.t) << where;
  ASSERT_EQ(ep.mistakes_left, ref.k) << where;
  ASSERT_EQ(ep.delay_left, ref.d) << where;
  for (int x = 0; x < g.layout().n; ++x) ASSERT_EQ(static_cast<int>(g.status(x)), static_cast<int>(ref.status[x])) << where << " op " << x;
  const reference::Job* jobs[2] = {&ref.robot, &ref.human};
  for (Agent a : kAgents) {
    const AgentWork& w = ep.agent[index_of(a)];
    const reference::Job& j = *jobs[index_of(a)];
    ASSERT_EQ(static_cast<int>(w.work), static_cast<int>(j.kind)) << where << " " << name_of(a);
    if (w.work == Work::free) continue;
    ASSERT_EQ(w.remaining, j.left) << where << " " << name_of(a);
    ASSERT_EQ(w.op, j.op) << where << " " << name_of(a);
  }
  if (g.over()) return;
  const bool simultaneous = g.task().rules.turns == Turns::simultaneous;
  const bool human_decides = ref.human.kind == reference::free_;
  const bool robot_decides = ref.robot.kind == reference::free_ && (simultaneous || !human_decides);
  ASSERT_EQ(g.decides(Agent::human), human_decides) << where;
  ASSERT_EQ(g.decides(Agent::robot), robot_decides) << where;
  const bool open0 = ref.human_open();
  for (Agent a : kAgents) {
    const bool decides = a == Agent::human ? human_decides : robot_decides;
    const auto mask = g.mask(a);
    for (int i = 0; i < g.layout().num_actions; ++i) {
      const AssemblyAction act = action_at(i, g.layout().n);
      const bool legal = decides ? ref.legal(a == Agent::human, to_reference(act), open0) : i == 0;
      // The robot's mask is the rules less the shield's stalling moves; the refusal is the rules.
      const bool shielded = decides && a == Agent::robot && ref.robot_stalls(to_reference(act));
      ASSERT_EQ(mask[i] != 0, legal && !shielded) << where << " " << name_of(a) << " " << token_of(act, g.task());
      if (decides) {
        ASSERT_EQ(g.refusal(a, act) == Refusal::none, legal) << where << " " << token_of(act, g.task());
        if (a == Agent::robot) {
          ASSERT_EQ(robot_stalls(g.layout(), g.state(), g.view(), act), shielded) << where << " " << token_of(act, g.task());
        }
      }
    }
    const std::vector<float> expected = ref.observation(a == Agent::human);
    const auto obs = g.observation(a);
    ASSERT_EQ(obs.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) ASSERT_EQ(obs[i], expected[i]) << where << " " << name_of(a) << " feature " << i;
  }
}

class AssemblyRandomPlay : public ::testing::TestWithParam<Setting> {};

TEST_P(AssemblyRandomPlay, MatchesTheReferenceOnEveryStep) {
  const Setting& s = GetParam();
  const AssemblyTask task = testing::with_budget(s.task, s.mistakes, s.delay, s.turns, s.hold);
  std::mt19937_64 rng(1234 + s.mistakes * 10 + s.delay);
  int terminated = 0, mistakes = 0, holds = 0, conflicts = 0, delays = 0;
  for (int episode = 0; episode < kEpisodesPerSetting; ++episode) {
    AssemblyGame game(task);
    reference::Game ref(task);
    double returns[2] = {0, 0};
    for (int step = 0; !game.over(); ++step) {
      const std::string where = "episode " + std::to_string(episode) + " step " + std::to_string(step);
      expect_same(game, ref, where);
      if (::testing::Test::HasFatalFailure()) return;
      AssemblyAction act[2];
      for (Agent a : kAgents) {
        if (!game.decides(a)) continue;
        // Every move the rules allow, the shield's stalling ones included, so that they are played too.
        std::vector<int> legal;
        for (int i = 0; i < game.layout().num_actions; ++i)
          if (game.refusal(a, action_at(i, game.layout().n)) == Refusal::none) legal.push_back(i);
        ASSERT_FALSE(legal.empty()) << where;
        act[index_of(a)] = action_at(legal[rng() % legal.size()], game.layout().n);
      }
      const bool rd = game.decides(Agent::robot), hd = game.decides(Agent::human);
      const int t0 = game.state().t;
      const AssemblyStepOutcome& out = game.step(act[0], act[1]);
      for (int i = 0; i < out.count; ++i) {
        mistakes += out.records[i].event == AssemblyEvent::mistake;
        holds += out.records[i].event == AssemblyEvent::hold;
        conflicts += out.records[i].conflict;
        delays += out.records[i].event == AssemblyEvent::delay;
      }
      // The reference: the same decisions, then one unit at a time until someone is free.
      const reference::Act r = to_reference(act[0]), h = to_reference(act[1]);
      ref.decide(rd ? &r : nullptr, hd ? &h : nullptr);
      while (ref.robot.kind != reference::free_ && ref.human.kind != reference::free_ && !ref.complete() &&
             ref.t < task.rules.max_time)
        ref.tick();
      // Time is the only reward: the robot pays each unit, the adversary earns it.
      ASSERT_EQ(out.elapsed, ref.t - t0) << where;
      ASSERT_EQ(out.reward[0], -out.elapsed);
      ASSERT_EQ(out.reward[1], out.elapsed);
      returns[0] += out.reward[0];
      returns[1] += out.reward[1];
      ASSERT_EQ(out.terminated, ref.complete()) << where;
      ASSERT_EQ(out.truncated, !ref.complete() && ref.t >= task.rules.max_time) << where;
      ASSERT_LE(game.state().t, task.rules.max_time);
    }
    expect_same(game, ref, "episode end");
    if (::testing::Test::HasFatalFailure()) return;
    EXPECT_EQ(game.state().returns[0], returns[0]);
    EXPECT_EQ(game.state().returns[0], -game.state().t);  // the return is minus the makespan
    EXPECT_EQ(game.state().mistakes_left, ref.k);
    terminated += game.state().terminated;
  }
  // The settings do what they say: mistakes happen only with a budget, holds only when allowed.
  EXPECT_GT(terminated, 0);
  EXPECT_EQ(mistakes > 0, s.mistakes > 0);
  EXPECT_EQ(holds > 0, s.hold);
  EXPECT_EQ(delays > 0, s.delay > 0);
  if (std::string(s.turns) == "alternating") {
    EXPECT_EQ(conflicts, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(AllSettings, AssemblyRandomPlay, ::testing::ValuesIn(every_setting()),
                         [](const ::testing::TestParamInfo<Setting>& info) {
                           std::ostringstream os;
                           PrintTo(info.param, &os);
                           std::string s = os.str();
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

}  // namespace
}  // namespace rarl

// The shared random-play harness (OpenSpiel style): thousands of episodes under every
// combination of rule settings and modes, checking the invariants of the game on every step
// against the plain reference implementation.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <ostream>
#include <vector>

#include "kinds/grid/grid_game.hpp"
#include "random_policy.hpp"
#include "reference_game.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

struct Settings {
  const char* task;
  GridMode mode;
  const char* turns;
  const char* explored_by;
  const char* collision_reward_to;
  const char* episode_ends_when;
};

std::string settings_text(const Settings& s) {
  return std::string(s.task) + "_" + std::string(name_of(s.mode)) + "_" + s.turns + "_" + s.explored_by + "_" +
         s.collision_reward_to + "_" + s.episode_ends_when;
}

void PrintTo(const Settings& s, std::ostream* os) { *os << settings_text(s); }

std::vector<Settings> every_setting() {
  std::vector<Settings> all;
  for (const char* task : {"workcell", "room"})
    for (GridMode mode : {GridMode::single, GridMode::single_human, GridMode::multi})
      for (const char* turns : {"alternating", "simultaneous"})
        for (const char* explored : {"self", "any"})
          for (const char* collision : {"mover", "both"})
            for (const char* ends : {"all_done", "any_done"})
              all.push_back({task, mode, turns, explored, collision, ends});
  return all;
}

constexpr int kEpisodesPerSetting = 1000;

// The sum of the rewards that a record's events stand for.
double reward_of_events(const GridTask& t, Agent a, const GridRecord& r) {
  double sum = 0;
  if (r.events & kIllegal) sum += t.rewards.illegal[a];
  if (r.events & kIdle) sum += t.rewards.idle[a];
  if (r.events & kMove) sum += t.rewards.move[a];
  if (r.events & kExplored) sum += t.rewards.explored[a];
  if (r.events & kCollision) sum += t.rewards.collision[a];
  if (r.events & kTerminal) sum += t.terminal(r.terminal)->reward[a];
  return sum;
}

// Bounds on one agent's episode return implied by the rules: each step pays one action's
// events plus at most one received collision; each terminal pays at most once.
std::pair<double, double> return_bounds(const GridTask& t, Agent a) {
  const auto& w = t.rewards;
  const double options[] = {w.illegal[a], w.idle[a], w.collision[a], w.move[a], w.move[a] + w.explored[a]};
  double lo = *std::min_element(std::begin(options), std::end(options)) + std::min(0.0, w.collision[a]);
  double hi = *std::max_element(std::begin(options), std::end(options)) + std::max(0.0, w.collision[a]);
  lo = std::min(lo, 0.0) * t.rules.max_steps;
  hi = std::max(hi, 0.0) * t.rules.max_steps;
  for (const auto& term : t.terminals) {
    lo += std::min(0.0, term.reward[a]);
    hi += std::max(0.0, term.reward[a]);
  }
  return {lo, hi};
}

class GridRandomPlay : public ::testing::TestWithParam<Settings> {};

TEST_P(GridRandomPlay, InvariantsHoldAndTheReferenceAgrees) {
  const auto [task_name, mode, turns, explored_by, collision_to, ends_when] = GetParam();
  const bool room = std::string(task_name) == "room";
  const std::initializer_list<Override> overrides = {{"rules.turns", turns},
                                                     {"rules.explored_by", explored_by},
                                                     {"rules.collision_reward_to", collision_to},
                                                     {"rules.episode_ends_when", ends_when},
                                                     {"rules.max_steps", room ? "12" : "60"}};
  const GridTask task = room ? testing::task_from(testing::kRoom, overrides) : testing::workcell(overrides);
  GridGame game(task, mode);
  testing::ReferenceGame ref(task, mode);
  testing::RandomPolicy policy[kNumAgents] = {{game.layout(), 11}, {game.layout(), 23}};
  const double f = mode == GridMode::multi ? task.rules.robot_minus_human_fraction : 0.0;
  int terminated = 0, truncated = 0, collisions = 0;

  for (int episode = 0; episode < kEpisodesPerSetting; ++episode) {
    game.reset();
    ref.reset();
    for (auto& p : policy) p.set_guidance((episode % 4) * 0.3);
    while (!game.over()) {
      const GridAction robot = policy[0].act(game.cell(Agent::robot));
      const GridAction human = policy[1].act(game.cell(Agent::human));
      const GridStepOutcome& out = game.step(robot, human);
      const auto expected = ref.step(robot, human);
      for (Agent a : kAgents) {
        const int i = index_of(a);
        const GridRecord& r = out.agent[i];
        ASSERT_EQ(r.acted, expected[i].acted);
        if (!r.acted) {
          ASSERT_EQ(r.reward, 0.0);
          continue;
        }
        ASSERT_EQ(r.from, expected[i].from);
        ASSERT_EQ(r.to, expected[i].to);
        ASSERT_EQ(r.events, expected[i].events) << "agent " << name_of(a) << " step " << game.state().time_step;
        ASSERT_EQ(r.terminal, expected[i].terminal);
        ASSERT_DOUBLE_EQ(r.reward, expected[i].reward);
        ASSERT_DOUBLE_EQ(r.reward, reward_of_events(task, a, r));
        collisions += (r.events & kCollision) != 0;
      }
      const GridRecord& rr = out.agent[0];
      if (rr.acted) {
        ASSERT_DOUBLE_EQ(rr.shaped_reward, rr.reward - f * out.agent[1].reward);
      }
      ASSERT_EQ(game.state().terminated, ref.terminated());
      ASSERT_EQ(game.state().truncated, ref.truncated());
      ASSERT_LE(game.state().time_step, task.rules.max_steps);
      ASSERT_EQ(game.state().truncated, !game.state().terminated && game.state().time_step == task.rules.max_steps);
      // Agents never share a cell.
      if (game.cell(Agent::robot) >= 0) {
        ASSERT_NE(game.cell(Agent::robot), game.cell(Agent::human));
      }
      for (Agent a : kAgents) {
        ASSERT_EQ(game.cell(a), ref.cell(index_of(a)));
        if (!game.layout().is_present(a)) continue;
        const std::vector<float> obs = ref.observation(index_of(a));
        const auto got = game.observation(a);
        ASSERT_TRUE(std::equal(obs.begin(), obs.end(), got.begin(), got.end())) << "observation of " << name_of(a);
      }
    }
    terminated += game.state().terminated;
    truncated += game.state().truncated;
    for (Agent a : game.layout().agents()) {
      const auto [lo, hi] = return_bounds(task, a);
      ASSERT_GE(game.state().returns[index_of(a)], lo);
      ASSERT_LE(game.state().returns[index_of(a)], hi);
    }
  }
  // The harness must actually reach both endings (and, with two agents, collisions).
  EXPECT_GT(terminated, 0);
  EXPECT_GT(truncated, 0);
  if (mode == GridMode::multi) {
    EXPECT_GT(collisions, 0);
  }
}

std::string settings_name(const ::testing::TestParamInfo<Settings>& info) {
  std::string s = settings_text(info.param);
  std::replace(s.begin(), s.end(), '-', '_');
  return s;
}

INSTANTIATE_TEST_SUITE_P(EverySetting, GridRandomPlay, ::testing::ValuesIn(every_setting()), settings_name);

}  // namespace
}  // namespace rarl

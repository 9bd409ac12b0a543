// The grid's batch equals N single games in what only the grid has (shaped rewards, the
// terminals reached, agents leaving the grid), besides what every kind's batch must do
// (test_kinds.cpp): same observations, rewards and flags, auto-reset into the next episode, and
// the ended episode's final observation and statistics kept.
#include <gtest/gtest.h>

#include <algorithm>

#include "kinds/grid/grid_game.hpp"
#include "kinds/grid/grid_vec_game.hpp"
#include "random_policy.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

void expect_batch_equals_singles(const GridTask& task, GridMode mode) {
  constexpr int kGames = 7;
  constexpr int kSteps = 3000;
  GridVecGame batch(task, mode, kGames);
  std::vector<GridGame> singles(kGames, GridGame(task, mode));
  const int n = batch.num_agents();
  const int obs = batch.observation_size();
  ASSERT_EQ(n, mode == GridMode::multi ? 2 : 1);
  std::vector<testing::RandomPolicy> policies;
  for (int i = 0; i < kGames * n; ++i) policies.emplace_back(batch.layout(), 100 + i), policies.back().set_guidance(0.3 * (i % 4));
  std::vector<int32_t> actions(kGames * n);
  int episodes = 0;

  for (int step = 0; step < kSteps; ++step) {
    for (int i = 0; i < kGames; ++i)
      for (int s = 0; s < n; ++s) actions[i * n + s] = static_cast<int32_t>(policies[i * n + s].act(singles[i].cell(batch.agents()[s])));
    batch.step(actions);
    for (int i = 0; i < kGames; ++i) {
      GridGame& g = singles[i];
      GridAction joint[kNumAgents] = {GridAction::wait, GridAction::wait};
      for (int s = 0; s < n; ++s) joint[index_of(batch.agents()[s])] = static_cast<GridAction>(actions[i * n + s]);
      const GridStepOutcome out = g.step(joint[0], joint[1]);
      ASSERT_EQ(batch.terminated()[i], g.state().terminated);
      ASSERT_EQ(batch.truncated()[i], g.state().truncated);
      for (int s = 0; s < n; ++s) {
        const Agent a = batch.agents()[s];
        const GridRecord& r = out.agent[index_of(a)];
        const size_t k = static_cast<size_t>(i) * n + s;
        ASSERT_FLOAT_EQ(batch.rewards()[k], static_cast<float>(r.reward));
        ASSERT_FLOAT_EQ(batch.shaped_rewards()[k], static_cast<float>(r.shaped_reward));
        ASSERT_EQ(batch.acted()[k], r.acted);
        ASSERT_EQ(batch.agent_done()[k], (r.events & kDone) != 0);
      }
      if (g.over()) {
        ++episodes;
        ASSERT_EQ(batch.episode_lengths()[i], g.state().time_step);
        for (int s = 0; s < n; ++s) {
          const Agent a = batch.agents()[s];
          const size_t k = static_cast<size_t>(i) * n + s;
          ASSERT_FLOAT_EQ(batch.episode_returns()[k], static_cast<float>(g.state().returns[index_of(a)]));
          ASSERT_FLOAT_EQ(batch.episode_shaped_returns()[k], static_cast<float>(g.state().shaped_returns[index_of(a)]));
          ASSERT_EQ(batch.episode_terminals()[k], g.state().agent[index_of(a)].last_terminal);
          const auto final_obs = batch.final_observations().subspan(k * obs, obs);
          const auto expected = g.observation(a);
          ASSERT_TRUE(std::equal(final_obs.begin(), final_obs.end(), expected.begin()));
        }
        g.reset();
      }
      for (int s = 0; s < n; ++s) {
        const size_t k = static_cast<size_t>(i) * n + s;
        const auto got = batch.observations().subspan(k * obs, obs);
        const auto expected = g.observation(batch.agents()[s]);
        ASSERT_TRUE(std::equal(got.begin(), got.end(), expected.begin())) << "game " << i << " step " << step;
      }
    }
  }
  EXPECT_GT(episodes, kGames);  // several auto-resets happened in every run
}

TEST(GridVecGame, EqualsSingleGamesRobotAlone) { expect_batch_equals_singles(testing::workcell(), GridMode::single); }
TEST(GridVecGame, EqualsSingleGamesHumanAlone) { expect_batch_equals_singles(testing::workcell(), GridMode::single_human); }
TEST(GridVecGame, EqualsSingleGamesMulti) {
  expect_batch_equals_singles(testing::workcell({{"rules.max_steps", "40"}}), GridMode::multi);
}
TEST(GridVecGame, EqualsSingleGamesSimultaneousRoom) {
  expect_batch_equals_singles(testing::task_from(testing::kRoom, {{"rules.turns", "simultaneous"}}), GridMode::multi);
}

TEST(GridVecGame, LayoutOfBuffers) {
  GridVecGame batch(testing::workcell(), GridMode::multi, 3);
  EXPECT_EQ(batch.observations().size(), 3u * 2 * 4 * 15 * 7);
  EXPECT_EQ(batch.rewards().size(), 6u);
  EXPECT_EQ(batch.terminated().size(), 3u);
  EXPECT_EQ(batch.agents()[0], Agent::robot);
  EXPECT_EQ(batch.agents()[1], Agent::human);
  std::vector<int32_t> wrong_size(5, static_cast<int32_t>(GridAction::wait));
  EXPECT_THROW(batch.step(wrong_size), std::invalid_argument);
  std::vector<int32_t> no_such_action(6, kGridActions);
  EXPECT_THROW(batch.step(no_such_action), std::invalid_argument);
}

// Every action is legal for an agent on the grid; a done agent's only action is wait.
TEST(GridVecGame, ADoneAgentOnlyWaits) {
  GridVecGame batch(testing::task_from(testing::kCorridor), GridMode::multi, 1);
  const auto wait = static_cast<int32_t>(GridAction::wait), down = static_cast<int32_t>(GridAction::down);
  const auto right = static_cast<int32_t>(GridAction::right);
  batch.step(std::vector<int32_t>{right, wait});  // robot 1 -> 2
  batch.step(std::vector<int32_t>{down, wait});   // robot 2 -> 4, the designated terminal: done
  ASSERT_EQ(batch.agent_done()[0], 1);
  ASSERT_FALSE(batch.terminated()[0]);  // the human is still on the grid
  for (int slot = 0; slot < 2; ++slot) {
    const auto m = batch.action_masks().subspan(static_cast<size_t>(slot) * kGridActions, kGridActions);
    EXPECT_EQ(batch.deciding()[slot], slot == 1);
    EXPECT_EQ(std::count(m.begin(), m.end(), 1), slot == 1 ? kGridActions : 1);
    EXPECT_EQ(m[wait], 1);
  }
}

}  // namespace
}  // namespace rarl

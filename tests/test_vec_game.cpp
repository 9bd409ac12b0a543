// The batched game equals N single games: same observations, rewards and flags, auto-reset
// into the next episode, and the ended episode's final observation and statistics kept.
#include <gtest/gtest.h>

#include <algorithm>

#include "game/game.hpp"
#include "game/vec_game.hpp"
#include "random_policy.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

void expect_batch_equals_singles(const Task& task, Mode mode) {
  constexpr int kGames = 7;
  constexpr int kSteps = 3000;
  VecGame batch(task, mode, kGames);
  std::vector<Game> singles(kGames, Game(task, mode));
  const int n = batch.num_agents();
  const int obs = batch.observation_size();
  ASSERT_EQ(n, mode == Mode::multi ? 2 : 1);
  std::vector<testing::RandomPolicy> policies;
  for (int i = 0; i < kGames * n; ++i) policies.emplace_back(batch.layout(), 100 + i), policies.back().set_guidance(0.3 * (i % 4));
  std::vector<Action> actions(kGames * n);
  int episodes = 0;

  for (int step = 0; step < kSteps; ++step) {
    for (int i = 0; i < kGames; ++i)
      for (int s = 0; s < n; ++s) actions[i * n + s] = policies[i * n + s].act(singles[i].cell(batch.agents()[s]));
    batch.step(actions);
    for (int i = 0; i < kGames; ++i) {
      Game& g = singles[i];
      Action joint[kNumAgents] = {Action::wait, Action::wait};
      for (int s = 0; s < n; ++s) joint[index_of(batch.agents()[s])] = actions[i * n + s];
      const StepOutcome out = g.step(joint[0], joint[1]);
      ASSERT_EQ(batch.terminated()[i], g.state().terminated);
      ASSERT_EQ(batch.truncated()[i], g.state().truncated);
      for (int s = 0; s < n; ++s) {
        const Agent a = batch.agents()[s];
        const AgentRecord& r = out.agent[index_of(a)];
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

TEST(VecGame, EqualsSingleGamesRobotAlone) { expect_batch_equals_singles(testing::workcell(), Mode::single); }
TEST(VecGame, EqualsSingleGamesHumanAlone) { expect_batch_equals_singles(testing::workcell(), Mode::single_human); }
TEST(VecGame, EqualsSingleGamesMulti) {
  expect_batch_equals_singles(testing::workcell({{"rules.max_steps", "40"}}), Mode::multi);
}
TEST(VecGame, EqualsSingleGamesSimultaneousRoom) {
  expect_batch_equals_singles(testing::task_from(testing::kRoom, {{"rules.turns", "simultaneous"}}), Mode::multi);
}

TEST(VecGame, LayoutOfBuffers) {
  VecGame batch(testing::workcell(), Mode::multi, 3);
  EXPECT_EQ(batch.observations().size(), 3u * 2 * 4 * 15 * 7);
  EXPECT_EQ(batch.rewards().size(), 6u);
  EXPECT_EQ(batch.terminated().size(), 3u);
  EXPECT_EQ(batch.agents()[0], Agent::robot);
  EXPECT_EQ(batch.agents()[1], Agent::human);
  std::vector<Action> wrong_size(5, Action::wait);
  EXPECT_THROW(batch.step(wrong_size), std::invalid_argument);
}

}  // namespace
}  // namespace rarl

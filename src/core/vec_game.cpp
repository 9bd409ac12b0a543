#include "core/vec_game.hpp"

#include <algorithm>
#include <stdexcept>

namespace rarl {

VecGame::VecGame(int num_games, std::span<const Agent> agents, int observation_size, int num_actions)
    : num_games_(num_games), agents_(agents.begin(), agents.end()), obs_size_(observation_size), num_actions_(num_actions) {
  if (num_games < 1) throw std::invalid_argument("a batch needs at least one game");
  const size_t games = static_cast<size_t>(num_games), slots = games * agents_.size();
  observations_.assign(slots * obs_size_, 0);
  final_observations_.assign(slots * obs_size_, 0);
  masks_.assign(slots * num_actions_, 1);
  deciding_.assign(slots, 1);
  rewards_.assign(slots, 0);
  shaped_.assign(slots, 0);
  acted_.assign(slots, 0);
  agent_done_.assign(slots, 0);
  episode_returns_.assign(slots, 0);
  episode_shaped_.assign(slots, 0);
  terminated_.assign(games, 0);
  truncated_.assign(games, 0);
  episode_lengths_.assign(games, 0);
}

void VecGame::reset() {
  for (int i = 0; i < num_games_; ++i) start_episode(i);
}

void VecGame::step(std::span<const int32_t> actions) {
  const size_t slots = agents_.size();
  if (actions.size() != static_cast<size_t>(num_games_) * slots)
    throw std::invalid_argument("VecGame::step needs one action per game and slot");
  for (const int32_t a : actions)
    if (a < 0 || a >= num_actions_) throw std::invalid_argument("VecGame::step: no such action");
  const size_t obs = static_cast<size_t>(obs_size_);
  for (int i = 0; i < num_games_; ++i) {
    const StepEnd end = play_step(i, actions.subspan(row(i), slots));
    terminated_[i] = end.terminated;
    truncated_[i] = end.truncated;
    if (!end.terminated && !end.truncated) continue;
    // Auto-reset: keep what the learner needs of the ended episode, then start the next.
    std::copy_n(observations_.begin() + row(i) * obs, slots * obs, final_observations_.begin() + row(i) * obs);
    end_episode(i);
    start_episode(i);
  }
}

}  // namespace rarl

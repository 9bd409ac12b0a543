#include "core/vec_game.hpp"

#include <algorithm>
#include <stdexcept>

namespace rarl {

VecGame::VecGame(int num_games, std::span<const Agent> agents, int observation_size, int num_actions, bool shaping)
    : num_games_(num_games),
      agents_(agents.begin(), agents.end()),
      slots_(static_cast<int>(agents.size())),
      obs_size_(observation_size),
      num_actions_(num_actions),
      shaping_(shaping) {
  if (num_games < 1) throw std::invalid_argument("a batch needs at least one game");
  const size_t games = static_cast<size_t>(num_games), slots = games * agents_.size();
  observations_.assign(slots * obs_size_, 0);
  final_observations_.assign(slots * obs_size_, 0);
  masks_.assign(slots * num_actions_, 1);
  deciding_.assign(slots, 1);
  rewards_.assign(slots, 0);
  if (shaping) shaped_.assign(slots, 0);
  acted_.assign(slots, 0);
  agent_done_.assign(slots, 0);
  episode_returns_.assign(slots, 0);
  if (shaping) episode_shaped_.assign(slots, 0);
  terminated_.assign(games, 0);
  truncated_.assign(games, 0);
  episode_lengths_.assign(games, 0);
}

void VecGame::check_actions(std::span<const int32_t> actions) const {
  if (actions.size() != static_cast<size_t>(num_games_) * slots_)
    throw std::invalid_argument("VecGame::step needs one action per game and slot");
  uint32_t largest = 0;  // as unsigned, a negative index is the largest: one pass the compiler vectorises
  for (const int32_t a : actions) largest = std::max(largest, static_cast<uint32_t>(a));
  if (!actions.empty() && largest >= static_cast<uint32_t>(num_actions_)) throw std::invalid_argument("VecGame::step: no such action");
}

}  // namespace rarl

#pragma once
// The bookkeeping every batch of games shares, written once (EnvPool's StateBuffer is the
// model): the buffers of the BatchedGame interface, the loop over games, and the auto-reset of a
// game whose episode ended: its last observation kept in final_observations and its statistics
// written before the next episode starts in the same step. A kind's batch writes only how one
// game starts an episode and plays a step, into the rows of that game. Nothing here allocates
// after construction.
#include <cstdint>
#include <span>
#include <vector>

#include "core/batched_game.hpp"

namespace rarl {

class VecGame : public BatchedGame {
 public:
  int num_games() const final { return num_games_; }
  std::span<const Agent> agents() const final { return agents_; }
  int observation_size() const final { return obs_size_; }
  int num_actions() const final { return num_actions_; }

  void reset() final;
  // One action per game and slot, each an index below num_actions() (std::invalid_argument
  // otherwise, before any game moves).
  void step(std::span<const int32_t> actions) final;

  std::span<const float> observations() const final { return observations_; }
  std::span<const uint8_t> action_masks() const final { return masks_; }
  std::span<const uint8_t> deciding() const final { return deciding_; }
  std::span<const float> rewards() const final { return rewards_; }
  std::span<const float> shaped_rewards() const final { return shaped_; }
  std::span<const uint8_t> acted() const final { return acted_; }
  std::span<const uint8_t> agent_done() const final { return agent_done_; }
  std::span<const uint8_t> terminated() const final { return terminated_; }
  std::span<const uint8_t> truncated() const final { return truncated_; }
  std::span<const float> final_observations() const final { return final_observations_; }
  std::span<const float> episode_returns() const final { return episode_returns_; }
  std::span<const float> episode_shaped_returns() const final { return episode_shaped_; }
  std::span<const int32_t> episode_lengths() const final { return episode_lengths_; }

 protected:
  // `agents`: the slots, in order; masks start all legal and every slot deciding.
  VecGame(int num_games, std::span<const Agent> agents, int observation_size, int num_actions);

  struct StepEnd {
    bool terminated = false, truncated = false;
  };
  // The kind's part. start_episode: a new episode in `game`, its observation, mask and deciding
  // rows written. play_step: one step of `game` with one action per slot; it writes the game's
  // reward, shaped-reward, acted and agent-done rows and, when the episode goes on, its
  // observation, mask and deciding rows. end_episode: the statistics of the episode that just
  // ended (returns, shaped returns, length and the kind's own), before it starts anew.
  virtual void start_episode(int game) = 0;
  virtual StepEnd play_step(int game, std::span<const int32_t> actions) = 0;
  virtual void end_episode(int game) = 0;

  size_t row(int game) const { return static_cast<size_t>(game) * agents_.size(); }  // [game][slot] index of slot 0
  float* observation_row(int game, int slot) { return observations_.data() + (row(game) + slot) * obs_size_; }
  uint8_t* mask_row(int game, int slot) { return masks_.data() + (row(game) + slot) * num_actions_; }

  // The buffers, [game][slot]... as the interface describes them; the kinds write their rows.
  std::vector<float> observations_, final_observations_;
  std::vector<uint8_t> masks_, deciding_;
  std::vector<float> rewards_, shaped_;
  std::vector<uint8_t> acted_, agent_done_, terminated_, truncated_;
  std::vector<float> episode_returns_, episode_shaped_;
  std::vector<int32_t> episode_lengths_;

 private:
  int num_games_;
  std::vector<Agent> agents_;
  int obs_size_, num_actions_;
};

}  // namespace rarl

#pragma once
// The bookkeeping every batch of games shares, written once (EnvPool's StateBuffer is the
// model): the buffers of the BatchedGame interface, the loop over games, and the auto-reset of a
// game whose episode ended: its last observation kept in final_observations and its statistics
// written before the next episode starts in the same step. A kind's batch (KindVecGame :
// VecGameOf<KindVecGame>) writes only how one game starts an episode and plays a step, into the
// rows of that game; the loop calls it directly, so nothing is paid per game for the sharing.
// Nothing here allocates after construction.
#include <algorithm>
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

  std::span<const float> observations() const final { return observations_; }
  std::span<const uint8_t> action_masks() const final { return masks_; }
  std::span<const uint8_t> deciding() const final { return deciding_; }
  std::span<const float> rewards() const final { return rewards_; }
  std::span<const float> shaped_rewards() const final { return shaping_ ? shaped_ : rewards_; }
  std::span<const uint8_t> acted() const final { return acted_; }
  std::span<const uint8_t> agent_done() const final { return agent_done_; }
  std::span<const uint8_t> terminated() const final { return terminated_; }
  std::span<const uint8_t> truncated() const final { return truncated_; }
  std::span<const float> final_observations() const final { return final_observations_; }
  std::span<const float> episode_returns() const final { return episode_returns_; }
  std::span<const float> episode_shaped_returns() const final { return shaping_ ? episode_shaped_ : episode_returns_; }
  std::span<const int32_t> episode_lengths() const final { return episode_lengths_; }

 protected:
  // `agents`: the slots, in order; masks start all legal and every slot deciding. A kind without
  // `shaping` learns from the rewards themselves, and writes no shaped rows.
  VecGame(int num_games, std::span<const Agent> agents, int observation_size, int num_actions, bool shaping);

  // One action per game and slot, each an index below num_actions(): std::invalid_argument
  // otherwise, before any game moves.
  void check_actions(std::span<const int32_t> actions) const;
  // The ended episode's last observation, kept before game `game` starts anew.
  void keep_final_observations(int game) {
    const size_t first = row(game) * obs_size_;
    std::copy_n(observations_.begin() + first, slots_ * obs_size_, final_observations_.begin() + first);
  }

  int slots() const { return slots_; }  // = num_agents()
  size_t row(int game) const { return static_cast<size_t>(game) * slots_; }  // [game][slot] index of slot 0
  float* observation_row(int game, int slot) { return observations_.data() + (row(game) + slot) * obs_size_; }
  uint8_t* mask_row(int game, int slot) { return masks_.data() + (row(game) + slot) * num_actions_; }

  // The buffers, [game][slot]... as the interface describes them; the kinds write their rows.
  std::vector<float> observations_, final_observations_;
  std::vector<uint8_t> masks_, deciding_;
  std::vector<float> rewards_, shaped_;  // shaped_ empty without shaping
  std::vector<uint8_t> acted_, agent_done_, terminated_, truncated_;
  std::vector<float> episode_returns_, episode_shaped_;  // episode_shaped_ empty without shaping
  std::vector<int32_t> episode_lengths_;

 private:
  int num_games_;
  std::vector<Agent> agents_;
  int slots_, obs_size_, num_actions_;
  bool shaping_;
};

// The loop of a kind's batch `Game`, which supplies (privately, befriending this class):
//   void start_episode(int game)      a new episode in `game`: its observation, mask and deciding
//                                     rows written
//   StepEnd play_step(int game, const int32_t* actions)
//                                     one step of `game`, one action per slot: its reward,
//                                     shaped-reward, acted and agent-done rows written and, when
//                                     the episode goes on, its observation, mask and deciding rows
//   void end_episode(int game)        the statistics of the episode that just ended (returns,
//                                     shaped returns, length and the kind's own), before it
//                                     starts anew
//
// A kind's file instantiates it (template class VecGameOf<Game>;) after its step, so that the
// loop inlines it; its header declares that instantiation extern.
template <class Game>
class VecGameOf : public VecGame {
 public:
  void reset() final;
  void step(std::span<const int32_t> actions) final;

 protected:
  using VecGame::VecGame;
  struct StepEnd {
    bool terminated = false, truncated = false;
  };

 private:
  Game& game() { return static_cast<Game&>(*this); }
};

template <class Game>
void VecGameOf<Game>::reset() {
  for (int i = 0; i < num_games(); ++i) game().start_episode(i);
}

template <class Game>
void VecGameOf<Game>::step(std::span<const int32_t> actions) {
  check_actions(actions);
  for (int i = 0; i < num_games(); ++i) {
    const StepEnd end = game().play_step(i, actions.data() + row(i));
    terminated_[i] = end.terminated;
    truncated_[i] = end.truncated;
    if (!end.terminated && !end.truncated) continue;
    // Auto-reset: keep what the learner needs of the ended episode, then start the next.
    keep_final_observations(i);
    game().end_episode(i);
    game().start_episode(i);
  }
}

}  // namespace rarl

#pragma once
// N games stepped together, the interface learning uses (EnvPool style): every output lives in
// a flat structure-of-arrays buffer owned by the batch, a game that ends resets itself in the
// same step, and `terminated` and `truncated` are reported apart. Agents are indexed by slot:
// the present agents in the order of Layout::agents() (robot first). step() never allocates.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "game/batched_game.hpp"
#include "game/episode.hpp"
#include "game/layout.hpp"
#include "util/random.hpp"

namespace rarl {

class VecGame final : public BatchedGame {
 public:
  VecGame(const Task& task, Mode mode, int num_games);
  VecGame(std::shared_ptr<const Layout> layout, int num_games);

  int num_games() const override { return num_games_; }
  std::span<const Agent> agents() const override { return agents_; }
  int observation_size() const override { return layout_->obs_size; }
  int num_actions() const override { return kNumActions; }
  const Layout& layout() const { return *layout_; }

  // Exploring starts (a training aid): each episode starts, with probability `probability`,
  // from random distinct open non-terminal cells instead of the task's starts.
  void set_exploring_starts(double probability, uint64_t seed);

  void reset() override;
  // actions: [num_games][num_agents]. The action of an agent that does not act is ignored.
  void step(std::span<const Action> actions);
  void step(std::span<const int32_t> actions) override;  // the same, as action indices

  // After reset() or step(); a game that ended this step already shows its next episode here.
  std::span<const float> observations() const override { return observations_; }  // [game][slot][obs]
  // Every action is legal for an agent on the grid; a done agent's only action is wait.
  std::span<const uint8_t> action_masks() const override { return masks_; }  // [game][slot][action]
  std::span<const uint8_t> deciding() const override { return deciding_; }   // [game][slot]

  // Outputs of the last step:
  std::span<const float> rewards() const override { return rewards_; }            // [game][slot], raw
  std::span<const float> shaped_rewards() const override { return shaped_; }      // [game][slot], to learn from
  std::span<const uint8_t> acted() const override { return acted_; }              // [game][slot]
  std::span<const uint8_t> agent_done() const override { return agent_done_; }    // [game][slot], became done
  std::span<const uint8_t> terminated() const override { return terminated_; }    // [game]
  std::span<const uint8_t> truncated() const override { return truncated_; }      // [game]

  // Valid for the games that ended this step (terminated or truncated):
  std::span<const float> final_observations() const override { return final_observations_; }  // [game][slot][obs]
  std::span<const float> episode_returns() const override { return episode_returns_; }         // [game][slot]
  std::span<const float> episode_shaped_returns() const override { return episode_shaped_; }   // [game][slot]
  std::span<const StateId> episode_terminals() const { return episode_terminals_; }            // [game][slot], 0 = none
  std::span<const int32_t> episode_lengths() const override { return episode_lengths_; }       // [game]

  // Every live episode as bytes, so that training resumes exactly where a checkpoint left it.
  std::string snapshot() const override;
  void restore(std::string_view bytes) override;  // throws std::runtime_error on a size mismatch

  // The live episode of game i (for tests and renders).
  const EpisodeState& episode(int i) const { return states_[i]; }

 private:
  EpisodeBuffers buffers(int game);
  void publish_deciding(int game);

  std::shared_ptr<const Layout> layout_;
  int num_games_;
  std::vector<Agent> agents_;
  std::vector<EpisodeState> states_;
  std::vector<uint64_t> visited_;  // [game][agent][words]
  std::vector<float> observations_, final_observations_;
  std::vector<float> rewards_, shaped_, episode_returns_, episode_shaped_;
  std::vector<uint8_t> acted_, agent_done_, terminated_, truncated_;
  std::vector<uint8_t> masks_, deciding_;
  std::vector<Action> int_actions_;  // step(int32_t) converts into this, allocated once
  std::vector<StateId> episode_terminals_;
  std::vector<int32_t> episode_lengths_;
  StepOutcome outcome_;
  uint64_t explore_threshold_ = 0;  // exploring start when the next random number is below it
  SplitMix64 rng_;                  // part of the snapshot

  void reset_game(int i, const EpisodeBuffers& b);
};

}  // namespace rarl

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

#include "game/episode.hpp"
#include "game/layout.hpp"

namespace rarl {

class VecGame {
 public:
  VecGame(const Task& task, Mode mode, int num_games);
  VecGame(std::shared_ptr<const Layout> layout, int num_games);

  int num_games() const { return num_games_; }
  int num_agents() const { return static_cast<int>(agents_.size()); }
  std::span<const Agent> agents() const { return agents_; }
  int observation_size() const { return layout_->obs_size; }
  const Layout& layout() const { return *layout_; }

  // Exploring starts (a training aid): each episode starts, with probability `probability`,
  // from random distinct open non-terminal cells instead of the task's starts.
  void set_exploring_starts(double probability, uint64_t seed);

  void reset();
  // actions: [num_games][num_agents]. The action of an agent that does not act is ignored.
  void step(std::span<const Action> actions);

  // After reset() or step(); a game that ended this step already shows its next episode here.
  std::span<const float> observations() const { return observations_; }  // [game][slot][obs]

  // Outputs of the last step:
  std::span<const float> rewards() const { return rewards_; }            // [game][slot], raw
  std::span<const float> shaped_rewards() const { return shaped_; }      // [game][slot], to learn from
  std::span<const uint8_t> acted() const { return acted_; }              // [game][slot]
  std::span<const uint8_t> agent_done() const { return agent_done_; }    // [game][slot], became done
  std::span<const uint8_t> terminated() const { return terminated_; }    // [game]
  std::span<const uint8_t> truncated() const { return truncated_; }      // [game]

  // Valid for the games that ended this step (terminated or truncated):
  std::span<const float> final_observations() const { return final_observations_; }  // [game][slot][obs]
  std::span<const float> episode_returns() const { return episode_returns_; }         // [game][slot]
  std::span<const float> episode_shaped_returns() const { return episode_shaped_; }   // [game][slot]
  std::span<const StateId> episode_terminals() const { return episode_terminals_; }   // [game][slot], 0 = none
  std::span<const int32_t> episode_lengths() const { return episode_lengths_; }       // [game]

  // Every live episode as bytes, so that training resumes exactly where a checkpoint left it.
  std::string snapshot() const;
  void restore(std::string_view bytes);  // throws std::runtime_error on a size mismatch

  // The live episode of game i (for tests and renders).
  const EpisodeState& episode(int i) const { return states_[i]; }

 private:
  EpisodeBuffers buffers(int game);

  std::shared_ptr<const Layout> layout_;
  int num_games_;
  std::vector<Agent> agents_;
  std::vector<EpisodeState> states_;
  std::vector<uint64_t> visited_;  // [game][agent][words]
  std::vector<float> observations_, final_observations_;
  std::vector<float> rewards_, shaped_, episode_returns_, episode_shaped_;
  std::vector<uint8_t> acted_, agent_done_, terminated_, truncated_;
  std::vector<StateId> episode_terminals_;
  std::vector<int32_t> episode_lengths_;
  StepOutcome outcome_;
  uint64_t explore_threshold_ = 0;  // exploring start when the next random number is below it
  uint64_t rng_ = 0;                // splitmix64 state; part of the snapshot

  void reset_game(int i, const EpisodeBuffers& b);
  uint64_t next_random();
};

}  // namespace rarl

#pragma once
// N assembly games stepped together behind the BatchedGame interface: the shared state of each
// game (operation statuses, missing-predecessor counts), observations and action masks live in
// flat buffers owned by the batch; a game that ends resets itself in the same step.
// With a scripted human the batch plays the human itself and shows the robot alone (one slot):
// each step then runs from one robot decision to the next, the human's decisions in between
// played by the script, their rewards summed. step() never allocates.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "game/assembly/assembly_humans.hpp"
#include "game/assembly/assembly_rules.hpp"
#include "game/batched_game.hpp"
#include "util/random.hpp"

namespace rarl {

class AssemblyVecGame final : public BatchedGame {
 public:
  AssemblyVecGame(const AssemblyTask& task, int num_games);
  // `human`: the script that plays the human (null: the human is a slot of its own); `seed`
  // feeds its random choices.
  AssemblyVecGame(std::shared_ptr<const AssemblyLayout> layout, int num_games,
                  std::shared_ptr<const ScriptedHuman> human = nullptr, uint64_t seed = 0);

  int num_games() const override { return num_games_; }
  std::span<const Agent> agents() const override { return std::span(kAgents).first(slots_); }
  int observation_size() const override { return layout_->obs_size; }
  int num_actions() const override { return layout_->num_actions; }
  const AssemblyLayout& layout() const { return *layout_; }

  void reset() override;
  void step(std::span<const int32_t> actions) override;

  std::span<const float> observations() const override { return observations_; }
  std::span<const uint8_t> action_masks() const override { return masks_; }
  std::span<const uint8_t> deciding() const override { return deciding_; }
  std::span<const float> rewards() const override { return rewards_; }
  std::span<const float> shaped_rewards() const override { return rewards_; }  // no shaping here
  std::span<const uint8_t> acted() const override { return acted_; }
  // Both agents' parts end with the assembly.
  std::span<const uint8_t> agent_done() const override { return agent_done_; }
  std::span<const uint8_t> terminated() const override { return terminated_; }
  std::span<const uint8_t> truncated() const override { return truncated_; }
  std::span<const float> final_observations() const override { return final_observations_; }
  std::span<const float> episode_returns() const override { return episode_returns_; }
  std::span<const float> episode_shaped_returns() const override { return episode_returns_; }
  std::span<const int32_t> episode_lengths() const override { return episode_lengths_; }
  // The makespan of each game that terminated in the last step (t when truncated).
  std::span<const int32_t> episode_times() const { return episode_times_; }

  std::string snapshot() const override;
  void restore(std::string_view bytes) override;

  // The live episode of game i (for tests and reports).
  const AssemblyEpisode& episode(int i) const { return episodes_[i]; }

 private:
  AssemblyBuffers buffers(int game);
  void publish_deciding(int game);
  AssemblyAction scripted_choice(int game, AssemblyAction robot_now);
  // Plays the scripted human's decisions until the robot decides or the episode ends.
  void settle(int game, const AssemblyBuffers& b, double reward[kNumAgents]);

  std::shared_ptr<const AssemblyLayout> layout_;
  int num_games_;
  std::shared_ptr<const ScriptedHuman> human_;
  int slots_;  // agents shown: 2, or 1 with a scripted human
  SplitMix64 rng_;
  std::vector<AssemblyEpisode> episodes_;
  std::vector<uint8_t> status_;    // [game][n]
  std::vector<int16_t> missing_;   // [game][n]
  std::vector<float> observations_, final_observations_;  // [game][slot][obs]
  std::vector<uint8_t> masks_;                             // [game][slot][action]
  std::vector<uint8_t> human_masks_;                       // [game][action], scripted human only
  std::vector<uint8_t> deciding_, acted_, agent_done_, terminated_, truncated_;
  std::vector<float> rewards_, episode_returns_;
  std::vector<int32_t> episode_lengths_, episode_times_;
  AssemblyStepOutcome outcome_;
};

}  // namespace rarl

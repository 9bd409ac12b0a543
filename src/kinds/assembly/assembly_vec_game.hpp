#pragma once
// N assembly games stepped together behind the BatchedGame interface (core/vec_game.hpp keeps
// the batch's books): the shared state of each game (operation statuses, missing-predecessor
// counts) lives in flat buffers owned by the batch. Both agents' parts end with the assembly;
// there is no shaping (the shaped rewards are the rewards).
// With a scripted human the batch plays the human itself and shows the robot alone (one slot):
// each step then runs from one robot decision to the next, the human's decisions in between
// played by the script, their rewards summed. step() never allocates.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/vec_game.hpp"
#include "kinds/assembly/assembly_humans.hpp"
#include "kinds/assembly/assembly_rules.hpp"
#include "util/random.hpp"

namespace rarl {

class AssemblyVecGame final : public VecGameOf<AssemblyVecGame> {
 public:
  AssemblyVecGame(const AssemblyTask& task, int num_games);
  // `human`: the script that plays the human (null: the human is a slot of its own); `seed`
  // feeds its random choices.
  AssemblyVecGame(std::shared_ptr<const AssemblyLayout> layout, int num_games,
                  std::shared_ptr<const ScriptedHuman> human = nullptr, uint64_t seed = 0);

  const AssemblyLayout& layout() const { return *layout_; }
  // The makespan of each game that terminated in the last step (t when truncated).
  std::span<const int32_t> episode_times() const { return episode_times_; }

  std::string snapshot() const override;
  void restore(std::string_view bytes) override;

  // The live episode of game i (for tests and reports).
  const AssemblyEpisode& episode(int i) const { return episodes_[i]; }

 private:
  friend class VecGameOf<AssemblyVecGame>;
  void start_episode(int game);
  StepEnd play_step(int game, const int32_t* actions);
  void end_episode(int game);

  AssemblyBuffers buffers(int game);
  void publish_deciding(int game);
  AssemblyAction scripted_choice(int game, AssemblyAction robot_now);
  // Plays the scripted human's decisions until the robot decides or the episode ends.
  void settle(int game, const AssemblyBuffers& b, double reward[kNumAgents]);

  std::shared_ptr<const AssemblyLayout> layout_;
  std::shared_ptr<const ScriptedHuman> human_;
  SplitMix64 rng_;
  std::vector<AssemblyEpisode> episodes_;
  std::vector<uint8_t> status_;       // [game][n]
  std::vector<int16_t> missing_;      // [game][n]
  std::vector<uint8_t> human_masks_;  // [game][action], scripted human only
  std::vector<int32_t> episode_times_;
  AssemblyStepOutcome outcome_;
};

// The loop is compiled once, beside the step it calls (so that it inlines it).
extern template class VecGameOf<AssemblyVecGame>;

}  // namespace rarl

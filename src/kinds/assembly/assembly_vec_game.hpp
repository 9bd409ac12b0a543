#pragma once
// N assembly games stepped together behind the BatchedGame interface (core/vec_game.hpp keeps
// the batch's books): the shared state of each game (operation statuses, missing-predecessor
// counts) lives in flat buffers owned by the batch. Both agents' parts end with the assembly;
// there is no shaping (the shaped rewards are the rewards).
// With a scripted human the batch plays the human itself and shows the robot alone (one slot):
// each step then runs from one robot decision to the next, the human's decisions in between
// played by the script, their rewards summed. step() never allocates.
//
// A batch of several entries (training across products, or with humans mixed) draws each
// episode's entry, a product and the human it plays with, from its own seeded generator. Of
// several products it lays every game out as the largest: operation rows and actions past a
// product's own are padding (observation 0, mask 0), and each observation ends with one more
// float, the product's index (the graph policy's GraphInput::indexed). Entries that share a
// layout (the same pointer) are the same product.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/vec_game.hpp"
#include "kinds/assembly/assembly_humans.hpp"
#include "kinds/assembly/assembly_rules.hpp"
#include "util/random.hpp"

namespace rarl {

// An entry of a batch: a product, and the human it plays with (entries sharing a layout
// pointer are one product with several humans).
struct AssemblyProduct {
  std::shared_ptr<const AssemblyLayout> layout;
  std::shared_ptr<const ScriptedHuman> human;  // null: the human is a slot of its own
};

class AssemblyVecGame final : public VecGameOf<AssemblyVecGame> {
 public:
  AssemblyVecGame(const AssemblyTask& task, int num_games);
  // `human`: the script that plays the human (null: the human is a slot of its own); `seed`
  // feeds its random choices.
  AssemblyVecGame(std::shared_ptr<const AssemblyLayout> layout, int num_games,
                  std::shared_ptr<const ScriptedHuman> human = nullptr, uint64_t seed = 0);
  // Several entries; all with a scripted human or none.
  AssemblyVecGame(std::vector<AssemblyProduct> entries, int num_games, uint64_t seed);

  const AssemblyLayout& layout(int game = 0) const { return *entries_[entry_[game]].layout; }
  // The product of game i: an index into the distinct layouts, in the order the entries first
  // name them (so, without repeats, into the entries given).
  int product(int game) const { return product_of_[entry_[game]]; }
  int num_products() const { return num_products_; }
  const AssemblyProduct& entry(int game) const { return entries_[entry_[game]]; }
  // The makespan of each game that terminated in the last step (t when truncated).
  std::span<const int32_t> episode_times() const { return episode_times_; }
  // The entry of each game whose episode ended in the last step (the game has drawn its next).
  std::span<const int32_t> episode_entries() const { return episode_entries_; }
  int product_of_entry(int entry) const { return product_of_[entry]; }
  const AssemblyProduct& entry_at(int entry) const { return entries_[entry]; }
  // A curriculum: episodes started from now on draw among the entries of the `count` products
  // of fewest operations (ties in the order given); by default among all entries.
  void draw_among_smallest(int count);

  std::string snapshot() const override;
  void restore(std::string_view bytes) override;

  // The live episode of game i and its operations (for tests, reports and the teacher).
  const AssemblyEpisode& episode(int i) const { return episodes_[i]; }
  AssemblyView view(int i) const {
    return {status_.data() + static_cast<size_t>(i) * width_, missing_.data() + static_cast<size_t>(i) * width_};
  }
  // The robot's mask of game i as its product lays it out (the batch's row may be padded).
  std::span<const uint8_t> robot_mask(int i) const {
    const size_t n = static_cast<size_t>(layout(i).num_actions);
    return {padded() ? own_mask(i, 0) : masks_.data() + row(i) * num_actions(), n};
  }
  // An action of a game's product as an index into the batch's action space.
  int32_t batch_action(AssemblyAction a) const { return action_index(a, width_); }

 private:
  friend class VecGameOf<AssemblyVecGame>;
  void start_episode(int game);
  StepEnd play_step(int game, const int32_t* actions);
  void end_episode(int game);

  bool padded() const { return num_products_ > 1; }
  bool drawn() const { return entries_.size() > 1; }
  AssemblyBuffers buffers(int game);
  void publish(int game);  // padded: the product's observation and mask rows into the game's
  void publish_deciding(int game);
  int32_t product_action(int game, int32_t padded_index) const;
  AssemblyAction scripted_choice(int game, AssemblyAction robot_now);
  // Plays the scripted human's decisions until the robot decides or the episode ends.
  void settle(int game, const AssemblyBuffers& b, double reward[kNumAgents]);

  std::vector<AssemblyProduct> entries_;
  std::vector<int32_t> product_of_;  // [entry]
  int num_products_;
  int width_;  // operations of the largest product: the stride of the per-game buffers
  SplitMix64 rng_, draw_;  // the scripted human's choices; each episode's entry
  std::vector<int32_t> entry_;  // [game]
  std::vector<int32_t> drawable_;  // the entries an episode may draw
  std::vector<AssemblyEpisode> episodes_;
  std::vector<uint8_t> status_;       // [game][width]
  std::vector<int16_t> missing_;      // [game][width]
  std::vector<uint8_t> human_masks_;  // [game][action], scripted human only
  // Padded: each game's rows as its product lays them out ([game][slot][the widest's size]).
  std::vector<float> scratch_obs_;
  std::vector<uint8_t> scratch_masks_;
  float* own_observation(int game, int slot) {
    return scratch_obs_.data() + (static_cast<size_t>(game) * kNumAgents + slot) * assembly_observation_size(width_);
  }
  uint8_t* own_mask(int game, int slot) {
    return scratch_masks_.data() + (static_cast<size_t>(game) * kNumAgents + slot) * num_actions();
  }
  const uint8_t* own_mask(int game, int slot) const { return const_cast<AssemblyVecGame*>(this)->own_mask(game, slot); }
  std::vector<int32_t> episode_times_, episode_entries_;
  AssemblyStepOutcome outcome_;
};

// The loop is compiled once, beside the step it calls (so that it inlines it).
extern template class VecGameOf<AssemblyVecGame>;

}  // namespace rarl

#pragma once
// N grid games stepped together behind the BatchedGame interface (core/vec_game.hpp keeps the
// batch's books): each game's episode state and visited-cell bitsets live in flat buffers owned
// by the batch. Every action is legal for an agent on the grid; a done agent's only action is
// wait. Agents are indexed by slot: the present agents in the order of
// GridLayout::agents() (robot first). step() never allocates.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec_game.hpp"
#include "kinds/grid/grid_layout.hpp"
#include "kinds/grid/grid_rules.hpp"
#include "util/random.hpp"

namespace rarl {

class GridVecGame final : public VecGameOf<GridVecGame> {
 public:
  GridVecGame(const GridTask& task, GridMode mode, int num_games);
  GridVecGame(std::shared_ptr<const GridLayout> layout, int num_games);

  const GridLayout& layout() const { return *layout_; }

  // Exploring starts (a training aid): each episode starts, with probability `probability`,
  // from random distinct open non-terminal cells instead of the task's starts.
  void set_exploring_starts(double probability, uint64_t seed);

  // Valid for the games that ended in the last step: the terminal each slot ended at, 0 = none.
  std::span<const StateId> episode_terminals() const { return episode_terminals_; }  // [game][slot]

  std::string snapshot() const override;
  void restore(std::string_view bytes) override;  // throws std::runtime_error on a size mismatch

  // The live episode of game i (for tests and renders).
  const GridEpisode& episode(int i) const { return states_[i]; }

 private:
  friend class VecGameOf<GridVecGame>;
  void start_episode(int game);
  StepEnd play_step(int game, const int32_t* actions);
  void end_episode(int game);

  GridBuffers buffers(int game);
  void publish_deciding(int game);

  std::shared_ptr<const GridLayout> layout_;
  std::vector<GridEpisode> states_;
  std::vector<uint64_t> visited_;  // [game][agent][words]
  std::vector<StateId> episode_terminals_;
  GridStepOutcome outcome_;
  uint64_t explore_threshold_ = 0;  // exploring start when the next random number is below it
  SplitMix64 rng_;                  // part of the snapshot
};

// The loop is compiled once, beside the step it calls (so that it inlines it).
extern template class VecGameOf<GridVecGame>;

}  // namespace rarl

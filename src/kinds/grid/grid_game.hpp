#pragma once
// One grid game: an episode of the grid world with its own buffers. For scripted rollouts, tests and
// evaluation; learning uses GridVecGame, which steps N of these through the same rules.
#include <memory>
#include <span>
#include <vector>

#include "kinds/grid/grid_layout.hpp"
#include "kinds/grid/grid_rules.hpp"

namespace rarl {

class GridGame {
 public:
  GridGame(const GridTask& task, GridMode mode);
  explicit GridGame(std::shared_ptr<const GridLayout> layout);

  void reset();
  // Plays one time step; the action of an agent that does not act is ignored.
  // Throws std::logic_error when the episode is already over (a caller's bug).
  const GridStepOutcome& step(GridAction robot, GridAction human = GridAction::wait);

  const GridLayout& layout() const { return *layout_; }
  const GridEpisode& state() const { return state_; }
  bool over() const { return state_.over(); }
  // The agent still acts: present, not done, episode not over.
  bool acts(Agent a) const { return !over() && state_.agent[index_of(a)].active; }
  int cell(Agent a) const { return state_.agent[index_of(a)].cell; }
  // The 4 x rows x cols image seen by agent `a` (section 5); all static for an absent agent.
  std::span<const float> observation(Agent a) const;

 private:
  GridBuffers buffers();

  std::shared_ptr<const GridLayout> layout_;
  GridEpisode state_;
  std::vector<float> observations_;  // [agent][kNumChannels * cells]
  std::vector<uint64_t> visited_;    // [agent][visited_words]
  GridStepOutcome last_;
};

}  // namespace rarl

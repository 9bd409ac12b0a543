#pragma once
// One game: an episode of the grid world with its own buffers. For scripted rollouts, tests and
// evaluation; learning uses VecGame, which steps N of these through the same rules.
#include <memory>
#include <span>
#include <vector>

#include "game/episode.hpp"
#include "game/layout.hpp"

namespace rarl {

class Game {
 public:
  Game(const Task& task, Mode mode);
  explicit Game(std::shared_ptr<const Layout> layout);

  void reset();
  // Plays one time step; the action of an agent that does not act is ignored.
  // Throws std::logic_error when the episode is already over (a caller's bug).
  const StepOutcome& step(Action robot, Action human = Action::wait);

  const Layout& layout() const { return *layout_; }
  const EpisodeState& state() const { return state_; }
  bool over() const { return state_.over(); }
  // The agent still acts: present, not done, episode not over.
  bool acts(Agent a) const { return !over() && state_.agent[index_of(a)].active; }
  int cell(Agent a) const { return state_.agent[index_of(a)].cell; }
  // The 4 x rows x cols image seen by agent `a` (section 5); all static for an absent agent.
  std::span<const float> observation(Agent a) const;

 private:
  EpisodeBuffers buffers();

  std::shared_ptr<const Layout> layout_;
  EpisodeState state_;
  std::vector<float> observations_;  // [agent][kNumChannels * cells]
  std::vector<uint64_t> visited_;    // [agent][visited_words]
  StepOutcome last_;
};

}  // namespace rarl

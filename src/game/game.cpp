#include "game/game.hpp"

#include <algorithm>
#include <stdexcept>

namespace rarl {

Game::Game(const Task& task, Mode mode) : Game(std::make_shared<const Layout>(task, mode)) {}

Game::Game(std::shared_ptr<const Layout> layout)
    : layout_(std::move(layout)),
      observations_(static_cast<size_t>(kNumAgents) * layout_->obs_size),
      visited_(static_cast<size_t>(kNumAgents) * layout_->visited_words, 0) {
  for (int a = 0; a < kNumAgents; ++a)
    std::copy(layout_->static_channels.begin(), layout_->static_channels.end(),
              observations_.begin() + static_cast<ptrdiff_t>(a) * layout_->obs_size);
  reset();
}

EpisodeBuffers Game::buffers() {
  EpisodeBuffers b{};
  for (int a = 0; a < kNumAgents; ++a) {
    b.observation[a] = layout_->present[a] ? observations_.data() + a * layout_->obs_size : nullptr;
    b.visited[a] = visited_.data() + a * layout_->visited_words;
  }
  return b;
}

void Game::reset() { reset_episode(*layout_, state_, buffers()); }

const StepOutcome& Game::step(Action robot, Action human) {
  if (over()) throw std::logic_error("Game::step called after the episode ended; call reset()");
  const Action actions[kNumAgents] = {robot, human};
  step_episode(*layout_, state_, buffers(), actions, last_);
  return last_;
}

std::span<const float> Game::observation(Agent a) const {
  return {observations_.data() + index_of(a) * layout_->obs_size, static_cast<size_t>(layout_->obs_size)};
}

}  // namespace rarl

#include "kinds/grid/grid_game.hpp"

#include <algorithm>
#include <stdexcept>

namespace rarl {

GridGame::GridGame(const GridTask& task, GridMode mode) : GridGame(std::make_shared<const GridLayout>(task, mode)) {}

GridGame::GridGame(std::shared_ptr<const GridLayout> layout)
    : layout_(std::move(layout)),
      observations_(static_cast<size_t>(kNumAgents) * layout_->obs_size),
      visited_(static_cast<size_t>(kNumAgents) * layout_->visited_words, 0) {
  for (int a = 0; a < kNumAgents; ++a)
    std::copy(layout_->static_channels.begin(), layout_->static_channels.end(),
              observations_.begin() + static_cast<ptrdiff_t>(a) * layout_->obs_size);
  reset();
}

GridBuffers GridGame::buffers() {
  GridBuffers b{};
  for (int a = 0; a < kNumAgents; ++a) {
    b.observation[a] = layout_->present[a] ? observations_.data() + a * layout_->obs_size : nullptr;
    b.visited[a] = visited_.data() + a * layout_->visited_words;
  }
  return b;
}

void GridGame::reset() { reset_grid(*layout_, state_, buffers()); }

const GridStepOutcome& GridGame::step(GridAction robot, GridAction human) {
  if (over()) throw std::logic_error("GridGame::step called after the episode ended; call reset()");
  const GridAction actions[kNumAgents] = {robot, human};
  step_grid(*layout_, state_, buffers(), actions, last_);
  return last_;
}

std::span<const float> GridGame::observation(Agent a) const {
  return {observations_.data() + index_of(a) * layout_->obs_size, static_cast<size_t>(layout_->obs_size)};
}

}  // namespace rarl

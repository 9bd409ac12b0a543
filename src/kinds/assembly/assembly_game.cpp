#include "kinds/assembly/assembly_game.hpp"

namespace rarl {

AssemblyGame::AssemblyGame(const AssemblyTask& task) : AssemblyGame(std::make_shared<const AssemblyLayout>(task)) {}

AssemblyGame::AssemblyGame(std::shared_ptr<const AssemblyLayout> layout)
    : layout_(std::move(layout)),
      status_(layout_->n),
      missing_(layout_->n),
      observations_(static_cast<size_t>(kNumAgents) * layout_->obs_size),
      masks_(static_cast<size_t>(kNumAgents) * layout_->num_actions) {
  reset();
}

AssemblyBuffers AssemblyGame::buffers() {
  AssemblyBuffers b{status_.data(), missing_.data(), {}, {}};
  for (int a = 0; a < kNumAgents; ++a) {
    b.observation[a] = observations_.data() + static_cast<size_t>(a) * layout_->obs_size;
    b.mask[a] = masks_.data() + static_cast<size_t>(a) * layout_->num_actions;
  }
  return b;
}

void AssemblyGame::reset() { reset_assembly(*layout_, ep_, buffers()); }

const AssemblyStepOutcome& AssemblyGame::step(AssemblyAction robot, AssemblyAction human) {
  const int32_t actions[kNumAgents] = {action_index(robot, layout_->n), action_index(human, layout_->n)};
  step_assembly(*layout_, ep_, buffers(), actions, last_);
  return last_;
}

Refusal AssemblyGame::refusal(Agent a, AssemblyAction action) const { return refusal_of(*layout_, ep_, view(), a, action); }

std::string AssemblyGame::explain(Agent a, AssemblyAction action) const {
  return rarl::explain(refusal(a, action), *layout_, ep_, view(), a, action);
}

std::span<const float> AssemblyGame::observation(Agent a) const {
  return {observations_.data() + static_cast<size_t>(index_of(a)) * layout_->obs_size, static_cast<size_t>(layout_->obs_size)};
}

std::span<const uint8_t> AssemblyGame::mask(Agent a) const {
  return {masks_.data() + static_cast<size_t>(index_of(a)) * layout_->num_actions, static_cast<size_t>(layout_->num_actions)};
}

}  // namespace rarl

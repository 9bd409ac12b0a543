#pragma once
// One assembly episode with its own buffers: for scripted rollouts, tests, evaluation and the
// service. Learning uses AssemblyVecGame, which steps N of these through the same rules.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "kinds/assembly/assembly_rules.hpp"

namespace rarl {

class AssemblyGame {
 public:
  explicit AssemblyGame(const AssemblyTask& task);
  explicit AssemblyGame(std::shared_ptr<const AssemblyLayout> layout);

  void reset();
  // Plays one step; the action of an agent that does not decide is ignored. Throws
  // std::logic_error when the episode is over or a deciding agent's action is refused.
  const AssemblyStepOutcome& step(AssemblyAction robot, AssemblyAction human = {});

  const AssemblyLayout& layout() const { return *layout_; }
  const AssemblyTask& task() const { return layout_->task; }
  const AssemblyEpisode& state() const { return ep_; }
  bool over() const { return ep_.over(); }
  bool decides(Agent a) const { return ep_.decides(a); }
  OpStatus status(OpIndex x) const { return static_cast<OpStatus>(status_[x]); }
  int missing(OpIndex x) const { return missing_[x]; }

  Refusal refusal(Agent a, AssemblyAction action) const;
  std::string explain(Agent a, AssemblyAction action) const;  // "" when allowed

  std::span<const float> observation(Agent a) const;
  std::span<const uint8_t> mask(Agent a) const;
  AssemblyView view() const { return {status_.data(), missing_.data()}; }

 private:
  AssemblyBuffers buffers();

  std::shared_ptr<const AssemblyLayout> layout_;
  AssemblyEpisode ep_;
  std::vector<uint8_t> status_;
  std::vector<int16_t> missing_;
  std::vector<float> observations_;  // [agent][obs_size]
  std::vector<uint8_t> masks_;       // [agent][num_actions]
  AssemblyStepOutcome last_;
};

}  // namespace rarl

#pragma once
// The one interface through which learning sees a batch of games of any kind (EnvPool
// style): N games step together, every output lives in a flat structure-of-arrays buffer owned
// by the batch, a game that ends resets itself in the same step, and `terminated` and
// `truncated` are reported apart. Agents are indexed by slot (robot first). Actions are indices
// into a per-task action space; an action mask says which are legal for each slot, and only the
// slots marked in `deciding()` act in the next step (the others' actions are ignored).
// step() never allocates.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/agents.hpp"

namespace rarl {

class BatchedGame {
 public:
  virtual ~BatchedGame() = default;

  virtual int num_games() const = 0;
  virtual std::span<const Agent> agents() const = 0;
  int num_agents() const { return static_cast<int>(agents().size()); }
  virtual int observation_size() const = 0;
  virtual int num_actions() const = 0;

  virtual void reset() = 0;
  // actions: [game][slot], each an index below num_actions(); legal where the slot decides.
  virtual void step(std::span<const int32_t> actions) = 0;

  // After reset() or step(); a game that ended in the step already shows its next episode here.
  virtual std::span<const float> observations() const = 0;   // [game][slot][observation_size]
  virtual std::span<const uint8_t> action_masks() const = 0; // [game][slot][num_actions]: 1 = legal
  virtual std::span<const uint8_t> deciding() const = 0;     // [game][slot]: acts in the next step

  // Outputs of the last step:
  virtual std::span<const float> rewards() const = 0;         // [game][slot], raw
  virtual std::span<const float> shaped_rewards() const = 0;  // [game][slot], to learn from
  virtual std::span<const uint8_t> acted() const = 0;         // [game][slot]
  virtual std::span<const uint8_t> agent_done() const = 0;    // [game][slot]: its own part ended
  virtual std::span<const uint8_t> terminated() const = 0;    // [game]
  virtual std::span<const uint8_t> truncated() const = 0;     // [game]

  // Valid for the games that ended in the last step (terminated or truncated):
  virtual std::span<const float> final_observations() const = 0;      // [game][slot][obs]
  virtual std::span<const float> episode_returns() const = 0;         // [game][slot]
  virtual std::span<const float> episode_shaped_returns() const = 0;  // [game][slot]
  virtual std::span<const int32_t> episode_lengths() const = 0;       // [game], steps of the game (a scripted human's included)

  // Every live episode as bytes, so that training resumes exactly where a checkpoint left it.
  virtual std::string snapshot() const = 0;
  virtual void restore(std::string_view bytes) = 0;  // throws std::runtime_error on a mismatch
};

}  // namespace rarl

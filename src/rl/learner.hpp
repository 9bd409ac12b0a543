#pragma once
// A PPO actor-critic learner for one agent (paper section 3.3). The public interface is free of
// torch types so that only learner.cpp compiles the (slow) libtorch headers.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "game/action.hpp"
#include "rl/rollout_buffer.hpp"
#include "rl/train_config.hpp"

namespace rarl {

struct ObservationShape {
  int channels, rows, cols;
  // The observation entries that can differ between states (empty: all of them). With input
  // normalisation the others always reach the network as 0, so the MLP's first layer reads the
  // varying ones alone: the same function, with a fraction of the arithmetic.
  std::vector<int32_t> varying = {};
  int size() const { return channels * rows * cols; }
};

struct UpdateStats {
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double explained_variance = 0;
  bool finite = true;  // false when a loss was NaN or infinite: the update was not applied
};

// Action masks: wherever a mask is given ([n][num_actions], 1 = legal), the policy is the
// softmax over the legal actions only: an illegal action is never sampled nor chosen greedily,
// and log-probabilities and entropy are those of the masked distribution. An empty mask
// means every action is legal.
class Learner {
 public:
  Learner(const TrainConfig& config, ObservationShape shape, int num_actions = kNumActions);
  ~Learner();
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  // For n observations ([n][obs] floats): an action each (sampled, or the most probable when
  // greedy), its log-probability and the critic's value.
  void act(std::span<const float> observations, std::span<const uint8_t> masks, int n, bool greedy,
           std::span<int32_t> actions, std::span<float> log_probs, std::span<float> values);
  void value(std::span<const float> observations, int n, std::span<float> values);
  // Adds n observations to the running statistics that normalise the network's input.
  void observe(std::span<const float> observations, int n);
  // The most probable legal action for one observation: act(..., greedy) without the critic.
  int32_t greedy_action(std::span<const float> observation, std::span<const uint8_t> mask);
  // For one observation, from one forward pass: the greedy action (as greedy_action), the
  // probabilities of every action (masked) and the critic's value.
  struct Decision {
    int32_t action = 0;
    std::vector<float> probabilities;
    float value = 0;
  };
  Decision decide(std::span<const float> observation, std::span<const uint8_t> mask);
  // The policy's action probabilities for one observation (masked when a mask is given).
  std::vector<float> probabilities(std::span<const float> observation, std::span<const uint8_t> mask = {});
  int num_actions() const;
  int observation_size() const;  // floats per observation

  // K epochs of shuffled minibatches over the buffer (advantages already computed): the value
  // loss over its valid steps, the policy loss over the steps at which the agent decided.
  UpdateStats update(const RolloutBuffer& buffer, double learning_rate);

  // Parameters, optimiser state and the sampling generator, as bytes; load() throws
  // std::runtime_error on data that does not fit this learner.
  std::string save() const;
  void load(std::string_view bytes);
  std::string save_policy() const;  // parameters only
  void load_policy(std::string_view bytes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rarl

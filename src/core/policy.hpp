#pragma once
// A trained agent as games, evaluations and the service use it: observations (and action
// masks) in, actions out. rl's Learner is one; nothing outside src/rl knows how it computes.
//
// Action masks: wherever a mask is given ([n][num_actions], 1 = legal), the policy is the
// softmax over the legal actions only: an illegal action is never sampled nor chosen greedily.
// An empty mask means every action is legal.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/observation_shape.hpp"

namespace rarl {

class Policy {
 public:
  virtual ~Policy() = default;

  // For n observations ([n][obs] floats): an action each (sampled, or the most probable when
  // greedy), its log-probability and the critic's value; `log_probs` and `values` may be empty.
  virtual void act(std::span<const float> observations, std::span<const uint8_t> masks, int n, bool greedy,
                   std::span<int32_t> actions, std::span<float> log_probs, std::span<float> values) = 0;
  // The most probable legal action for one observation: act(..., greedy) without the critic.
  virtual int32_t greedy_action(std::span<const float> observation, std::span<const uint8_t> mask) = 0;
  // For one observation, from one forward pass: the greedy action, the probabilities of every
  // action (masked) and the critic's value.
  struct Decision {
    int32_t action = 0;
    std::vector<float> probabilities;
    float value = 0;
  };
  virtual Decision decide(std::span<const float> observation, std::span<const uint8_t> mask) = 0;

  virtual int num_actions() const = 0;
  virtual int observation_size() const = 0;  // floats per observation

  // The parameters as bytes (a run's policy file section); load_policy throws
  // std::runtime_error on bytes of another network.
  virtual std::string save_policy() const = 0;
  virtual void load_policy(std::string_view bytes) = 0;

  // Another policy of the same network and parameters, deciding alike: one policy's calls must
  // not overlap, so work spread over threads takes a copy for each.
  virtual std::unique_ptr<Policy> copy() const = 0;
};

// A new policy of a run's network for `shape` and `num_actions`, its parameters to be loaded: how
// a kind makes a frozen copy of the agent being trained (the assembly's worst-case human answers one).
using PolicyFactory = std::function<std::unique_ptr<Policy>(const ObservationShape& shape, int num_actions)>;

}  // namespace rarl

#pragma once
// A learned robot as the exact programme asks it (SolveRequest::policy, ::policies): greedily,
// from the observation and mask alone, one state at a time or many in one forward pass. Used by
// the worst-case human of training, by certificates and by the service.
#include "core/policy.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"

namespace rarl {

inline ObservedPolicy learned_policy(Policy& learner) {
  return [&learner](std::span<const float> observation, std::span<const uint8_t> mask) {
    return learner.greedy_action(observation, mask);
  };
}

// A row of a batch may round apart from the one-state answer at a near tie, so certificates,
// which must be of the robot as it is played, ask one state at a time.
inline ObservedPolicies learned_policies(Policy& learner) {
  return [&learner](std::span<const float> observations, std::span<const uint8_t> masks, int n, std::span<int32_t> actions) {
    learner.act(observations, masks, n, true, actions, {}, {});
  };
}

}  // namespace rarl

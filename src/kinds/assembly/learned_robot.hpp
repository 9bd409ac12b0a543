#pragma once
// A learned robot as the exact programme asks it (SolveRequest::policy, ::policies): greedily,
// from the observation and mask alone, one state at a time or many in one forward pass. Used by
// the worst-case human of training, by certificates and by the service.
#include <cmath>
#include <vector>

#include "core/policy.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"

namespace rarl {

inline ObservedPolicy learned_policy(Policy& learner) {
  return [&learner](std::span<const float> observation, std::span<const uint8_t> mask) {
    return learner.greedy_action(observation, mask);
  };
}

// A row of a batch may round apart from the one-state answer at a near tie: fine for the
// worst-case human of training, not for a certificate (learned_policies_as_played).
inline ObservedPolicies learned_policies(Policy& learner) {
  return [&learner](std::span<const float> observations, std::span<const uint8_t> masks, int n, std::span<int32_t> actions) {
    learner.act(observations, masks, n, true, actions, {}, {});
  };
}

// Batched, and still the robot as it is played (one state at a time, greedy_action): a row whose
// greedy action is more probable than one half by kClearMargin is the one-state answer too, since
// no other action can be as probable and rounding between batch sizes moves probabilities by far
// less (a millionth, logits of float sums in another order); every other row is asked again alone.
inline constexpr float kClearMargin = 0.01f;
inline ObservedPolicies learned_policies_as_played(Policy& learner) {
  return [&learner, log_probs = std::vector<float>()](std::span<const float> observations, std::span<const uint8_t> masks, int n,
                                                      std::span<int32_t> actions) mutable {
    log_probs.resize(static_cast<size_t>(n));
    learner.act(observations, masks, n, true, actions, log_probs, {});
    const size_t obs = observations.size() / static_cast<size_t>(n), acts = masks.size() / static_cast<size_t>(n);
    for (int i = 0; i < n; ++i)
      if (std::exp(log_probs[static_cast<size_t>(i)]) < 0.5f + kClearMargin)
        actions[static_cast<size_t>(i)] = learner.greedy_action(observations.subspan(i * obs, obs), masks.subspan(i * acts, acts));
  };
}

}  // namespace rarl

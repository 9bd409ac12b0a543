#pragma once
// A learned robot as the exact programme asks it (SolveRequest::policy, ::policies): greedily,
// from the observation and mask alone, one state at a time or many in one forward pass. Used by
// the worst-case human of training, by certificates and by the service.
#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>
#include <vector>

#include "core/policy.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"

namespace rarl {

inline ObservedPolicy learned_policy(Policy& learner) {
  return [&learner](std::span<const float> observation, std::span<const uint8_t> mask) {
    return learner.greedy_action(observation, mask);
  };
}

// The greedy actions of n rows (and their log-probabilities, unless empty), in forward passes of
// at most kRowsPerPass rows: the graph network's [rows, operations, hidden] temporaries then stay
// in the core's cache (2026-12-25, a certificate's batches of 512 rows in passes of 64: 61.5 s
// against 71.7 s on a 30-operation product, 18.4 s against 24.0 s on a 50-operation one).
inline constexpr int kRowsPerPass = 64;
inline void act_greedily(Policy& learner, std::span<const float> observations, std::span<const uint8_t> masks, int n,
                         std::span<int32_t> actions, std::span<float> log_probs) {
  const size_t obs = observations.size() / static_cast<size_t>(n), acts = masks.size() / static_cast<size_t>(n);
  for (int from = 0; from < n; from += kRowsPerPass) {
    const size_t f = static_cast<size_t>(from), rows = static_cast<size_t>(std::min(kRowsPerPass, n - from));
    learner.act(observations.subspan(f * obs, rows * obs), masks.subspan(f * acts, rows * acts), static_cast<int>(rows), true,
                actions.subspan(f, rows), log_probs.empty() ? log_probs : log_probs.subspan(f, rows), {});
  }
}

// A row of a batch may round apart from the one-state answer at a near tie: fine for the
// worst-case human of training, not for a certificate (learned_policies_as_played).
inline ObservedPolicies learned_policies(Policy& learner) {
  return [&learner](std::span<const float> observations, std::span<const uint8_t> masks, int n, std::span<int32_t> actions) {
    if (n > 0) act_greedily(learner, observations, masks, n, actions, {});
  };
}

// Batched, and still the robot as it is played (one state at a time, greedy_action): a row whose
// greedy action is more probable than one half by kClearMargin is the one-state answer too, since
// no other action can be as probable and rounding between batch sizes moves probabilities by far
// less (a millionth, logits of float sums in another order); every other row is asked again alone.
inline constexpr float kClearMargin = 0.01f;
inline void ask_as_played(Policy& learner, std::span<const float> observations, std::span<const uint8_t> masks, int n,
                          std::span<int32_t> actions, std::vector<float>& log_probs) {
  log_probs.resize(static_cast<size_t>(n));
  act_greedily(learner, observations, masks, n, actions, log_probs);
  const size_t obs = observations.size() / static_cast<size_t>(n), acts = masks.size() / static_cast<size_t>(n);
  for (int i = 0; i < n; ++i)
    if (std::exp(log_probs[static_cast<size_t>(i)]) < 0.5f + kClearMargin)
      actions[static_cast<size_t>(i)] = learner.greedy_action(observations.subspan(i * obs, obs), masks.subspan(i * acts, acts));
}

// The same over threads, one per policy of `copies` (Policy::copy of one robot; the caller keeps
// them): a batch's rows in contiguous shares, each asked on its own thread. Every row's answer
// is its one-state answer, so the split changes no answer. Below kRowsPerThread rows a share is
// not worth a thread; a certificate spends all but 1% of its time in these forward passes.
inline constexpr int kRowsPerThread = 32;
inline ObservedPolicies learned_policies_as_played(std::vector<Policy*> copies) {
  return [copies = std::move(copies), log_probs = std::vector<std::vector<float>>()](
             std::span<const float> observations, std::span<const uint8_t> masks, int n, std::span<int32_t> actions) mutable {
    if (n <= 0) return;
    const int threads = std::clamp(n / kRowsPerThread, 1, static_cast<int>(copies.size()));
    log_probs.resize(static_cast<size_t>(threads));
    const size_t obs = observations.size() / static_cast<size_t>(n), acts = masks.size() / static_cast<size_t>(n);
    auto share = [&](int t) {
      const int from = n * t / threads, rows = n * (t + 1) / threads - from;
      ask_as_played(*copies[static_cast<size_t>(t)], observations.subspan(from * obs, rows * obs), masks.subspan(from * acts, rows * acts),
                    rows, actions.subspan(static_cast<size_t>(from), static_cast<size_t>(rows)), log_probs[static_cast<size_t>(t)]);
    };
    std::vector<std::exception_ptr> failed(static_cast<size_t>(threads));
    auto guarded = [&](int t) {
      try {
        share(t);
      } catch (...) {
        failed[static_cast<size_t>(t)] = std::current_exception();
      }
    };
    std::vector<std::thread> others;
    for (int t = 1; t < threads; ++t) others.emplace_back(guarded, t);
    guarded(0);
    for (auto& t : others) t.join();
    for (const auto& e : failed)
      if (e) std::rethrow_exception(e);
  };
}
inline ObservedPolicies learned_policies_as_played(Policy& learner) { return learned_policies_as_played(std::vector<Policy*>{&learner}); }

}  // namespace rarl

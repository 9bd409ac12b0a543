#pragma once
// The PPO loss of the paper (Schulman et al. 2017): L = L_clip - c1 L_vf + c2 S, minimised as
// policy_loss + vf_coef * value_loss - ent_coef * entropy. Separate from the learner so tests
// can check each term against hand-computed values. Where `decided` (1/0 per sample) is given,
// the policy terms average over the samples at which the agent chose its action only; the value
// loss averages over all.
#include <torch/torch.h>

#include "core/train_config.hpp"

namespace rarl {

struct PpoLoss {
  torch::Tensor policy;      // clipped surrogate, as a loss (negated objective), mean
  torch::Tensor value;       // 0.5 * squared error, optionally clipped, mean
  torch::Tensor entropy;     // mean entropy
  torch::Tensor total;
  torch::Tensor approx_kl;   // mean((ratio - 1) - log ratio), no gradient
  torch::Tensor clip_fraction;
};

// The policy over the legal actions only: log-probabilities of the masked softmax (an illegal
// action gets probability exactly 0) and its entropy. `legal` is bool [n][actions]; undefined
// means every action is legal, and then the logits pass unchanged, bit for bit.
torch::Tensor masked_log_softmax(const torch::Tensor& logits, const torch::Tensor& legal);
torch::Tensor entropy_of(const torch::Tensor& log_probs);  // [n]: -sum p log p, illegal actions adding 0

PpoLoss ppo_loss(const torch::Tensor& new_log_probs, const torch::Tensor& old_log_probs,
                 const torch::Tensor& advantages, const torch::Tensor& new_values,
                 const torch::Tensor& old_values, const torch::Tensor& returns,
                 const torch::Tensor& entropy, const TrainConfig& config, const torch::Tensor& decided = {});

}  // namespace rarl

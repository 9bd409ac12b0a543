// The learner's maths (rl/torch_learner.cpp), against hand-computed values: the masked
// log-probabilities and entropy, the clipped surrogate, value and entropy terms of the PPO loss,
// and a non-finite loss that changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rl/ppo_loss.hpp"

namespace rarl {
namespace {

torch::Tensor t(std::vector<float> v) { return torch::tensor(v); }

TEST(MaskedPolicy, LogProbabilitiesAndEntropyOverTheLegalActionsOnly) {
  const torch::Tensor logits = torch::tensor({{1.0f, 2.0f, 3.0f, 4.0f}, {0.0f, 0.0f, 0.0f, 0.0f}});
  const torch::Tensor legal = torch::tensor({{true, false, true, false}, {false, true, true, true}});
  const torch::Tensor logp = masked_log_softmax(logits, legal);
  // Row 0: a softmax over logits 1 and 3 alone.
  const double z = std::exp(1.0) + std::exp(3.0);
  const double p0 = std::exp(1.0) / z, p2 = std::exp(3.0) / z;
  EXPECT_NEAR(logp[0][0].item<double>(), std::log(p0), 1e-6);
  EXPECT_NEAR(logp[0][2].item<double>(), std::log(p2), 1e-6);
  EXPECT_EQ(logp[0][1].exp().item<double>(), 0.0);
  EXPECT_EQ(logp[0][3].exp().item<double>(), 0.0);
  // Row 1: uniform over three.
  EXPECT_NEAR(logp[1][1].item<double>(), std::log(1.0 / 3), 1e-6);
  const torch::Tensor h = entropy_of(logp);
  EXPECT_NEAR(h[0].item<double>(), -(p0 * std::log(p0) + p2 * std::log(p2)), 1e-6);
  EXPECT_NEAR(h[1].item<double>(), std::log(3.0), 1e-6);
  EXPECT_TRUE(torch::isfinite(h).all().item<bool>());
  // Without a mask, and with every action legal, the logits pass unchanged.
  const torch::Tensor all = torch::ones({2, 4}, torch::kBool);
  EXPECT_TRUE(torch::equal(masked_log_softmax(logits, all), torch::log_softmax(logits, -1)));
  EXPECT_TRUE(torch::equal(masked_log_softmax(logits, {}), torch::log_softmax(logits, -1)));
}

TEST(PpoLoss, ClippedSurrogateValueAndEntropy) {
  TrainConfig c;
  c.clip_coef = 0.2;
  c.vf_coef = 0.5;
  c.ent_coef = 0.01;
  c.clip_vloss = false;
  // Ratios 1.5 (A = +1: clipped to 1.2), 0.5 (A = +2: unclipped 0.5), 1.5 (A = -1: unclipped 1.5).
  const auto old_logp = t({0, 0, 0});
  const auto new_logp = t({std::log(1.5f), std::log(0.5f), std::log(1.5f)});
  const auto adv = t({1, 2, -1});
  const auto values = t({1, 2, 3}), old_values = t({1, 2, 3}), returns = t({2, 2, 1});
  const auto entropy = t({1.0, 0.5, 1.5});
  const PpoLoss l = ppo_loss(new_logp, old_logp, adv, values, old_values, returns, entropy, c);
  // policy loss: mean(max(-A r, -A clip(r))) = mean(-1.2, -1.0, 1.5) = -0.7/3
  EXPECT_NEAR(l.policy.item<double>(), (-1.2 - 1.0 + 1.5) / 3, 1e-6);
  // value loss: 0.5 * mean((v - R)^2) = 0.5 * (1 + 0 + 4) / 3
  EXPECT_NEAR(l.value.item<double>(), 0.5 * 5 / 3, 1e-6);
  EXPECT_NEAR(l.entropy.item<double>(), 1.0, 1e-6);
  EXPECT_NEAR(l.total.item<double>(), (-0.7 / 3) - 0.01 * 1.0 + 0.5 * (2.5 / 3), 1e-6);
  // Ratios 1.5, 0.5, 1.5 all lie outside [0.8, 1.2].
  EXPECT_NEAR(l.clip_fraction.item<double>(), 1.0, 1e-6);
  const double kl = ((0.5 - std::log(1.5)) + (-0.5 - std::log(0.5)) + (0.5 - std::log(1.5))) / 3;
  EXPECT_NEAR(l.approx_kl.item<double>(), kl, 1e-6);
}

TEST(PpoLoss, ClippedValueLossTakesTheLargerError) {
  TrainConfig c;
  c.clip_coef = 0.2;
  c.clip_vloss = true;
  // New value 2 moved 1 from the old 1: clipped to 1.2. Return 3: errors (2-3)^2 = 1 and
  // (1.2-3)^2 = 3.24; the loss keeps the larger one.
  const PpoLoss l = ppo_loss(t({0}), t({0}), t({1}), t({2}), t({1}), t({3}), t({0}), c);
  EXPECT_NEAR(l.value.item<double>(), 0.5 * 3.24, 1e-5);
}

}  // namespace
}  // namespace rarl

#include <algorithm>

#include "kinds/grid/grid_layout.hpp"
#include "rl/learner.hpp"

namespace rarl {
namespace {

// A NaN in the experience makes the loss NaN: the update reports it and changes nothing.
TEST(LearnerUpdate, NonFiniteLossIsReportedAndNotApplied) {
  TrainConfig c;
  c.num_games = 2;
  c.rollout_steps = 4;
  c.minibatches = 1;
  const auto made = make_learner(c, {kNumChannels, 2, 3}, kGridActions);
  Learner& learner = *made;
  RolloutBuffer b(4, 2, kNumChannels * 6, kGridActions);
  std::fill(b.observations.begin(), b.observations.end(), 0.5f);
  std::vector<int32_t> actions(2);
  learner.act(std::span(b.observations).first(2 * b.obs_size), {}, 2, false, actions,
              std::span(b.log_probs).first(2), std::span(b.values).first(2));
  std::fill(b.advantages.begin(), b.advantages.end(), std::numeric_limits<float>::quiet_NaN());
  const std::string before = learner.save_policy();
  const UpdateStats stats = learner.update(b, 1e-3);
  EXPECT_FALSE(stats.finite);
  EXPECT_EQ(learner.save_policy(), before);
}

}  // namespace
}  // namespace rarl

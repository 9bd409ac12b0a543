// GAE(lambda) and returns against hand-computed values, with terminated and truncated steps.
#include <gtest/gtest.h>

#include "rl/rollout_buffer.hpp"

namespace rarl {
namespace {

TEST(Gae, OneGameAcrossATerminationAndATruncation) {
  // Steps: 0, 1 (terminated), 2 (truncated, V(final) = 4), 3; then V(next) = 10.
  RolloutBuffer b(4, 1, 1, 1);
  b.rewards = {1, 2, 3, 4};
  b.values = {0.5, 1.0, 1.5, 2.0};
  b.terminated = {0, 1, 0, 0};
  b.truncated = {0, 0, 1, 0};
  b.final_values = {0, 0, 4, 0};
  b.last_values = {10};
  const double g = 0.9, l = 0.8;
  compute_gae(b, g, l);
  const double d3 = 4 + g * 10 - 2.0;   // bootstraps from the value after the rollout
  const double d2 = 3 + g * 4 - 1.5;    // truncated: bootstraps from V(final observation)
  const double d1 = 2 + 0 - 1.0;        // terminated: no bootstrap
  const double d0 = 1 + g * 1.0 - 0.5;
  const double a3 = d3, a2 = d2, a1 = d1, a0 = d0 + g * l * a1;  // no chain across episode ends
  EXPECT_NEAR(b.advantages[3], a3, 1e-5);
  EXPECT_NEAR(b.advantages[2], a2, 1e-5);
  EXPECT_NEAR(b.advantages[1], a1, 1e-5);
  EXPECT_NEAR(b.advantages[0], a0, 1e-5);
  for (int t = 0; t < 4; ++t) EXPECT_NEAR(b.returns[t], b.advantages[t] + b.values[t], 1e-5);
}

TEST(Gae, GamesAreIndependentAndLambdaOneIsMonteCarlo) {
  RolloutBuffer b(3, 2, 1, 1);  // [step][game]
  b.rewards = {1, 5, 1, 5, 1, 5};
  b.values = {0, 0, 0, 0, 0, 0};
  b.terminated = {0, 0, 0, 0, 1, 0};
  b.truncated = {0, 0, 0, 0, 0, 0};
  b.last_values = {100, 2};
  compute_gae(b, 0.5, 1.0);
  // Game 0 terminates at step 2: return = 1 + 0.5 + 0.25.
  EXPECT_NEAR(b.returns[b.at(0, 0)], 1.75, 1e-6);
  EXPECT_NEAR(b.returns[b.at(2, 0)], 1.0, 1e-6);
  // Game 1 never ends: 5 + 2.5 + 1.25 + 0.125 * 2.
  EXPECT_NEAR(b.returns[b.at(0, 1)], 8.75 + 0.25, 1e-6);
}

}  // namespace
}  // namespace rarl

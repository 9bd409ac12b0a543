#include "rl/rollout_buffer.hpp"

namespace rarl {

RolloutBuffer::RolloutBuffer(int steps_, int games_, int obs_size_, int num_actions_)
    : steps(steps_), games(games_), obs_size(obs_size_), num_actions(num_actions_) {
  const size_t n = static_cast<size_t>(steps) * games;
  observations.resize(n * obs_size);
  masks.assign(n * num_actions, 1);
  actions.resize(n);
  log_probs.resize(n);
  values.resize(n);
  rewards.resize(n);
  terminated.resize(n);
  truncated.resize(n);
  valid.assign(n, 1);
  decided.assign(n, 1);
  expert.assign(n, -1);
  final_values.resize(n);
  last_values.resize(games);
  advantages.resize(n);
  returns.resize(n);
}

void compute_gae(RolloutBuffer& b, double gamma, double lambda) {
  for (int g = 0; g < b.games; ++g) {
    double next_advantage = 0;
    for (int t = b.steps - 1; t >= 0; --t) {
      const size_t i = b.at(t, g);
      if (!b.valid[i]) {
        b.advantages[i] = b.returns[i] = 0;
        next_advantage = 0;
        continue;
      }
      const bool ended = b.terminated[i] || b.truncated[i];
      double next_value;
      if (b.terminated[i]) next_value = 0;
      else if (b.truncated[i]) next_value = b.final_values[i];
      else next_value = t + 1 < b.steps ? b.values[b.at(t + 1, g)] : b.last_values[g];
      const double delta = b.rewards[i] + gamma * next_value - b.values[i];
      next_advantage = delta + gamma * lambda * (ended ? 0.0 : next_advantage);
      b.advantages[i] = static_cast<float>(next_advantage);
      b.returns[i] = static_cast<float>(next_advantage + b.values[i]);
    }
  }
}

}  // namespace rarl

#include "kinds/assembly/assembly_vec_game.hpp"

#include <algorithm>

#include "core/snapshot_bytes.hpp"

namespace rarl {

AssemblyVecGame::AssemblyVecGame(const AssemblyTask& task, int num_games)
    : AssemblyVecGame(std::make_shared<const AssemblyLayout>(task), num_games) {}

// With a scripted human the batch shows the robot alone: one slot.
static std::span<const Agent> slots_for(bool scripted_human) { return std::span(kAgents).first(scripted_human ? 1 : kNumAgents); }

AssemblyVecGame::AssemblyVecGame(std::shared_ptr<const AssemblyLayout> layout, int num_games,
                                 std::shared_ptr<const ScriptedHuman> human, uint64_t seed)
    : VecGameOf(num_games, slots_for(human != nullptr), layout->obs_size, layout->num_actions, /*shaping=*/false),
      layout_(std::move(layout)),
      human_(std::move(human)),
      rng_(seed) {
  const size_t games = static_cast<size_t>(num_games), n = layout_->n;
  episodes_.resize(games);
  status_.resize(games * n);
  missing_.resize(games * n);
  if (human_) human_masks_.resize(games * layout_->num_actions);
  deciding_.assign(deciding_.size(), 0);
  episode_times_.assign(games, 0);
  reset();
}

AssemblyBuffers AssemblyVecGame::buffers(int game) {
  const size_t g = static_cast<size_t>(game), n = layout_->n;
  AssemblyBuffers b{status_.data() + g * n, missing_.data() + g * n, {}, {}};
  float* obs = observation_row(game, 0);
  uint8_t* mask = mask_row(game, 0);
  for (int a = 0; a < slots(); ++a) {
    b.observation[a] = obs + static_cast<size_t>(a) * layout_->obs_size;
    b.mask[a] = mask + static_cast<size_t>(a) * layout_->num_actions;
  }
  if (human_) b.mask[index_of(Agent::human)] = human_masks_.data() + g * layout_->num_actions;  // no observation: the script reads the state
  return b;
}

void AssemblyVecGame::publish_deciding(int game) {
  for (int a = 0; a < num_agents(); ++a) deciding_[row(game) + a] = episodes_[game].decides(kAgents[a]);
}

AssemblyAction AssemblyVecGame::scripted_choice(int game, AssemblyAction robot_now) {
  const size_t n = layout_->n, acts = layout_->num_actions;
  const AssemblyDecision d{*layout_, episodes_[game], {status_.data() + game * n, missing_.data() + game * n},
                           std::span(human_masks_).subspan(game * acts, acts), robot_now};
  return human_->act(d, rng_);
}

void AssemblyVecGame::settle(int game, const AssemblyBuffers& b, double reward[kNumAgents]) {
  AssemblyEpisode& ep = episodes_[game];
  while (!ep.over() && !ep.decides(Agent::robot)) {
    const int32_t actions[kNumAgents] = {0, action_index(scripted_choice(game, {}), layout_->n)};
    step_assembly(*layout_, ep, b, actions, outcome_);
    for (int a = 0; a < kNumAgents; ++a) reward[a] += outcome_.reward[a];
  }
}

void AssemblyVecGame::start_episode(int game) {
  const AssemblyBuffers b = buffers(game);
  reset_assembly(*layout_, episodes_[game], b);
  double ignored[kNumAgents] = {0, 0};  // the human moves first at time 0: no time passes
  if (human_) settle(game, b, ignored);
  publish_deciding(game);
}

// Inlined into the loop (VecGameOf<AssemblyVecGame>, instantiated below): it runs once per game and step.
[[gnu::always_inline]] inline AssemblyVecGame::StepEnd AssemblyVecGame::play_step(int game, const int32_t* actions) {
  const AssemblyBuffers b = buffers(game);
  AssemblyEpisode& ep = episodes_[game];
  double reward[kNumAgents];
  bool acted[kNumAgents];
  if (human_) {
    int32_t both[kNumAgents] = {actions[0], 0};
    if (ep.decides(Agent::human)) both[1] = action_index(scripted_choice(game, action_at(actions[0], layout_->n)), layout_->n);
    step_assembly(*layout_, ep, b, both, outcome_);
    for (int a = 0; a < kNumAgents; ++a) reward[a] = outcome_.reward[a], acted[a] = outcome_.acted[a];
    settle(game, b, reward);
  } else {
    step_assembly(*layout_, ep, b, actions, outcome_);
    for (int a = 0; a < kNumAgents; ++a) reward[a] = outcome_.reward[a], acted[a] = outcome_.acted[a];
  }
  for (int a = 0; a < num_agents(); ++a) {
    const size_t k = row(game) + a;
    rewards_[k] = static_cast<float>(reward[a]);
    acted_[k] = acted[a];
    agent_done_[k] = ep.terminated;
  }
  if (!ep.over()) publish_deciding(game);
  return {ep.terminated, ep.truncated};
}

void AssemblyVecGame::end_episode(int game) {
  const AssemblyEpisode& ep = episodes_[game];
  for (int a = 0; a < num_agents(); ++a)
    episode_returns_[row(game) + a] = static_cast<float>(ep.returns[a]);
  episode_lengths_[game] = ep.steps;
  episode_times_[game] = ep.t;
}

// Episodes are plain structs, so the snapshot is their bytes, then the per-game buffers and the
// scripted human's random state.
std::string AssemblyVecGame::snapshot() const {
  return save_parts({bytes_of(episodes_), bytes_of(status_), bytes_of(missing_), bytes_of(observations_), bytes_of(masks_),
                     bytes_of(human_masks_), value_bytes(rng_)});
}

void AssemblyVecGame::restore(std::string_view bytes) {
  load_parts(bytes, {bytes_of(episodes_), bytes_of(status_), bytes_of(missing_), bytes_of(observations_), bytes_of(masks_),
                     bytes_of(human_masks_), value_bytes(rng_)});
  for (int i = 0; i < num_games(); ++i) publish_deciding(i);
}

template class VecGameOf<AssemblyVecGame>;  // here, where the step it calls is defined

}  // namespace rarl

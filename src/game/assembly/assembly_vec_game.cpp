#include "game/assembly/assembly_vec_game.hpp"

#include <algorithm>
#include <stdexcept>

#include "game/snapshot_bytes.hpp"

namespace rarl {

AssemblyVecGame::AssemblyVecGame(const AssemblyTask& task, int num_games)
    : AssemblyVecGame(std::make_shared<const AssemblyLayout>(task), num_games) {}

AssemblyVecGame::AssemblyVecGame(std::shared_ptr<const AssemblyLayout> layout, int num_games,
                                 std::shared_ptr<const ScriptedHuman> human, uint64_t seed)
    : layout_(std::move(layout)), num_games_(num_games), human_(std::move(human)), slots_(human_ ? 1 : kNumAgents), rng_(seed) {
  if (num_games < 1) throw std::invalid_argument("AssemblyVecGame needs at least one game");
  const size_t games = static_cast<size_t>(num_games), slots = games * slots_, n = layout_->n;
  episodes_.resize(games);
  status_.resize(games * n);
  missing_.resize(games * n);
  observations_.resize(slots * layout_->obs_size);
  final_observations_.resize(slots * layout_->obs_size);
  masks_.resize(slots * layout_->num_actions);
  if (human_) human_masks_.resize(games * layout_->num_actions);
  deciding_.assign(slots, 0);
  acted_.assign(slots, 0);
  agent_done_.assign(slots, 0);
  rewards_.assign(slots, 0);
  episode_returns_.assign(slots, 0);
  terminated_.assign(games, 0);
  truncated_.assign(games, 0);
  episode_lengths_.assign(games, 0);
  episode_times_.assign(games, 0);
  reset();
}

AssemblyBuffers AssemblyVecGame::buffers(int game) {
  const size_t g = static_cast<size_t>(game), n = layout_->n, obs = layout_->obs_size, acts = layout_->num_actions;
  AssemblyBuffers b{status_.data() + g * n, missing_.data() + g * n, {}, {}};
  for (int a = 0; a < slots_; ++a) {
    b.observation[a] = observations_.data() + (g * slots_ + a) * obs;
    b.mask[a] = masks_.data() + (g * slots_ + a) * acts;
  }
  if (human_) b.mask[index_of(Agent::human)] = human_masks_.data() + g * acts;  // no observation: the script reads the state
  return b;
}

void AssemblyVecGame::publish_deciding(int game) {
  for (int a = 0; a < slots_; ++a) deciding_[game * slots_ + a] = episodes_[game].decides(kAgents[a]);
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

void AssemblyVecGame::reset() {
  for (int i = 0; i < num_games_; ++i) {
    const AssemblyBuffers b = buffers(i);
    reset_assembly(*layout_, episodes_[i], b);
    double ignored[kNumAgents] = {0, 0};  // the human moves first at time 0: no time passes
    if (human_) settle(i, b, ignored);
    publish_deciding(i);
  }
}

void AssemblyVecGame::step(std::span<const int32_t> actions) {
  if (actions.size() != static_cast<size_t>(num_games_) * slots_)
    throw std::invalid_argument("AssemblyVecGame::step needs one action per game and slot");
  const size_t obs = static_cast<size_t>(layout_->obs_size);
  for (int i = 0; i < num_games_; ++i) {
    const AssemblyBuffers b = buffers(i);
    AssemblyEpisode& ep = episodes_[i];
    const size_t first = static_cast<size_t>(i) * slots_;
    double reward[kNumAgents];
    bool acted[kNumAgents];
    if (human_) {
      const int32_t robot = actions[first];
      int32_t both[kNumAgents] = {robot, 0};
      if (ep.decides(Agent::human)) both[1] = action_index(scripted_choice(i, action_at(robot, layout_->n)), layout_->n);
      step_assembly(*layout_, ep, b, both, outcome_);
      for (int a = 0; a < kNumAgents; ++a) reward[a] = outcome_.reward[a], acted[a] = outcome_.acted[a];
      settle(i, b, reward);
    } else {
      step_assembly(*layout_, ep, b, &actions[first], outcome_);
      for (int a = 0; a < kNumAgents; ++a) reward[a] = outcome_.reward[a], acted[a] = outcome_.acted[a];
    }
    for (int a = 0; a < slots_; ++a) {
      rewards_[first + a] = static_cast<float>(reward[a]);
      acted_[first + a] = acted[a];
      agent_done_[first + a] = ep.terminated;
    }
    terminated_[i] = ep.terminated;
    truncated_[i] = ep.truncated;
    if (ep.over()) {
      // Auto-reset: keep what the learner needs of the ended episode, then start the next.
      std::copy_n(observations_.begin() + first * obs, slots_ * obs, final_observations_.begin() + first * obs);
      for (int a = 0; a < slots_; ++a) episode_returns_[first + a] = static_cast<float>(ep.returns[a]);
      episode_lengths_[i] = ep.steps;
      episode_times_[i] = ep.t;
      reset_assembly(*layout_, ep, b);
      double ignored[kNumAgents] = {0, 0};
      if (human_) settle(i, b, ignored);
    }
    publish_deciding(i);
  }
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
  for (int i = 0; i < num_games_; ++i) publish_deciding(i);
}

}  // namespace rarl

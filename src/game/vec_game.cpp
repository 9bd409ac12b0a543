#include "game/vec_game.hpp"

#include <algorithm>
#include <stdexcept>

#include "game/snapshot_bytes.hpp"

namespace rarl {

VecGame::VecGame(const Task& task, Mode mode, int num_games)
    : VecGame(std::make_shared<const Layout>(task, mode), num_games) {}

VecGame::VecGame(std::shared_ptr<const Layout> layout, int num_games)
    : layout_(std::move(layout)), num_games_(num_games), agents_(layout_->agents()) {
  if (num_games < 1) throw std::invalid_argument("VecGame needs at least one game");
  const size_t slots = static_cast<size_t>(num_games) * agents_.size();
  const size_t obs = slots * layout_->obs_size;
  states_.resize(num_games);
  visited_.assign(static_cast<size_t>(num_games) * kNumAgents * layout_->visited_words, 0);
  observations_.resize(obs);
  final_observations_.resize(obs);
  for (size_t s = 0; s < slots; ++s) {
    std::copy(layout_->static_channels.begin(), layout_->static_channels.end(),
              observations_.begin() + static_cast<ptrdiff_t>(s * layout_->obs_size));
  }
  final_observations_ = observations_;
  rewards_.assign(slots, 0);
  shaped_.assign(slots, 0);
  episode_returns_.assign(slots, 0);
  episode_shaped_.assign(slots, 0);
  acted_.assign(slots, 0);
  agent_done_.assign(slots, 0);
  episode_terminals_.assign(slots, 0);
  terminated_.assign(num_games, 0);
  truncated_.assign(num_games, 0);
  episode_lengths_.assign(num_games, 0);
  masks_.assign(slots * kNumActions, 1);
  deciding_.assign(slots, 1);
  int_actions_.resize(slots);
  reset();
}

EpisodeBuffers VecGame::buffers(int game) {
  EpisodeBuffers b{};
  const int n = num_agents();
  for (int a = 0; a < kNumAgents; ++a) {
    b.observation[a] = nullptr;
    b.visited[a] = visited_.data() + (static_cast<size_t>(game) * kNumAgents + a) * layout_->visited_words;
  }
  for (int slot = 0; slot < n; ++slot)
    b.observation[index_of(agents_[slot])] =
        observations_.data() + (static_cast<size_t>(game) * n + slot) * layout_->obs_size;
  return b;
}

void VecGame::set_exploring_starts(double probability, uint64_t seed) {
  explore_threshold_ = probability >= 1 ? UINT64_MAX : static_cast<uint64_t>(probability * 18446744073709551616.0);
  rng_ = SplitMix64(seed);
}

void VecGame::reset_game(int i, const EpisodeBuffers& b) {
  if (explore_threshold_ == 0 || rng_.next() >= explore_threshold_) {
    reset_episode(*layout_, states_[i], b);
    return;
  }
  const auto& cells = layout_->open_non_terminal;
  int starts[kNumAgents] = {-1, -1};
  for (int a = 0; a < kNumAgents; ++a) {
    if (!layout_->present[a]) continue;
    do starts[a] = cells[rng_.next() % cells.size()];
    while (a == 1 && starts[0] == starts[1]);  // agents never share a cell
  }
  reset_episode(*layout_, states_[i], b, starts);
}

void VecGame::publish_deciding(int game) {
  const int n = num_agents();
  for (int slot = 0; slot < n; ++slot) {
    const size_t k = static_cast<size_t>(game) * n + slot;
    const bool active = states_[game].agent[index_of(agents_[slot])].active;
    deciding_[k] = active;
    uint8_t* m = &masks_[k * kNumActions];
    for (int a = 0; a < kNumActions; ++a) m[a] = active || a == static_cast<int>(Action::wait);
  }
}

void VecGame::reset() {
  for (int i = 0; i < num_games_; ++i) {
    reset_game(i, buffers(i));
    publish_deciding(i);
  }
}

void VecGame::step(std::span<const int32_t> actions) {
  if (actions.size() != int_actions_.size())
    throw std::invalid_argument("VecGame::step needs num_games * num_agents actions");
  for (size_t i = 0; i < actions.size(); ++i) {
    if (actions[i] < 0 || actions[i] >= kNumActions) throw std::invalid_argument("VecGame::step: no such action");
    int_actions_[i] = static_cast<Action>(actions[i]);
  }
  step(std::span<const Action>(int_actions_));
}

void VecGame::step(std::span<const Action> actions) {
  const int n = num_agents();
  const size_t obs_size = layout_->obs_size;
  if (actions.size() != static_cast<size_t>(num_games_) * n)
    throw std::invalid_argument("VecGame::step needs num_games * num_agents actions");
  Action joint[kNumAgents] = {Action::wait, Action::wait};
  for (int i = 0; i < num_games_; ++i) {
    for (int slot = 0; slot < n; ++slot) joint[index_of(agents_[slot])] = actions[i * n + slot];
    const EpisodeBuffers b = buffers(i);
    EpisodeState& state = states_[i];
    step_episode(*layout_, state, b, joint, outcome_);
    bool became_done = false;
    for (int slot = 0; slot < n; ++slot) {
      const AgentRecord& rec = outcome_.agent[index_of(agents_[slot])];
      const size_t k = static_cast<size_t>(i) * n + slot;
      rewards_[k] = static_cast<float>(rec.reward);
      shaped_[k] = static_cast<float>(rec.shaped_reward);
      acted_[k] = rec.acted;
      agent_done_[k] = (rec.events & kDone) != 0;
      became_done |= agent_done_[k] != 0;
    }
    terminated_[i] = state.terminated;
    truncated_[i] = state.truncated;
    if (!state.over()) {
      if (became_done) publish_deciding(i);  // masks change only when an agent leaves the grid
      continue;
    }
    // Auto-reset: keep what the learner needs of the ended episode, then start the next.
    const size_t first = static_cast<size_t>(i) * n * obs_size;
    std::copy_n(observations_.begin() + first, n * obs_size, final_observations_.begin() + first);
    for (int slot = 0; slot < n; ++slot) {
      const int a = index_of(agents_[slot]);
      const size_t k = static_cast<size_t>(i) * n + slot;
      episode_returns_[k] = static_cast<float>(state.returns[a]);
      episode_shaped_[k] = static_cast<float>(state.shaped_returns[a]);
      episode_terminals_[k] = state.agent[a].last_terminal;
    }
    episode_lengths_[i] = state.time_step;
    reset_game(i, b);
    publish_deciding(i);
  }
}

// The episode states are plain structs, so the snapshot is their bytes, then the visited bitsets,
// the observations and the exploring-start generator.
std::string VecGame::snapshot() const {
  return save_parts({bytes_of(states_), bytes_of(visited_), bytes_of(observations_), value_bytes(rng_)});
}

void VecGame::restore(std::string_view bytes) {
  load_parts(bytes, {bytes_of(states_), bytes_of(visited_), bytes_of(observations_), value_bytes(rng_)});
  for (int i = 0; i < num_games_; ++i) publish_deciding(i);
}

}  // namespace rarl

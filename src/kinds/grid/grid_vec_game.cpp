#include "kinds/grid/grid_vec_game.hpp"

#include <algorithm>

#include "core/snapshot_bytes.hpp"

namespace rarl {

GridVecGame::GridVecGame(const GridTask& task, GridMode mode, int num_games)
    : GridVecGame(std::make_shared<const GridLayout>(task, mode), num_games) {}

GridVecGame::GridVecGame(std::shared_ptr<const GridLayout> layout, int num_games)
    : VecGameOf(num_games, layout->agents(), layout->obs_size, kGridActions, /*shaping=*/true), layout_(std::move(layout)) {
  const size_t slots = static_cast<size_t>(num_games) * num_agents();
  states_.resize(num_games);
  visited_.assign(static_cast<size_t>(num_games) * kNumAgents * layout_->visited_words, 0);
  for (size_t s = 0; s < slots; ++s)
    std::copy(layout_->static_channels.begin(), layout_->static_channels.end(),
              observations_.begin() + static_cast<ptrdiff_t>(s * layout_->obs_size));
  final_observations_ = observations_;
  episode_terminals_.assign(slots, 0);
  reset();
}

GridBuffers GridVecGame::buffers(int game) {
  GridBuffers b{};
  const size_t words = layout_->visited_words;
  for (int a = 0; a < kNumAgents; ++a) {
    b.observation[a] = nullptr;
    b.visited[a] = visited_.data() + (static_cast<size_t>(game) * kNumAgents + a) * words;
  }
  const Agent* agent = agents().data();
  for (int slot = 0; slot < slots(); ++slot) b.observation[index_of(agent[slot])] = observation_row(game, slot);
  return b;
}

void GridVecGame::set_exploring_starts(double probability, uint64_t seed) {
  explore_threshold_ = probability >= 1 ? UINT64_MAX : static_cast<uint64_t>(probability * 18446744073709551616.0);
  rng_ = SplitMix64(seed);
}

void GridVecGame::publish_deciding(int game) {
  for (int slot = 0; slot < num_agents(); ++slot) {
    const bool active = states_[game].agent[index_of(agents()[slot])].active;
    deciding_[row(game) + slot] = active;
    uint8_t* m = mask_row(game, slot);
    for (int a = 0; a < kGridActions; ++a) m[a] = active || a == static_cast<int>(GridAction::wait);
  }
}

void GridVecGame::start_episode(int game) {
  const GridBuffers b = buffers(game);
  if (explore_threshold_ == 0 || rng_.next() >= explore_threshold_) {
    reset_grid(*layout_, states_[game], b);
  } else {
    const auto& cells = layout_->open_non_terminal;
    int starts[kNumAgents] = {-1, -1};
    for (int a = 0; a < kNumAgents; ++a) {
      if (!layout_->present[a]) continue;
      do starts[a] = cells[rng_.next() % cells.size()];
      while (a == 1 && starts[0] == starts[1]);  // agents never share a cell
    }
    reset_grid(*layout_, states_[game], b, starts);
  }
  publish_deciding(game);
}

// Inlined into the loop (VecGameOf<GridVecGame>, instantiated below): it runs once per game and step.
[[gnu::always_inline]] inline GridVecGame::StepEnd GridVecGame::play_step(int game, const int32_t* actions) {
  const int n = slots();
  const Agent* agent = agents().data();
  GridAction joint[kNumAgents] = {GridAction::wait, GridAction::wait};
  for (int slot = 0; slot < n; ++slot) joint[index_of(agent[slot])] = static_cast<GridAction>(actions[slot]);
  GridEpisode& state = states_[game];
  step_grid(*layout_, state, buffers(game), joint, outcome_);
  bool became_done = false;
  const size_t first = row(game);
  for (int slot = 0; slot < n; ++slot) {
    const GridRecord& rec = outcome_.agent[index_of(agent[slot])];
    const size_t k = first + slot;
    rewards_[k] = static_cast<float>(rec.reward);
    shaped_[k] = static_cast<float>(rec.shaped_reward);
    acted_[k] = rec.acted;
    agent_done_[k] = (rec.events & kDone) != 0;
    became_done |= agent_done_[k] != 0;
  }
  if (!state.over() && became_done) publish_deciding(game);  // masks change only when an agent leaves the grid
  return {state.terminated, state.truncated};
}

void GridVecGame::end_episode(int game) {
  const GridEpisode& state = states_[game];
  for (int slot = 0; slot < num_agents(); ++slot) {
    const int a = index_of(agents()[slot]);
    const size_t k = row(game) + slot;
    episode_returns_[k] = static_cast<float>(state.returns[a]);
    episode_shaped_[k] = static_cast<float>(state.shaped_returns[a]);
    episode_terminals_[k] = state.agent[a].last_terminal;
  }
  episode_lengths_[game] = state.time_step;
}

// The episode states are plain structs, so the snapshot is their bytes, then the visited bitsets,
// the observations and the exploring-start generator.
std::string GridVecGame::snapshot() const {
  return save_parts({bytes_of(states_), bytes_of(visited_), bytes_of(observations_), value_bytes(rng_)});
}

void GridVecGame::restore(std::string_view bytes) {
  load_parts(bytes, {bytes_of(states_), bytes_of(visited_), bytes_of(observations_), value_bytes(rng_)});
  for (int i = 0; i < num_games(); ++i) publish_deciding(i);
}

template class VecGameOf<GridVecGame>;  // here, where the step it calls is defined

}  // namespace rarl

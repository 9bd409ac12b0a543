#include "game/vec_game.hpp"

#include <algorithm>
#include <cstring>
#include <type_traits>
#include <stdexcept>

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
  rng_ = seed;
}

uint64_t VecGame::next_random() {  // splitmix64: tiny state, so snapshots stay exact
  uint64_t z = (rng_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void VecGame::reset_game(int i, const EpisodeBuffers& b) {
  if (explore_threshold_ == 0 || next_random() >= explore_threshold_) {
    reset_episode(*layout_, states_[i], b);
    return;
  }
  const auto& cells = layout_->open_non_terminal;
  int starts[kNumAgents] = {-1, -1};
  for (int a = 0; a < kNumAgents; ++a) {
    if (!layout_->present[a]) continue;
    do starts[a] = cells[next_random() % cells.size()];
    while (a == 1 && starts[0] == starts[1]);  // agents never share a cell
  }
  reset_episode(*layout_, states_[i], b, starts);
}

void VecGame::reset() {
  for (int i = 0; i < num_games_; ++i) reset_game(i, buffers(i));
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
    for (int slot = 0; slot < n; ++slot) {
      const AgentRecord& rec = outcome_.agent[index_of(agents_[slot])];
      const size_t k = static_cast<size_t>(i) * n + slot;
      rewards_[k] = static_cast<float>(rec.reward);
      shaped_[k] = static_cast<float>(rec.shaped_reward);
      acted_[k] = rec.acted;
      agent_done_[k] = (rec.events & kDone) != 0;
    }
    terminated_[i] = state.terminated;
    truncated_[i] = state.truncated;
    if (!state.over()) continue;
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
  }
}

// The episode states are plain structs, so the snapshot is their bytes, then the visited bitsets
// and the observations.
std::string VecGame::snapshot() const {
  static_assert(std::is_trivially_copyable_v<EpisodeState>);
  std::string out;
  auto put = [&out](const auto& v) {
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
  };
  put(states_);
  put(visited_);
  put(observations_);
  out.append(reinterpret_cast<const char*>(&rng_), sizeof rng_);
  return out;
}

void VecGame::restore(std::string_view bytes) {
  const size_t expected = states_.size() * sizeof(EpisodeState) + visited_.size() * sizeof(uint64_t) +
                          observations_.size() * sizeof(float) + sizeof rng_;
  if (bytes.size() != expected) throw std::runtime_error("the saved games do not match this task and batch size");
  size_t pos = 0;
  auto get = [&](auto& v) {
    const size_t n = v.size() * sizeof(v[0]);
    std::memcpy(v.data(), bytes.data() + pos, n);
    pos += n;
  };
  get(states_);
  get(visited_);
  get(observations_);
  std::memcpy(&rng_, bytes.data() + pos, sizeof rng_);
}

}  // namespace rarl

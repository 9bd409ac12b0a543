#include "game/assembly/assembly_vec_game.hpp"

#include <algorithm>
#include <stdexcept>

#include "game/snapshot_bytes.hpp"

namespace rarl {

AssemblyVecGame::AssemblyVecGame(const AssemblyTask& task, int num_games)
    : AssemblyVecGame(std::make_shared<const AssemblyLayout>(task), num_games) {}

AssemblyVecGame::AssemblyVecGame(std::shared_ptr<const AssemblyLayout> layout, int num_games)
    : layout_(std::move(layout)), num_games_(num_games) {
  if (num_games < 1) throw std::invalid_argument("AssemblyVecGame needs at least one game");
  const size_t games = static_cast<size_t>(num_games), slots = games * kNumAgents, n = layout_->n;
  episodes_.resize(games);
  status_.resize(games * n);
  missing_.resize(games * n);
  observations_.resize(slots * layout_->obs_size);
  final_observations_.resize(slots * layout_->obs_size);
  masks_.resize(slots * layout_->num_actions);
  deciding_.assign(slots, 0);
  acted_.assign(slots, 0);
  rewards_.assign(slots, 0);
  episode_returns_.assign(slots, 0);
  terminated_.assign(games, 0);
  truncated_.assign(games, 0);
  episode_lengths_.assign(games, 0);
  episode_times_.assign(games, 0);
  reset();
}

AssemblyBuffers AssemblyVecGame::buffers(int game) {
  const size_t g = static_cast<size_t>(game), n = layout_->n;
  AssemblyBuffers b{status_.data() + g * n, missing_.data() + g * n, {}, {}};
  for (int a = 0; a < kNumAgents; ++a) {
    b.observation[a] = observations_.data() + (g * kNumAgents + a) * layout_->obs_size;
    b.mask[a] = masks_.data() + (g * kNumAgents + a) * layout_->num_actions;
  }
  return b;
}

void AssemblyVecGame::publish_deciding(int game) {
  for (int a = 0; a < kNumAgents; ++a) deciding_[game * kNumAgents + a] = episodes_[game].decides(kAgents[a]);
}

void AssemblyVecGame::reset() {
  for (int i = 0; i < num_games_; ++i) {
    reset_assembly(*layout_, episodes_[i], buffers(i));
    publish_deciding(i);
  }
}

void AssemblyVecGame::step(std::span<const int32_t> actions) {
  if (actions.size() != static_cast<size_t>(num_games_) * kNumAgents)
    throw std::invalid_argument("AssemblyVecGame::step needs num_games * 2 actions");
  const size_t obs = static_cast<size_t>(layout_->obs_size);
  for (int i = 0; i < num_games_; ++i) {
    const AssemblyBuffers b = buffers(i);
    AssemblyEpisode& ep = episodes_[i];
    step_assembly(*layout_, ep, b, &actions[static_cast<size_t>(i) * kNumAgents], outcome_);
    for (int a = 0; a < kNumAgents; ++a) {
      const size_t k = static_cast<size_t>(i) * kNumAgents + a;
      rewards_[k] = static_cast<float>(outcome_.reward[a]);
      acted_[k] = outcome_.acted[a];
    }
    terminated_[i] = ep.terminated;
    truncated_[i] = ep.truncated;
    if (ep.over()) {
      // Auto-reset: keep what the learner needs of the ended episode, then start the next.
      const size_t first = static_cast<size_t>(i) * kNumAgents * obs;
      std::copy_n(observations_.begin() + first, kNumAgents * obs, final_observations_.begin() + first);
      for (int a = 0; a < kNumAgents; ++a)
        episode_returns_[static_cast<size_t>(i) * kNumAgents + a] = static_cast<float>(ep.returns[a]);
      episode_lengths_[i] = ep.steps;
      episode_times_[i] = ep.t;
      reset_assembly(*layout_, ep, b);
    }
    publish_deciding(i);
  }
}

// Episodes are plain structs, so the snapshot is their bytes, then the per-game buffers.
std::string AssemblyVecGame::snapshot() const {
  return save_parts({bytes_of(episodes_), bytes_of(status_), bytes_of(missing_), bytes_of(observations_), bytes_of(masks_)});
}

void AssemblyVecGame::restore(std::string_view bytes) {
  load_parts(bytes, {bytes_of(episodes_), bytes_of(status_), bytes_of(missing_), bytes_of(observations_), bytes_of(masks_)});
  for (int i = 0; i < num_games_; ++i) publish_deciding(i);
}

}  // namespace rarl

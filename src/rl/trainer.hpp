#pragma once
// The training loop, top to bottom as CleanRL's ppo.py: collect a rollout from N batched
// games (of any kind, through the one BatchedGame interface its Kind makes), compute GAE, run
// the PPO update, log, checkpoint. A run lives in one folder (core/run_folder.hpp).
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "core/run_folder.hpp"
#include "rl/collective.hpp"

namespace rarl {

struct TrainProgress {
  int64_t step = 0, total_steps = 0;
  int64_t iteration = 0, iterations = 0;
  int64_t episodes = 0;
  double mean_return[kNumAgents] = {0, 0};  // per agent, of the last 50 episodes
  double steps_per_second = 0;
  double seconds_left = 0;
};

struct TrainOutcome {
  bool diverged = false;  // a NaN or infinite loss stopped training; the last checkpoint stays
  bool stopped = false;   // on_progress asked to stop; a checkpoint was written
  int64_t steps = 0;
  std::string message;
};

class Trainer {
 public:
  // A new run in `run_dir`, which must not hold a run yet. With `ranks`, this is one rank of a
  // data-parallel run (rl/collective.hpp): it plays train.num_games games of its own, with a seed
  // of its own, and learns with the others (an iteration is every rank's batch); rank 0 alone
  // writes the run folder.
  Trainer(const TrainConfig& config, const TaskFile& task, const std::filesystem::path& run_dir,
          Collective* ranks = nullptr);
  // The run in `run_dir`, continued from its last checkpoint with the config it was started with.
  // With `ranks`, every rank reads the folder's config and task, and takes the learners and
  // counters of rank 0, which reads the checkpoint; rank 0's games continue exactly, the other
  // ranks' start anew.
  static std::unique_ptr<Trainer> resume(const std::filesystem::path& run_dir, Collective* ranks = nullptr);
  ~Trainer();

  // Trains to the end. After every iteration `on_progress` is told where training stands; when
  // it returns false, training stops there with a checkpoint, ready for resume().
  TrainOutcome run(const std::function<bool(const TrainProgress&)>& on_progress = {});

  const TrainConfig& config() const;

 private:
  struct State;
  explicit Trainer(std::unique_ptr<State> state);
  std::unique_ptr<State> s_;
};

}  // namespace rarl

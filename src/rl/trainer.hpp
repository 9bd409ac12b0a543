#pragma once
// The training loop, top to bottom as CleanRL's ppo.py: collect a rollout from N batched
// games (grid or assembly, through the one BatchedGame interface), compute GAE, run the PPO
// update, log, checkpoint. A run lives in one folder:
//   config.yaml   the resolved training config      task.yaml     the resolved task
//   metrics.jsonl one line per episode and update   checkpoints/  latest.ckpt (resumable)
//   policy.ckpt   the final policy
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "rl/train_config.hpp"
#include "task/task_file.hpp"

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
  // A new run in `run_dir`, which must not hold a run yet.
  Trainer(const TrainConfig& config, const AnyTask& task, const std::filesystem::path& run_dir);
  // The run in `run_dir`, continued from its last checkpoint with the config it was started with.
  static std::unique_ptr<Trainer> resume(const std::filesystem::path& run_dir);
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

// File names inside a run folder.
namespace run_files {
inline constexpr const char* kConfig = "config.yaml";
inline constexpr const char* kTask = "task.yaml";
inline constexpr const char* kMetrics = "metrics.jsonl";
inline constexpr const char* kCheckpoint = "checkpoints/latest.ckpt";
inline constexpr const char* kPolicy = "policy.ckpt";

// The policy file's section for an agent's final policy.
inline std::string policy_section(Agent a) { return a == Agent::robot ? "policy" : "human_policy"; }

// Throws InputError unless `run_dir` holds a run that `rarl train` started.
void require_run(const std::filesystem::path& run_dir);
// The kind of task the run was trained on (InputError as require_run, or on a bad task file).
TaskKind task_kind(const std::filesystem::path& run_dir);
}  // namespace run_files

}  // namespace rarl

#pragma once
// A training run's folder, as `rarl train` writes it and every other command reads it:
//   config.yaml   the resolved training config      task.yaml     the resolved task, of any kind
//   metrics.jsonl one line per episode and update   checkpoints/  latest.ckpt (resumable)
//   policy.ckpt   the final policies
// A folder is opened here once, its config and task read once, the kind taken from the task.
#include <filesystem>
#include <memory>
#include <string>

#include "core/agents.hpp"
#include "core/policy.hpp"
#include "core/task_file.hpp"
#include "core/train_config.hpp"

namespace rarl {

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
}  // namespace run_files

struct RunFolder {
  std::filesystem::path dir;
  TrainConfig config;
  TaskFile task;

  const Kind& kind() const { return task.kind(); }
  // The run's name: its folder's last component.
  std::string name() const;
};

// InputError unless `dir` holds a run with a readable config and task.
RunFolder open_run_folder(const std::filesystem::path& dir);

// A finished run with its trained agents (src/rl loads them: load_trained_run).
struct TrainedRun {
  RunFolder folder;
  std::unique_ptr<Policy> robot;
  std::unique_ptr<Policy> human;  // adversarial runs only

  const Kind& kind() const { return folder.kind(); }
  const TaskFile& task() const { return folder.task; }
  const TrainConfig& config() const { return folder.config; }
};

}  // namespace rarl

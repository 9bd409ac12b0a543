#include "core/run_folder.hpp"

#include "util/input_error.hpp"

namespace rarl {

namespace fs = std::filesystem;

void run_files::require_run(const fs::path& run_dir) {
  if (!fs::exists(run_dir / kConfig))
    throw InputError({run_dir.string(), 0, 0}, "is not a training run (it has no config.yaml)",
                     "expected the folder a `rarl train` wrote");
}

std::string RunFolder::name() const { return (dir.filename().empty() ? dir.parent_path().filename() : dir.filename()).string(); }

RunFolder open_run_folder(const fs::path& dir) {
  run_files::require_run(dir);
  TrainConfig config = load_train_config((dir / run_files::kConfig).string(), {});
  return {dir, std::move(config), load_task_file((dir / run_files::kTask).string())};
}

}  // namespace rarl

#pragma once
// `rarl reproduce`: the paper's experiment end to end. For several seeds it trains the robot
// alone and the robot against a learning human on one task, evaluates every robot against every
// human model, draws the figures, and writes one report folder:
//   index.html  results.md  results.json  figure3-seedN.png/.svg  grid.png/.svg  episode.gif
//   runs/       the run folders it trained
#include <filesystem>
#include <functional>
#include <string>

#include "core/collective.hpp"
#include "core/task_file.hpp"
#include "core/train_config.hpp"

namespace rarl {

struct ReproduceOptions {
  int seeds = 3;
  int episodes = 100;              // per evaluation cell
  TrainConfig config;              // the base config of every run (mode and seed are set per run)
  std::filesystem::path out = "reports/reproduction";
  int workers = 2;                 // runs trained at once
  std::function<void(const std::string&)> progress;  // one line per finished step
  Collective* ranks = nullptr;     // each rank trains its share of the runs; rank 0 reports
};

// `task`: a grid task. Returns the path of index.html (on a rank other than 0: empty, once every
// rank's runs are trained).
std::filesystem::path reproduce_paper(const TaskFile& task, const ReproduceOptions& options);

}  // namespace rarl

// End-to-end training throughput on the built-in case study: environment time steps per second
// including PPO updates, the robot alone and both agents learning, with one and with two
// threads (median of three runs each); then the wall time for the default config to train the
// robot alone and evaluate it greedily.
// Run: make bench
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <filesystem>
#include <vector>

#include <unistd.h>

#include "eval/evaluate.hpp"
#include "rl/trainer.hpp"
#include "task/task_loader.hpp"

namespace fs = std::filesystem;
using namespace rarl;

static fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("rarl_bench_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

static double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a line at a time, also into a log
  const int64_t steps = argc > 1 ? std::atoll(argv[1]) : 204800;
  const Task task = builtin_task();
  for (const char* mode : {"single", "adversarial"}) {
    std::printf("training throughput, %s, case study, default config, %lld steps per run\n",
                std::string(mode) == "single" ? "robot alone" : "robot and human learning (simultaneous)",
                static_cast<long long>(steps));
    for (int threads : {1, 2}) {
      std::vector<double> rates;
      for (int rep = 0; rep < 3; ++rep) {
        TrainConfig c;
        c.mode = mode;
        c.threads = threads;
        c.total_steps = steps;
        const fs::path dir = scratch("rate");
        const auto t0 = std::chrono::steady_clock::now();
        const TrainOutcome out = Trainer(c, task, dir).run();
        rates.push_back(static_cast<double>(out.steps) / seconds_since(t0));
        fs::remove_all(dir);
      }
      std::sort(rates.begin(), rates.end());
      std::printf("  threads %d: %8.0f environment time steps/s (median of 3; min %.0f, max %.0f)\n", threads, rates[1],
                  rates.front(), rates.back());
    }
  }

  const fs::path dir = scratch("solve");
  const auto t0 = std::chrono::steady_clock::now();
  Trainer(TrainConfig{}, task, dir).run();
  TrainedRun run = load_run(dir);
  const Evaluation ev = evaluate_robot_alone(run.task, *run.robot, 1, /*greedy=*/true);
  const double wall = seconds_since(t0);
  const std::vector<StateId> red_path = {1, 2, 12, 13, 14, 18, 19, 20};
  std::printf("solve: default config (%lld steps), train + greedy eval in %.1f s wall: %s\n",
              static_cast<long long>(TrainConfig{}.total_steps), wall,
              ev.sequence == red_path ? "the red path 1-2-12-13-14-18-19-20" : "NOT the red path");
  std::printf("  greedy sequence:");
  for (StateId s : ev.sequence) std::printf(" %d", s);
  std::printf("\n");
  fs::remove_all(dir);
  return 0;
}

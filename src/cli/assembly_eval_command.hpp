#pragma once
// `rarl eval RUN` for a run trained on an assembly task: the learned robot against a human
// model, or with --certify side by side with the exact values and the baselines.
#include <cstdint>
#include <filesystem>
#include <string>

namespace rarl::cli {

struct AssemblyEvalOptions {
  std::string run, human, gantt;
  int episodes = 100;
  uint64_t seed = 1;
  bool greedy = false, json = false, certify = false;
  int64_t max_states = 4'000'000;
  double milp_seconds = 10;
};

int eval_assembly_run(const AssemblyEvalOptions& o);

}  // namespace rarl::cli

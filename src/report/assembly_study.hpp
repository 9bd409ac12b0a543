#pragma once
// `rarl reproduce --suite assembly`: robust robots trained adversarially on assembly products
// for several seeds, each certified against the exact values and compared with the
// conventional baselines, in one report folder:
//   index.html  results.md  results.json
//   gap.png/.svg                      (T_worst - T_rob) / T_rob against the number of operations
//   PRODUCT-curve.png/.svg            learning curves: makespan per training episode, per seed
//   PRODUCT-cooperative.png/.svg      Gantt: the learned robot (seed 1) with the cooperative human
//   PRODUCT-worst.png/.svg            Gantt: the learned robot (seed 1) against its worst-case human
//   runs/PRODUCT-seedN/               the run folders it trained
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "rl/train_config.hpp"
#include "solve/values.hpp"

namespace rarl {

struct StudyProduct {
  std::string name;    // file-name safe
  std::string origin;  // where it came from, in words
  AssemblyTask task;
};

// Synthetic products of `ops` operations in the spirit of SALBPGen (order strength 0.5, task
// times 1..10), every operation open to both agents, the human's budget K = 1, D = 2.
StudyProduct generated_product(int ops, uint64_t seed);

struct AssemblyStudyOptions {
  int seeds = 3;
  TrainConfig config;  // every run's config; the mode is adversarial and the seed set per run
  ValueOptions values;  // the exact programme's state limit and the MILP's time (budgets: each task's)
  std::filesystem::path out = "reports/assembly";
  int workers = 2;  // runs trained at once
  std::function<void(const std::string&)> progress;  // one line per finished step
};

// Returns the path of index.html.
std::filesystem::path study_assemblies(const std::vector<StudyProduct>& products, const AssemblyStudyOptions& options);

}  // namespace rarl

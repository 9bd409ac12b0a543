#pragma once
// `rarl reproduce --suite assembly`: robust robots trained on assembly products for several
// seeds by two recipes, RARL (against a learning human, the paper's approach) and oracle
// (against the exact worst-case human, where the exact programme can run), and a generalist
// (one graph policy per seed trained on generated products only, played zero-shot on every
// product), each certified against the exact values and compared with the conventional
// baselines, in one folder:
//   index.html  results.md  results.json
//   gap.png/.svg                        (T_worst - T_rob) / T_rob against the number of operations
//   PRODUCT-RECIPE-curve.png/.svg       learning curves: makespan per training episode, per seed
//   PRODUCT-RECIPE-cooperative.png/.svg Gantt: the learned robot (seed 1) with the cooperative human
//   PRODUCT-RECIPE-worst.png/.svg       Gantt: the learned robot (seed 1) against its worst-case human
//   runs/PRODUCT-RECIPE-seedN/          the run folders it trained (runs/generalist-seedN/)
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/collective.hpp"
#include "core/train_config.hpp"
#include "kinds/assembly/solve/values.hpp"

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
  TrainConfig config;  // every run's config; mode, human and seed are set per run
  ValueOptions values;  // the exact programme's state limit and the MILP's time (budgets: each task's)
  int64_t worst_case_states = 500'000;  // a learned robot's T_worst on products past the exact T_rob
  // The generalist's training products (train.generate) and humans (train.human); empty: no
  // generalist. Its base task is a generated product of 10 operations none of the study has.
  std::string generalist_products = "ops=5..15,order-strength=0.3..0.6,count=32";
  std::string generalist_humans = "worst-case,cooperative";
  // Its teacher (train.teacher, weight 1 until half the run; empty: none): the rule, which
  // measured best on held-out products (README, Findings); the exact robot made it worse there.
  std::string generalist_teacher = "critical-path";
  std::filesystem::path out = "reports/assembly";
  int workers = 2;  // runs trained at once
  std::function<void(const std::string&)> progress;  // one line per finished step
  Collective* ranks = nullptr;  // each rank trains its share of the runs; rank 0 reports
};

// Returns the path of index.html (on a rank other than 0: empty, once every rank's runs are
// trained).
std::filesystem::path study_assemblies(const std::vector<StudyProduct>& products, const AssemblyStudyOptions& options);

}  // namespace rarl

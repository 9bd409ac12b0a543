#pragma once
// The products a run trains on: its task, then train.products (task files, and folders of
// them), then train.generate's products, drawn once from the run's seed with the task's human
// budget and rules, so that a resumed run draws the same ones.
#include <string>
#include <string_view>
#include <vector>

#include "core/train_config.hpp"
#include "kinds/assembly/assembly_task.hpp"

namespace rarl {

// train.generate: ops=A..B,order-strength=X..Y[,count=N][,min-time=T][,max-time=T], each a range
// or a single value; the option names of `rarl assembly generate`.
struct GenerateSpec {
  int ops_low = 0, ops_high = 0;
  double strength_low = 0, strength_high = 0;
  int count = 32, min_time = 1, max_time = 10;
};
// InputError at train.generate on a bad spec.
GenerateSpec parse_generate_spec(std::string_view text);

std::vector<AssemblyTask> training_products(const AssemblyTask& task, const TrainConfig& config);

// train.human as a list: one human, or several (comma-separated) mixed per game, each episode
// drawing its own (e.g. worst-case,sloppy:0.3,cooperative). InputError at train.human on an
// empty item or a repeat.
std::vector<std::string> training_humans(const TrainConfig& config);

}  // namespace rarl

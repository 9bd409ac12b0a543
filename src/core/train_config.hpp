#pragma once
// Every training hyperparameter in one place, CleanRL style, with its default. Settable from a
// YAML config file (`train:` mapping) and from `--set train.KEY=VALUE`; the resolved config is
// saved with each run (its config.yaml), so every part that reads run folders reads this too.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "util/override.hpp"

namespace rarl {

struct TrainConfig {
  std::string mode = "single";   // single: the robot alone (grid) or with `human` (assembly); adversarial: robot and human learners
  std::string human = "cooperative";  // assembly, single mode: the human the robot learns with (scripted, or worst-case)
  // Assembly, network graph: more products to train on beside the run's task, in one batch:
  std::string products;          // task files and folders of them, comma-separated
  std::string generate;          // products drawn at the start: ops=A..B,order-strength=X..Y[,count=N][,min-time=T][,max-time=T]
  // Assembly: a teacher (DAgger): the weight of the cross-entropy to the teacher's move, decayed
  // linearly to 0 at teach_until (a share of the run). 0: no teacher. `teacher`: exact (the
  // robust-then-fast robot of the exact programme; products past teach_states states are not
  // taught), critical-path (the rule, on every product of any size), mixed (exact where the
  // programme runs within teach_states, the rule on the other products) or guided (the rule,
  // corrected by the exact robot where it would lose the worst case). teach_floor: the share of
  // `teach` the decay stops at (0: to nothing), to keep PPO near the teacher for the whole run.
  double teach = 0.0;
  std::string teacher = "exact";
  double teach_until = 0.5;
  double teach_floor = 0.0;
  int64_t teach_states = 200000;
  // Assembly across products: a curriculum over size. The products drawn grow from the smallest
  // quarter (by operations) to all of them, linearly over this share of the run. 0: all from
  // the start.
  double curriculum = 0.0;
  int oracle_every = 10;         // human worst-case: iterations between refreshing the robot it answers
  int64_t oracle_states = 2000000;  // human worst-case: the exact programme's state limit (across products: shared among them)
  double oracle_noise = 0.0;     // human worst-case: probability of a random legal action instead
  std::string schedule = "simultaneous";  // adversarial: simultaneous | alternating (Pinto et al. 2017)
  int robot_iterations = 1;      // alternating: robot-only iterations per phase (human frozen)
  int human_iterations = 1;      // alternating: human-only iterations per phase (robot frozen)
  std::string robot_init;        // warm start: a run folder whose final robot policy to start from
  std::string human_init;        // warm start: a run folder whose final human policy to start from
  uint64_t seed = 1;
  int threads = 1;               // intra-op threads of the network maths
  int num_games = 32;            // parallel games (CleanRL: num_envs)
  int rollout_steps = 64;        // time steps per game per iteration (num_steps)
  int64_t total_steps = 200000;  // environment time steps over the whole run
  std::string network = "mlp";   // mlp (over the flattened image) | cnn (grids) | graph (assemblies: any size)
  int hidden = 64;               // width of the hidden layers
  double learning_rate = 1e-3;
  bool anneal_lr = true;         // linear decay to 0 over the run
  double gamma = 0.99;            // per step; on assemblies a step is a decision instant
  double gae_lambda = 0.95;
  int epochs = 4;                // K: passes over each rollout
  int minibatches = 4;
  bool norm_adv = true;
  bool norm_obs = true;          // running mean/std normalisation of the network's input
  double clip_coef = 0.2;
  bool clip_vloss = true;
  double vf_coef = 0.5;          // c1 of the paper's loss
  double ent_coef = 0.02;        // c2 of the paper's loss
  double max_grad_norm = 0.5;
  double reward_scale = 0.1;     // rewards are multiplied by this before learning
  double exploring_starts = 0.5; // share of training episodes begun on random cells
  int checkpoint_every = 20;     // iterations between checkpoints

  bool operator==(const TrainConfig&) const = default;

  int64_t batch_size() const { return static_cast<int64_t>(num_games) * rollout_steps; }
  int64_t minibatch_size() const { return batch_size() / minibatches; }
  int64_t iterations() const { return total_steps / batch_size(); }
};

// Applies a config file (may be empty: defaults) and then the `train.*` overrides.
TrainConfig load_train_config(const std::string& path, std::span<const Override> overrides);
TrainConfig train_config_from_text(std::string_view text, const std::string& source,
                                   std::span<const Override> overrides);

// The config as YAML, `train:` mapping, every key written; load_train_config reads it back.
std::string to_yaml(const TrainConfig& config);

}  // namespace rarl

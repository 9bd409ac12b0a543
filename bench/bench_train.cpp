// End-to-end training throughput on the built-in case study: environment time steps per second
// including PPO updates, the robot alone and both agents learning, with one and with two
// threads (median of three runs each); then the wall time for the default config to train the
// robot alone and evaluate it greedily, and whether seeds 1-4 learn the red path; then the
// same throughput on a generated 20-operation assembly, one thread, for each way of training.
// Run: make bench
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <filesystem>
#include <vector>

#include <unistd.h>

#include "kinds/assembly/assembly_kind.hpp"
#include "kinds/assembly/product_import.hpp"
#include "kinds/grid/grid_eval.hpp"
#include "kinds/grid/grid_kind.hpp"
#include "kinds/grid/grid_loader.hpp"
#include "kinds/grid/grid_vec_game.hpp"
#include "rl/learner.hpp"
#include "rl/trained_run.hpp"
#include "rl/trainer.hpp"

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
  const GridTask task = builtin_grid_task();
  const TaskFile task_file = grid_task_file(task);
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
        const TrainOutcome out = Trainer(c, task_file, dir).run();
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
  Trainer(TrainConfig{}, task_file, dir).run();
  TrainedRun run = load_trained_run(dir);
  const GridEvaluation ev = evaluate_robot_alone(task, *run.robot, 1, /*greedy=*/true);
  const double wall = seconds_since(t0);
  const std::vector<StateId> red_path = {1, 2, 12, 13, 14, 18, 19, 20};
  std::printf("solve: default config (%lld steps), train + greedy eval in %.1f s wall: %s\n",
              static_cast<long long>(TrainConfig{}.total_steps), wall,
              ev.sequence == red_path ? "the red path 1-2-12-13-14-18-19-20" : "NOT the red path");
  std::printf("  greedy sequence:");
  for (StateId s : ev.sequence) std::printf(" %d", s);
  std::printf("\n");
  fs::remove_all(dir);

  int red = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    TrainConfig c;
    c.seed = seed;
    const fs::path d = scratch("seed");
    Trainer(c, task_file, d).run();
    TrainedRun r = load_trained_run(d);
    red += evaluate_robot_alone(task, *r.robot, 1, true).sequence == red_path;
    fs::remove_all(d);
  }
  std::printf("red path learned with the default config in %d of 4 seeds (1-4)\n", red);

  // The learner alone, the robot's rollout of the default config (32 games x 64 steps of real
  // observations): acting on every step and one update, reading all 420 inputs or only the
  // entries that vary. Same data, same run, alternating, median of 5.
  {
    const TrainConfig c;
    GridVecGame games(task, GridMode::single, c.num_games);
    RolloutBuffer buffer(c.rollout_steps, c.num_games, games.observation_size(), kGridActions);
    SplitMix64 rng(3);
    std::vector<int32_t> random_actions(c.num_games);
    for (int t = 0; t < c.rollout_steps; ++t) {
      std::copy(games.observations().begin(), games.observations().end(), buffer.observations.begin() + buffer.at(t, 0) * games.observation_size());
      for (auto& a : random_actions) a = static_cast<int32_t>(rng.below(kGridActions));
      games.step(random_actions);
    }
    for (size_t i = 0; i < buffer.advantages.size(); ++i) buffer.advantages[i] = static_cast<float>(rng.unit() - 0.5), buffer.returns[i] = -1;
    std::vector<double> times[2];
    for (int rep = 0; rep < 5; ++rep)
      for (int variant = 0; variant < 2; ++variant) {
        ObservationShape shape{kNumChannels, task.rows, task.cols};
        if (variant == 1) shape.varying = games.layout().varying_inputs();
        const auto made = make_learner(c, shape, kGridActions);
        Learner& learner = *made;
        std::vector<int32_t> actions(c.num_games);
        const auto t0 = std::chrono::steady_clock::now();
        for (int it = 0; it < 5; ++it) {
          for (int t = 0; t < c.rollout_steps; ++t) {
            const auto obs = std::span<const float>(buffer.observations).subspan(buffer.at(t, 0) * games.observation_size(),
                                                                              c.num_games * games.observation_size());
            learner.observe(obs, c.num_games);
            learner.act(obs, {}, c.num_games, false, actions, std::span(buffer.log_probs).subspan(buffer.at(t, 0), c.num_games),
                        std::span(buffer.values).subspan(buffer.at(t, 0), c.num_games));
          }
          learner.update(buffer, 1e-4);
        }
        times[variant].push_back(seconds_since(t0) / (5.0 * c.batch_size()));
      }
    for (auto& t : times) std::sort(t.begin(), t.end());
    std::printf("learner, robot alone, default config: %.0f steps/s reading all %d inputs, %.0f reading the %zu that vary "
                "(x%.2f; median of 5)\n",
                1 / times[0][2], games.observation_size(), 1 / times[1][2], games.layout().varying_inputs().size(),
                times[0][2] / times[1][2]);
  }

  // A generated 20-operation product (order strength 0.5, times 1-10, K = 1, D = 2).
  GeneratorSettings g;
  g.ops = 20;
  const AssemblyTask product = to_assembly(generate_product(g), AgentAssignment{});
  struct Way {
    const char* name;
    const char* mode;
    const char* human;
    int64_t steps;
  };
  for (const Way& w : {Way{"single, cooperative human", "single", "cooperative", steps},
                       Way{"adversarial, learning human (simultaneous)", "adversarial", "cooperative", steps},
                       Way{"single, worst-case human (refreshed every 10 iterations)", "single", "worst-case", steps / 2}}) {
    std::vector<double> rates;
    for (int rep = 0; rep < 3; ++rep) {
      TrainConfig c;
      c.mode = w.mode;
      c.human = w.human;
      c.total_steps = w.steps;
      const fs::path d = scratch("assembly");
      const auto t0 = std::chrono::steady_clock::now();
      const TrainOutcome out = Trainer(c, assembly_task_file(product), d).run();
      rates.push_back(static_cast<double>(out.steps) / seconds_since(t0));
      fs::remove_all(d);
    }
    std::sort(rates.begin(), rates.end());
    std::printf("assembly, 20 operations, %s, 1 thread: %8.0f steps/s with updates (median of 3 runs of %lld; min %.0f, "
                "max %.0f)\n",
                w.name, rates[1], static_cast<long long>(w.steps), rates.front(), rates.back());
  }
  return 0;
}

// Grid game engine throughput on the built-in case study: items_per_second is agent-steps per
// second (one agent's action played and the observations written). Actions are drawn in advance, so the figures measure
// the engine, not a random number generator. Run: make bench
#include <benchmark/benchmark.h>

#include <numeric>
#include <random>
#include <vector>

#include "kinds/grid/grid_game.hpp"
#include "kinds/grid/grid_loader.hpp"
#include "kinds/grid/grid_vec_game.hpp"

namespace rarl {
namespace {

// Uniform random actions: the early-training mix of moves, waits, illegal moves and collisions.
std::vector<GridAction> random_actions(size_t n) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> pick(0, kGridActions - 1);
  std::vector<GridAction> actions(n);
  for (auto& a : actions) a = static_cast<GridAction>(pick(rng));
  return actions;
}

constexpr size_t kTable = size_t{1} << 20;  // a power of two: cheap wrap-around

void BM_GameStep(benchmark::State& state, GridMode mode) {
  const std::vector<GridAction> actions = random_actions(kTable);
  GridGame game(builtin_grid_task(), mode);
  size_t next = 0;
  int64_t agent_steps = 0;
  for (auto _ : state) {
    const GridStepOutcome& out = game.step(actions[next], actions[next + 1]);
    next = (next + 2) & (kTable - 1);
    agent_steps += out.agent[0].acted + out.agent[1].acted;
    if (game.over()) game.reset();
    benchmark::DoNotOptimize(game.observation(Agent::robot).data());
  }
  state.SetItemsProcessed(agent_steps);
}

void BM_VecGameStep(benchmark::State& state, GridMode mode) {
  const int num_games = static_cast<int>(state.range(0));
  GridVecGame batch(builtin_grid_task(), mode, num_games);
  const size_t per_step = static_cast<size_t>(num_games) * batch.num_agents();
  // Action indices, as the learner gives them; a table of the same bytes as the game's, so that
  // both read their actions from the same cache level.
  constexpr size_t kIndices = kTable / sizeof(int32_t);
  std::vector<int32_t> actions;
  for (GridAction a : random_actions(kIndices + per_step)) actions.push_back(static_cast<int32_t>(a));
  size_t next = 0;
  int64_t agent_steps = 0;
  for (auto _ : state) {
    batch.step(std::span<const int32_t>(actions.data() + next, per_step));
    next = (next + per_step) & (kIndices - 1);
    const auto acted = batch.acted();
    agent_steps += std::accumulate(acted.begin(), acted.end(), int64_t{0});
    benchmark::DoNotOptimize(batch.observations().data());
  }
  state.SetItemsProcessed(agent_steps);
}

BENCHMARK_CAPTURE(BM_GameStep, multi, GridMode::multi);
BENCHMARK_CAPTURE(BM_GameStep, single, GridMode::single);
BENCHMARK_CAPTURE(BM_VecGameStep, multi, GridMode::multi)->Arg(1)->Arg(16)->Arg(256)->Arg(4096);
BENCHMARK_CAPTURE(BM_VecGameStep, single, GridMode::single)->Arg(16)->Arg(256)->Arg(4096);

}  // namespace
}  // namespace rarl

BENCHMARK_MAIN();

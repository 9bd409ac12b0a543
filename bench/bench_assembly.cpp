// The assembly model's throughput. Run: make bench
//   BM_AssemblyVecGame   the batched game on a 20-operation product, observations and masks
//                        written; items_per_second is agent-decisions per second (one agent's
//                        action applied). Each decision is a random legal action read from the
//                        mask (a few random probes, then the first legal one): the engine's
//                        cost, plus a few loads.
//   BM_RobustSolve       T_rob(1, 2) of a 21-operation product by the exact programme (Scholl's
//                        MITCHELL has 21 tasks and order strength 0.71); counters: states and
//                        states per second.
//   BM_RobustThreshold   the same T_rob by threshold search between T_nom and the critical-path
//                        rule's worst case (the root value alone); counters: states.
//   BM_ImportAndBounds   a 297-operation graph (the size of Scholl's largest, SCHOLL) read from
//                        .IN2 text and given its nominal bounds and list schedule.
#include <benchmark/benchmark.h>

#include <numeric>
#include <random>
#include <vector>

#include <fmt/format.h>

#include "kinds/assembly/assembly_vec_game.hpp"
#include "kinds/assembly/product_import.hpp"
#include "kinds/assembly/solve/baselines.hpp"
#include "kinds/assembly/solve/bounds.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"

namespace rarl {
namespace {

AssemblyTask product(int ops, double order_strength, int max_time, uint64_t seed, HumanBudget budget = {1, 2}) {
  AgentAssignment who;
  who.human = budget;
  return to_assembly(generate_product({ops, order_strength, 1, max_time, seed}), who);
}

void BM_AssemblyVecGame(benchmark::State& state) {
  const int games = static_cast<int>(state.range(0));
  AssemblyVecGame batch(product(20, 0.5, 10, 1), games);
  const int A = batch.num_actions(), slots = games * kNumAgents;
  std::vector<int32_t> actions(slots, 0);
  std::vector<uint64_t> random(1 << 16);
  std::mt19937_64 rng(5);
  for (auto& r : random) r = rng();
  size_t next = 0;
  int64_t decisions = 0;
  for (auto _ : state) {
    const auto masks = batch.action_masks();
    const auto deciding = batch.deciding();
    for (int k = 0; k < slots; ++k) {
      actions[k] = 0;
      if (!deciding[k]) continue;
      const uint8_t* m = &masks[static_cast<size_t>(k) * A];
      uint64_t r = random[next++ & 0xFFFF];
      int pick = -1;
      for (int probe = 0; probe < 4 && pick < 0; ++probe, r >>= 16)
        if (m[r % A]) pick = static_cast<int>(r % A);
      if (pick < 0) pick = static_cast<int>(std::find(m, m + A, uint8_t{1}) - m);
      actions[k] = pick;
    }
    batch.step(actions);
    const auto acted = batch.acted();
    decisions += std::accumulate(acted.begin(), acted.end(), int64_t{0});
    benchmark::DoNotOptimize(batch.observations().data());
  }
  state.SetItemsProcessed(decisions);
}
BENCHMARK(BM_AssemblyVecGame)->Arg(16)->Arg(256)->Arg(4096);

void BM_RobustSolve(benchmark::State& state) {
  const AssemblyTask task = product(21, 0.71, 13, static_cast<uint64_t>(state.range(0)));
  int64_t states = 0;
  int value = 0;
  for (auto _ : state) {
    SolveRequest r;
    r.budget = {1, 2};
    const SolveResult res = ExactSolver(task, r).solve();
    states = res.states;
    value = res.value;
  }
  state.counters["states"] = static_cast<double>(states);
  state.counters["states_per_second"] = benchmark::Counter(static_cast<double>(states), benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(fmt::format("T_rob(1,2) = {}", value));
}
BENCHMARK(BM_RobustSolve)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_RobustThreshold(benchmark::State& state) {
  const AssemblyTask task = product(21, 0.71, 13, static_cast<uint64_t>(state.range(0)));
  SolveRequest nominal, worst;
  nominal.objective = Objective::nominal;
  const int t_nom = ExactSolver(task, nominal).solve().value;
  const PriorityRule rule = critical_path_rule(task);
  worst.objective = Objective::worst_case;
  worst.budget = {1, 2};
  worst.robot = &rule;
  const int upper = ExactSolver(task, worst).solve().value;
  int64_t states = 0;
  int value = 0;
  for (auto _ : state) {
    SolveRequest r;
    r.budget = {1, 2};
    const SolveResult res = ExactSolver(task, r).root_value_between(t_nom, upper);
    states = res.states;
    value = res.value;
  }
  state.counters["states"] = static_cast<double>(states);
  state.SetLabel(fmt::format("T_rob(1,2) = {} in [{}, {}]", value, t_nom, upper));
}
BENCHMARK(BM_RobustThreshold)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// A 297-operation product as the text of an .IN2 file, CRLF and all.
std::string in2_text(int ops) {
  const PrecedenceGraph g = generate_product({ops, 0.58, 1, 100, 11});
  std::string text = std::to_string(ops) + "\r\n";
  for (int t : g.times) text += std::to_string(t) + "\r\n";
  for (const auto& [a, b] : g.arcs) text += std::to_string(a + 1) + "," + std::to_string(b + 1) + "\r\n";
  return text + "-1,-1\r\n";
}

void BM_ImportAndBounds(benchmark::State& state) {
  const std::string text = in2_text(static_cast<int>(state.range(0)));
  int lower = 0, upper = 0;
  for (auto _ : state) {
    const AssemblyTask t = to_assembly(read_in2(text, "SCHOLL-sized.IN2"), {});
    const NominalBounds b = nominal_bounds(t);
    lower = b.lower;
    upper = b.upper();
  }
  state.SetLabel(fmt::format("T_nom in [{}, {}]", lower, upper));
}
BENCHMARK(BM_ImportAndBounds)->Arg(297)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rarl

BENCHMARK_MAIN();

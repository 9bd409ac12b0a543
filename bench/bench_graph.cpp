// One decision of the graph policy (train.network: graph) on generated products of 50, 150 and
// 300 operations, one thread: a fresh, untrained network asked for the robot's move at the
// first robot decision of an episode, as the service and eval ask it (Policy::decide, one
// observation). Prints the median time per decision over 9 batches of 100 decisions.
// Then the worst case of the same kind of network (its greedy policy) on generated products of
// 10 and 14 operations (K = 1, D = 3), as the worst-case human of training computes it: asking
// the network one state at a time, and in batches (SolveRequest::policies); medians of 3.
// Run: make bench (or build/release/bench/bench_graph [--hidden N], the network's width,
// train.hidden: 64 unless given).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <vector>

#include "kinds/assembly/assembly_eval.hpp"
#include "kinds/assembly/assembly_game.hpp"
#include "kinds/assembly/assembly_kind.hpp"
#include "kinds/assembly/product_import.hpp"
#include "rl/learner.hpp"

using namespace rarl;

namespace {

double median_of_3(const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < 3; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[1];
}

void worst_cases(const TrainConfig& c) {
  std::printf("graph policy's worst case (K = 1, D = 3), one state at a time against batched, median of 3\n");
  for (int ops : {10, 14}) {
    GeneratorSettings g;
    g.ops = ops;
    g.order_strength = 0.4;
    g.seed = 2;
    AgentAssignment who;
    who.human = {1, 3};
    const TaskFile task = assembly_task_file(to_assembly(generate_product(g), who));
    auto learner = make_learner(c, assembly_kind().network_input(task, c), assembly_kind().num_actions(task));
    const ObservedPolicy one = learned_policy(*learner);
    const ObservedPolicies batched = learned_policies(*learner);
    SolveResult result;
    const auto solve = [&](bool in_batches) {
      SolveRequest r;
      r.objective = Objective::worst_case;
      r.budget = who.human;
      r.policy = &one;
      if (in_batches) r.policies = &batched;
      result = ExactSolver(task.as<AssemblyTask>(), r).solve();
    };
    const double single = median_of_3([&] { solve(false); });
    const SolveResult first = result;
    const double batch = median_of_3([&] { solve(true); });
    std::printf("  %3d operations: %8.3f s one at a time, %8.3f s in batches (%.1fx), %lld states, T_worst %d and %d\n", ops,
                single, batch, single / batch, static_cast<long long>(result.states), first.value, result.value);
  }
}

}  // namespace

int main(int argc, char** argv) {
  TrainConfig c;
  c.network = "graph";
  if (argc == 3 && std::strcmp(argv[1], "--hidden") == 0 && std::atoi(argv[2]) > 0) c.hidden = std::atoi(argv[2]);
  else if (argc != 1) {
    std::fprintf(stderr, "usage: bench_graph [--hidden N]\n");
    return 2;
  }
  std::printf("graph policy (hidden %d), one decision (Policy::decide), one thread, median of 9 x 100\n", c.hidden);
  for (int ops : {50, 150, 300}) {
    GeneratorSettings g;
    g.ops = ops;
    g.order_strength = 0.4;
    g.seed = 1;
    AgentAssignment who;
    const TaskFile task = assembly_task_file(to_assembly(generate_product(g), who));
    auto learner = make_learner(c, assembly_kind().network_input(task, c), assembly_kind().num_actions(task));
    AssemblyGame game(task.as<AssemblyTask>());
    while (!game.decides(Agent::robot)) game.step({}, {Verb::start, game.task().topological_order().front()});
    std::vector<double> batches;
    for (int b = 0; b < 9; ++b) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < 100; ++i) learner->decide(game.observation(Agent::robot), game.mask(Agent::robot));
      batches.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 100);
    }
    std::nth_element(batches.begin(), batches.begin() + 4, batches.end());
    std::printf("  %3d operations: %7.1f us per decision\n", ops, batches[4] * 1e6);
  }
  worst_cases(c);
}

// How T_nom of larger products is found: for generated products of 20 to 150 operations and
// order strengths from 0.2 to 0.8 (the range of Scholl's graphs), the share closed by the bounds
// alone, by the exact programme and by the MILP, the gap left, and the time. Two settings: the
// model's reference one (every operation open to both agents, the robot's time the task time)
// and a cell with unrelated agents (the robot 1.5 times slower, 10% of the operations only the
// human's, 10% only the robot's).
// Run: make bench (or build/release/bench/bench_nominal [MILP_SECONDS]). Given task files
// instead (bench_nominal FILE.yaml...), it prints each one's bounds, method and time.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <string>

#include "kinds/assembly/assembly_loader.hpp"
#include "kinds/assembly/product_import.hpp"
#include "kinds/assembly/solve/bounds.hpp"
#include "kinds/assembly/solve/values.hpp"

namespace {

// How each given product's T_nom is found, with the bounds at the root.
void report_files(int argc, char** argv) {
  using namespace rarl;
  std::printf("%-28s %4s %8s %8s %8s %8s %8s %9s %9s  %s\n", "file", "ops", "path", "load", "energy", "lower", "upper",
              "bounds s", "seconds", "method");
  for (int i = 1; i < argc; ++i) {
    const AssemblyTask t = load_assembly_file(argv[i]);
    auto begin = std::chrono::steady_clock::now();
    const NominalBounds b = nominal_bounds(t);
    const double bounds_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    Schedule plan;
    begin = std::chrono::steady_clock::now();
    const ValueBounds v = nominal_makespan(t, ValueOptions{}, plan);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    std::printf("%-28s %4d %8d %8d %8d %8d %8d %9.3f %9.3f  %s\n", argv[i], t.size(), b.critical_path, b.load, b.energetic,
                v.lower, *v.upper, bounds_seconds, s, v.method.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rarl;
  if (argc > 1 && std::string(argv[1]).ends_with(".yaml")) {
    report_files(argc, argv);
    return 0;
  }
  const double milp_seconds = argc > 1 ? std::atof(argv[1]) : 10;
  for (const bool unrelated : {false, true}) {
  AgentAssignment who;
  if (unrelated) who.robot_factor = 1.5, who.human_only = 0.1, who.robot_only = 0.1;
  std::printf("\n%s\n", unrelated ? "unrelated agents: robot factor 1.5, 10% human-only, 10% robot-only"
                                    : "reference setting: every operation open to both, robot time = task time");
  std::printf("%5s %5s %5s  %-12s %8s %8s %7s %9s\n", "ops", "OS", "seed", "closed by", "lower", "upper", "gap", "seconds");
  int total = 0, exact = 0;
  double worst_seconds = 0;
  // The unrelated cell is the harder case: fewer of them, so that the sweep stays in minutes.
  const std::vector<int> sizes = unrelated ? std::vector<int>{20, 50, 150} : std::vector<int>{20, 50, 100, 150};
  const std::vector<double> strengths = unrelated ? std::vector<double>{0.3, 0.7} : std::vector<double>{0.2, 0.4, 0.6, 0.8};
  const uint64_t seeds = unrelated ? 2 : 3;
  for (int ops : sizes)
    for (double os : strengths)
      for (uint64_t seed = 1; seed <= seeds; ++seed) {
        const AssemblyTask t = to_assembly(generate_product({ops, os, 1, 20, seed}), who);
        ValueOptions o;
        o.max_states = 2'000'000;
        o.milp_seconds = milp_seconds;
        Schedule plan;
        const auto begin = std::chrono::steady_clock::now();
        const ValueBounds v = nominal_makespan(t, o, plan);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
        const char* how = !v.exact() ? "(gap)" : v.method.rfind("bounds meet", 0) == 0 ? "bounds" : v.method.rfind("dynamic", 0) == 0 ? "DP"
                          : v.method.rfind("branch", 0) == 0 ? "B&B" : "MILP";
        std::printf("%5d %5.1f %5llu  %-12s %8d %8d %6.1f%% %9.3f\n", ops, os, static_cast<unsigned long long>(seed), how, v.lower,
                    *v.upper, 100.0 * (*v.upper - v.lower) / *v.upper, s);
        ++total;
        exact += v.exact();
        worst_seconds = std::max(worst_seconds, s);
      }
  std::printf("exact: %d of %d products; slowest: %.2f s (MILP time limit %g s)\n", exact, total, worst_seconds, milp_seconds);
  }
}

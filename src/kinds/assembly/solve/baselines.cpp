#include "kinds/assembly/solve/baselines.hpp"

#include <algorithm>
#include <numeric>

#include "kinds/assembly/solve/plan.hpp"

namespace rarl {

// Ranks 0..n-1 from a sort key (smaller first), ties in list order.
static PriorityRule rank_by(const std::vector<long long>& key) {
  std::vector<int> order(key.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  PriorityRule rule;
  rule.rank.assign(key.size(), 0);
  for (size_t r = 0; r < order.size(); ++r) rule.rank[order[r]] = static_cast<int>(r);
  return rule;
}

PriorityRule critical_path_rule(const AssemblyTask& task) { return {critical_path_ranks(task)}; }

PriorityRule plan_rule(const AssemblyTask& task, const Schedule& plan) {
  std::vector<long long> key(task.size(), INT64_MAX);
  for (const auto& w : plan.work)
    if (w.op >= 0 && (w.work == Work::start || w.work == Work::mistake)) key[w.op] = std::min<long long>(key[w.op], w.start);
  return rank_by(key);
}

PriorityRule cooperative_human_rule(const AssemblyTask& task) { return critical_path_rule(task); }

int cooperative_makespan(const AssemblyTask& task, const PriorityRule& robot) {
  const PlayedEpisode e = play(planning_task(task), rule_chooser(robot, Agent::robot),
                               rule_chooser(cooperative_human_rule(task), Agent::human));
  return e.end.t;
}

}  // namespace rarl

#include "kinds/assembly/assembly_graph_input.hpp"

#include <algorithm>

#include "kinds/assembly/assembly_action.hpp"
#include "kinds/assembly/assembly_layout.hpp"

namespace rarl {

namespace {

GraphProduct product_of(const AssemblyTask& task, int rows) {
  const int n = task.size();
  const std::vector<OpIndex> order = task.topological_order();
  std::vector<std::vector<OpIndex>> succ(n);
  GraphProduct g;
  g.nodes = n;
  for (OpIndex x = 0; x < n; ++x)
    for (OpIndex p : task.op(x).after) {
      succ[p].push_back(x);
      g.from.push_back(p);
      g.to.push_back(x);
    }
  std::vector<double> head(n, 0);
  double total = 0;
  for (OpIndex x : order) {
    for (OpIndex p : task.op(x).after) head[x] = std::max(head[x], head[p] + task.op(p).min_duration());
    total += task.op(x).min_duration();
  }
  const std::vector<int> tail = tail_lengths(task);
  const double path = critical_path(task);  // the observations' unit too (AssemblyLayout::critical_path)
  total = std::max(1.0, total);
  // Descendants as bit sets, from the last operation back: each operation's is its successors' union.
  std::vector<std::vector<bool>> below(n, std::vector<bool>(n, false));
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    for (OpIndex s : succ[*it]) {
      below[*it][s] = true;
      for (int y = 0; y < n; ++y)
        if (below[s][y]) below[*it][y] = true;
    }
  g.statics.assign(static_cast<size_t>(rows) * kStaticOpFeatures, 0.0f);
  for (OpIndex x = 0; x < n; ++x) {
    const Operation& op = task.op(x);
    float* f = &g.statics[static_cast<size_t>(x) * kStaticOpFeatures];
    for (Agent a : kAgents) {
      const bool can = op.can(a);
      const int i = index_of(a);
      f[kStaticRobotTime + i] = can ? static_cast<float>(op.duration[a] / path) : 0.0f;
      f[kStaticRobotRework + i] = can ? static_cast<float>(op.rework_time(a) / path) : 0.0f;
      f[kStaticRobotCan + i] = can ? 1.0f : 0.0f;
    }
    f[kStaticTail] = static_cast<float>(tail[x] / path);
    f[kStaticHead] = static_cast<float>(head[x] / path);
    double next = 0, all = 0;
    for (OpIndex s : succ[x]) next += task.op(s).min_duration();
    for (int y = 0; y < n; ++y)
      if (below[x][y]) all += task.op(y).min_duration();
    f[kStaticSuccessorWork] = static_cast<float>(next / total);
    f[kStaticDescendantWork] = static_cast<float>(all / total);
  }
  return g;
}

}  // namespace

GraphInput assembly_graph_input(const std::vector<const AssemblyTask*>& products) {
  GraphInput g;
  for (const AssemblyTask* t : products) g.nodes = std::max(g.nodes, t->size());
  g.node_features = kOpFeatures;
  g.global_features = kGlobalFeatures;
  g.static_features = kStaticOpFeatures;
  g.global_actions = kGlobalActions;
  g.actions_per_node = 3;  // start, rework, hold
  for (const AssemblyTask* t : products) g.products.push_back(product_of(*t, g.nodes));
  return g;
}

GraphInput assembly_graph_input(const AssemblyTask& task) { return assembly_graph_input(std::vector{&task}); }

}  // namespace rarl

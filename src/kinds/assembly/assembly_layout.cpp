#include "kinds/assembly/assembly_layout.hpp"

#include <stdexcept>

namespace rarl {

std::string_view name_of(OpStatus s) {
  switch (s) {
    case OpStatus::todo: return "todo";
    case OpStatus::active: return "active";
    case OpStatus::done: return "done";
    case OpStatus::defective: return "defective";
    case OpStatus::reworking: return "reworking";
  }
  return "?";
}

AssemblyLayout::AssemblyLayout(const AssemblyTask& t)
    : task(t),
      n(t.size()),
      num_actions(num_assembly_actions(t.size())),
      obs_size(assembly_observation_size(t.size())),
      duration(static_cast<size_t>(kNumAgents) * t.size(), 0),
      rework(static_cast<size_t>(kNumAgents) * t.size(), 0),
      succ_begin(t.size() + 1, 0),
      pred_count(t.size(), 0) {
  if (n < 1 || n > kMaxOperations) throw std::invalid_argument("an assembly needs 1 to 1000 operations");
  for (int x = 0; x < n; ++x) {
    const Operation& op = t.op(x);
    for (Agent a : kAgents) {
      duration[index_of(a) * n + x] = op.duration[a];
      rework[index_of(a) * n + x] = op.can(a) ? op.rework_time(a) : 0;
    }
    pred_count[x] = static_cast<int16_t>(op.after.size());
    for (OpIndex p : op.after) ++succ_begin[p + 1];
  }
  critical_path = static_cast<float>(rarl::critical_path(t));
  for (int length : tail_lengths(t)) tail.push_back(length);
  for (int x = 0; x < n; ++x) succ_begin[x + 1] += succ_begin[x];
  succ.resize(succ_begin[n]);
  std::vector<int32_t> fill(succ_begin.begin(), succ_begin.end() - 1);
  for (int x = 0; x < n; ++x)
    for (OpIndex p : t.op(x).after) succ[fill[p]++] = x;
}

}  // namespace rarl

#include "kinds/assembly/assembly_task.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace rarl {

int Operation::min_duration() const {
  if (!can(Agent::robot)) return duration.human;
  if (!can(Agent::human)) return duration.robot;
  return std::min(duration.robot, duration.human);
}

OpIndex AssemblyTask::find(std::string_view id) const {
  for (int i = 0; i < size(); ++i)
    if (operations[i].id == id) return i;
  return -1;
}

std::vector<std::vector<OpIndex>> AssemblyTask::successors() const {
  std::vector<std::vector<OpIndex>> out(operations.size());
  for (int i = 0; i < size(); ++i)
    for (OpIndex p : operations[i].after) out[p].push_back(i);
  return out;
}

std::vector<OpIndex> AssemblyTask::topological_order() const {
  // Kahn's algorithm, smallest index first among the ready ones, so the order is reproducible.
  const auto succ = successors();
  std::vector<int> missing(operations.size());
  std::vector<OpIndex> ready, order;
  for (int i = 0; i < size(); ++i)
    if ((missing[i] = static_cast<int>(operations[i].after.size())) == 0) ready.push_back(i);
  std::make_heap(ready.begin(), ready.end(), std::greater<>());
  while (!ready.empty()) {
    std::pop_heap(ready.begin(), ready.end(), std::greater<>());
    const OpIndex x = ready.back();
    ready.pop_back();
    order.push_back(x);
    for (OpIndex s : succ[x])
      if (--missing[s] == 0) {
        ready.push_back(s);
        std::push_heap(ready.begin(), ready.end(), std::greater<>());
      }
  }
  return order;
}

int AssemblyTask::count_only(Agent a) const {
  return static_cast<int>(std::count_if(operations.begin(), operations.end(),
                                        [a](const Operation& o) { return o.can(a) && !o.can(other(a)); }));
}

double order_strength(const AssemblyTask& task) {
  const int n = task.size();
  if (n < 2) return 0;
  // Reachability as bitsets, filled in reverse topological order: succ_closure[x] = succ ∪ theirs.
  const int words = (n + 63) / 64;
  std::vector<uint64_t> below(static_cast<size_t>(n) * words, 0);
  const auto succ = task.successors();
  const auto order = task.topological_order();
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    uint64_t* row = &below[static_cast<size_t>(*it) * words];
    for (OpIndex s : succ[*it]) {
      row[s / 64] |= uint64_t{1} << (s % 64);
      const uint64_t* theirs = &below[static_cast<size_t>(s) * words];
      for (int w = 0; w < words; ++w) row[w] |= theirs[w];
    }
  }
  int64_t ordered = 0;
  for (uint64_t w : below) ordered += __builtin_popcountll(w);
  return static_cast<double>(ordered) / (static_cast<double>(n) * (n - 1) / 2);
}

std::vector<int> tail_lengths(const AssemblyTask& task) {
  const auto succ = task.successors();
  const auto order = task.topological_order();
  std::vector<int> tail(task.size(), 0);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    int longest = 0;
    for (OpIndex s : succ[*it]) longest = std::max(longest, tail[s]);
    tail[*it] = task.op(*it).min_duration() + longest;
  }
  return tail;
}

int critical_path(const AssemblyTask& task) {
  const std::vector<int> tail = tail_lengths(task);
  return std::max(1, *std::max_element(tail.begin(), tail.end()));
}

std::vector<int> critical_path_ranks(const AssemblyTask& task) {
  const std::vector<int> tail = tail_lengths(task);
  std::vector<int> order(tail.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return tail[a] > tail[b]; });
  std::vector<int> rank(tail.size());
  for (size_t r = 0; r < order.size(); ++r) rank[order[r]] = static_cast<int>(r);
  return rank;
}

}  // namespace rarl

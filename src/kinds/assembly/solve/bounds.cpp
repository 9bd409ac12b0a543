#include "kinds/assembly/solve/bounds.hpp"

#include <algorithm>
#include <climits>
#include <numeric>

#include "kinds/assembly/solve/baselines.hpp"
#include "util/random.hpp"

namespace rarl {
namespace {

std::vector<int> min_durations(const AssemblyTask& t) {
  std::vector<int> p(t.size());
  for (int x = 0; x < t.size(); ++x) p[x] = t.op(x).min_duration();
  return p;
}

// Earliest starts with every operation at its faster agent's duration.
std::vector<int> heads(const AssemblyTask& t, const std::vector<int>& p) {
  std::vector<int> r(t.size(), 0);
  for (OpIndex x : t.topological_order())
    for (OpIndex q : t.op(x).after) r[x] = std::max(r[x], r[q] + p[q]);
  return r;
}

// Can both agents do all the work by T under the best fractional assignment? The robot takes
// the operations it is relatively fastest at first (a fractional knapsack).
bool load_fits(const AssemblyTask& t, long long T) {
  long long robot = 0, human = 0;
  struct Flexible {
    int r, h;
  };
  std::vector<Flexible> flex;
  for (const auto& op : t.operations) {
    if (!op.can(Agent::human)) robot += op.duration.robot;
    else if (!op.can(Agent::robot)) human += op.duration.human;
    else flex.push_back({op.duration.robot, op.duration.human});
  }
  if (robot > T || human > T) return false;
  std::sort(flex.begin(), flex.end(), [](const Flexible& a, const Flexible& b) {
    return static_cast<long long>(a.r) * b.h < static_cast<long long>(b.r) * a.h;
  });
  double capacity = static_cast<double>(T - robot), left_for_human = static_cast<double>(human);
  for (const auto& f : flex) {
    const double share = std::clamp(capacity / f.r, 0.0, 1.0);
    capacity -= share * f.r;
    left_for_human += (1 - share) * f.h;
  }
  return left_for_human <= static_cast<double>(T) + 1e-9;
}

// More list schedules while a gap between the bounds is open: a few before the branch and bound
// (on 297 operations 20,000 of them took 0.6-0.8 s where the search closes the gap from the
// first thousand's best in a fraction of that), the rest (kMoreOrders) only if it does not.
constexpr int kFirstOrders = 1000;
constexpr int kSplitOrders = 2000;  // with the best load split's agents, while it is still open

// Energetic reasoning at makespan T: in every window [a, b) between an earliest start and a
// latest end, the parts of operations that cannot lie outside it must fit in the agents' time
// (both agents for all work, one agent for the work only it can do).

bool energy_fits(const AssemblyTask& t, const std::vector<int>& p, const std::vector<int>& r, const std::vector<int>& tail,
                 int T) {
  const int n = t.size();
  std::vector<int> d(n);
  for (int x = 0; x < n; ++x) {
    d[x] = T - (tail[x] - p[x]);
    if (r[x] + p[x] > d[x]) return false;
  }
  std::vector<int> starts(r), ends(d);
  std::sort(starts.begin(), starts.end());
  starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  std::vector<char> only(n, 0);
  for (int x = 0; x < n; ++x) only[x] = !t.op(x).can(Agent::human) ? 'r' : !t.op(x).can(Agent::robot) ? 'h' : 0;
  for (int a : starts)
    for (int b : ends) {
      if (b <= a) continue;
      long long all = 0, robot = 0, human = 0;
      const int width = b - a;
      for (int x = 0; x < n; ++x) {
        const int part = std::max(0, std::min({p[x], width, r[x] + p[x] - a, b - (d[x] - p[x])}));
        all += part;
        if (only[x] == 'r') robot += part;
        if (only[x] == 'h') human += part;
      }
      if (all > 2LL * width || robot > width || human > width) return false;
    }
  return true;
}

// Serial list schedules, many of them for one task: the successors and the scratch buffers are
// made once, and each schedule is written into a plan whose buffers are reused.
class SerialScheduler {
 public:
  explicit SerialScheduler(const AssemblyTask& t) : t_(t), succ_(t.successors()) {}

  void run(const std::vector<double>& priority, const std::vector<Agent>* agents, TimedPlan& plan) {
    const int n = t_.size();
    missing_.resize(n);
    finish_.assign(n, 0);
    ready_.clear();
    for (auto& lane : free_) lane.assign(1, {0, INT_MAX});
    plan.schedule.work.clear();
    plan.makespan = 0;
    for (int x = 0; x < n; ++x)
      if ((missing_[x] = static_cast<int>(t_.op(x).after.size())) == 0) ready_.push_back(x);
    // The ready operations as a heap, the highest priority on top (ties: the lowest index).
    const auto lower = [&](int a, int b) { return priority[a] < priority[b] || (priority[a] == priority[b] && a > b); };
    std::make_heap(ready_.begin(), ready_.end(), lower);
    while (!ready_.empty()) {
      std::pop_heap(ready_.begin(), ready_.end(), lower);
      const int x = ready_.back();
      ready_.pop_back();
      int earliest = 0;
      for (OpIndex q : t_.op(x).after) earliest = std::max(earliest, finish_[q]);
      int best_agent = -1, best_start = 0, best_end = INT_MAX;
      for (Agent agent : kAgents) {
        if (!t_.op(x).can(agent) || (agents && (*agents)[x] != agent)) continue;
        const int len = t_.op(x).duration[agent];
        // The first gap that holds `len` from `earliest` on. A lane's gaps are few where its
        // intervals are many (a schedule is mostly packed), so they are what is searched.
        const auto& gaps = free_[index_of(agent)];
        for (auto g = std::partition_point(gaps.begin(), gaps.end(), [&](const auto& gap) { return gap.second <= earliest; });
             g != gaps.end(); ++g) {
          const int s = std::max(earliest, g->first);
          if (s + len > g->second) continue;
          if (s + len < best_end) best_agent = index_of(agent), best_start = s, best_end = s + len;
          break;
        }
      }
      // Split the gap the work goes into.
      auto& gaps = free_[best_agent];
      const auto g = std::partition_point(gaps.begin(), gaps.end(), [&](const auto& gap) { return gap.second <= best_start; });
      const auto [from, to] = *g;
      if (to > best_end) {
        *g = {best_end, to};
        if (best_start > from) gaps.insert(g, {from, best_start});
      } else if (best_start > from) {
        *g = {from, best_start};
      } else {
        gaps.erase(g);
      }
      finish_[x] = best_end;
      plan.schedule.work.push_back({kAgents[best_agent], Work::start, x, best_start, best_end});
      plan.makespan = std::max(plan.makespan, best_end);
      for (OpIndex s : succ_[x])
        if (--missing_[s] == 0) {
          ready_.push_back(s);
          std::push_heap(ready_.begin(), ready_.end(), lower);
        }
    }
    finish_plan(plan);
  }

 private:
  const AssemblyTask& t_;
  std::vector<std::vector<OpIndex>> succ_;
  std::vector<int> missing_, finish_, ready_;
  std::vector<std::pair<int, int>> free_[kNumAgents];  // each agent's free time, sorted gaps [start, end)
};

}  // namespace

void finish_plan(TimedPlan& plan) {
  std::sort(plan.schedule.work.begin(), plan.schedule.work.end(), [](const ScheduledWork& a, const ScheduledWork& b) {
    return a.start < b.start || (a.start == b.start && a.agent < b.agent);
  });
  plan.schedule.complete = true;
  plan.schedule.end_time = plan.makespan;
}

TimedPlan serial_schedule(const AssemblyTask& t, const std::vector<double>& priority, const std::vector<Agent>* agents) {
  TimedPlan plan;
  SerialScheduler(t).run(priority, agents, plan);
  return plan;
}

int critical_path_bound(const AssemblyTask& t) {
  const std::vector<int> tail = tail_lengths(t);
  return *std::max_element(tail.begin(), tail.end());
}

int load_bound(const AssemblyTask& t) {
  long long lo = 0, hi = 0;
  for (const auto& op : t.operations) hi += std::max(op.duration.robot, op.duration.human);
  while (lo < hi) {  // the least whole T that fits
    const long long mid = (lo + hi) / 2;
    if (load_fits(t, mid)) hi = mid;
    else lo = mid + 1;
  }
  return static_cast<int>(lo);
}

LoadSplit best_load_split(const AssemblyTask& t, int cap) {
  // A 0/1 knapsack over the operations either agent can do: least_human[L] is the least human
  // load of an assignment that gives the robot exactly L of them, and took_robot one bit per
  // operation and L, to read the assignment back.
  int robot_only = 0, human_only = 0;
  std::vector<int> flexible;
  for (int x = 0; x < t.size(); ++x) {
    const auto& op = t.op(x);
    if (!op.can(Agent::human)) robot_only += op.duration.robot;
    else if (!op.can(Agent::robot)) human_only += op.duration.human;
    else flexible.push_back(x);
  }
  LoadSplit split;
  const int room = cap - robot_only;  // for the robot's flexible work
  if (room < 0 || static_cast<double>(flexible.size()) * (room + 1) > kLoadSplitCells) return split;
  constexpr int kNone = INT_MAX / 2;
  std::vector<int> least_human(room + 1, kNone);
  least_human[0] = 0;
  std::vector<std::vector<bool>> took_robot(flexible.size(), std::vector<bool>(room + 1, false));
  for (size_t i = 0; i < flexible.size(); ++i) {
    const int r = t.op(flexible[i]).duration.robot, h = t.op(flexible[i]).duration.human;
    for (int L = room; L >= 0; --L) {  // downwards: least_human[L - r] is still the row before
      const int by_human = least_human[L] == kNone ? kNone : least_human[L] + h;
      const int by_robot = L >= r ? least_human[L - r] : kNone;
      took_robot[i][L] = by_robot < by_human;
      least_human[L] = std::min(by_human, by_robot);
    }
  }
  int best_L = -1;
  for (int L = 0; L <= room; ++L)
    if (least_human[L] != kNone) {
      const int makespan = std::max(robot_only + L, human_only + least_human[L]);
      if (best_L < 0 || makespan < split.makespan) best_L = L, split.makespan = makespan;
    }
  if (best_L < 0) return LoadSplit{};
  split.agents.resize(t.size());
  for (int x = 0; x < t.size(); ++x) split.agents[x] = t.op(x).can(Agent::robot) ? Agent::robot : Agent::human;
  for (size_t i = flexible.size(); i-- > 0;) {
    const bool robot = took_robot[i][best_L];
    split.agents[flexible[i]] = robot ? Agent::robot : Agent::human;
    if (robot) best_L -= t.op(flexible[i]).duration.robot;
  }
  return split;
}

int energetic_bound(const AssemblyTask& t, int from, int up_to) {
  const std::vector<int> p = min_durations(t), r = heads(t, p), tail = tail_lengths(t);
  int lo = from, hi = std::max(from, up_to);
  while (lo < hi) {  // feasibility only grows with T, so bisect
    const int mid = lo + (hi - lo) / 2;
    if (energy_fits(t, p, r, tail, mid)) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

TimedPlan list_schedule(const AssemblyTask& t, int orders, uint64_t seed, int target, const std::vector<Agent>* agents) {
  const std::vector<int> tail = tail_lengths(t);
  std::vector<double> best_priority(tail.begin(), tail.end()), priority(best_priority);
  SerialScheduler scheduler(t);
  TimedPlan best, trial;
  scheduler.run(priority, agents, best);
  int longest = 1;
  for (const auto& op : t.operations) longest = std::max(longest, op.min_duration());
  SplitMix64 rng(seed);
  for (int k = 1; k < orders && best.makespan > target; ++k) {
    // Odd tries explore around the critical path, even ones refine the best order found.
    const bool explore = k % 2 == 1;
    const double noise = (explore ? 2.0 : 0.5) * longest * (0.25 + rng.unit());
    for (int x = 0; x < t.size(); ++x) priority[x] = (explore ? tail[x] : best_priority[x]) + (rng.unit() - 0.5) * noise;
    scheduler.run(priority, agents, trial);
    if (trial.makespan < best.makespan) {
      std::swap(best, trial);
      best_priority = priority;
    }
  }
  return best;
}

NominalBounds nominal_bounds(const AssemblyTask& t) {
  NominalBounds b;
  b.critical_path = critical_path_bound(t);
  b.load = load_bound(t);
  b.best = list_schedule(t);
  // The whole assignment's load is at least the fractional one's, often a few units more on
  // products whose times run to thousands, where the fractional bound leaves such gaps open.
  const LoadSplit split = b.closed() ? LoadSplit{} : best_load_split(t, b.upper());
  b.load = std::max(b.load, split.makespan);
  const int simple = std::max(b.critical_path, b.load);
  b.energetic = simple >= b.upper() ? simple : energetic_bound(t, simple, b.upper());
  b.lower = std::max(simple, b.energetic);
  // Most gaps left by the first orders close with more of them; stop as soon as one does.
  if (!b.closed()) {
    TimedPlan more = list_schedule(t, kFirstOrders, 2, b.lower);
    if (more.makespan < b.upper()) b.best = std::move(more);
  }
  // Where the load decides, a schedule of the best split's agents often reaches it.
  if (!b.closed() && !split.agents.empty()) {
    TimedPlan assigned = list_schedule(t, kSplitOrders, 3, b.lower, &split.agents);
    if (assigned.makespan < b.upper()) b.best = std::move(assigned);
  }
  return b;
}

}  // namespace rarl

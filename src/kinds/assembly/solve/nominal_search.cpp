#include "kinds/assembly/solve/nominal_search.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <unordered_set>
#include <vector>

namespace rarl {
namespace {

using Clock = std::chrono::steady_clock;

struct Stop {};    // the node or time limit: unwinds the search
struct Proven {};  // a schedule reached the known lower bound

class Search {
 public:
  Search(const AssemblyTask& t, const TimedPlan& start, int lower, int64_t max_nodes, double max_seconds)
      : t_(t), n_(t.size()), lower_(lower), succ_(t.successors()), order_(t.topological_order()), tail_(tail_lengths(t)),
        max_nodes_(max_nodes), deadline_(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                           std::chrono::duration<double>(max_seconds))) {
    best_ = start;
    for (int x = 0; x < n_; ++x) {
      const Operation& op = t.op(x);
      minp_.push_back(op.min_duration());
      missing_.push_back(static_cast<int>(op.after.size()));
      for (Agent a : kAgents) dur_[index_of(a)].push_back(op.can(a) ? op.duration[a] : -1);
      if (!op.can(Agent::human)) only_[0] += op.duration.robot;
      else if (!op.can(Agent::robot)) only_[1] += op.duration.human;
    }
    for (int x = 0; x < n_; ++x)
      if (dur_[0][x] >= 0 && dur_[1][x] >= 0) by_robot_advantage_.push_back(x);
    std::sort(by_robot_advantage_.begin(), by_robot_advantage_.end(), [&](int a, int b) {
      return static_cast<long long>(dur_[0][a]) * dur_[1][b] < static_cast<long long>(dur_[0][b]) * dur_[1][a];
    });
    finish_.assign(n_, -1);
    est_.assign(n_, 0);
    agent_of_.assign(n_, -1);
    start_of_.assign(n_, 0);
    for (int x = 0; x < n_; ++x)
      if (missing_[x] == 0) ready_.push_back(x);
    children_.resize(n_);
  }

  bool run(bool probe) {
    if (best_.makespan <= lower_) return true;
    try {
      // First the schedules that leave the children's order (earliest start first) at few
      // places (limited discrepancy search): where the lower bound is the optimum, one of them
      // often reaches it long before the full search would. Only schedules come of it, and its
      // nodes are capped (the more operations, the dearer a probe); the full search then
      // proves what it does not.
      lds_nodes_left_ = probe ? kDiscrepancyNodes / std::max(1, n_) : 0;
      for (discrepancies_ = 0; discrepancies_ <= kMostDiscrepancies && lds_nodes_left_ > 0; ++discrepancies_) {
        seen_.clear();
        dfs(0, -1);
      }
      discrepancies_ = kNoDiscrepancyLimit;
      seen_.clear();
      dfs(0, -1);
    } catch (const Proven&) {
    } catch (const Stop&) {
      return false;
    }
    return true;
  }
  const TimedPlan& best() const { return best_; }
  int64_t nodes() const { return nodes_; }

 private:
  // The least makespan any completion of this node can have.
  int bound(int t_last) {
    int lb = 0;
    for (int x : order_) {
      if (finish_[x] >= 0) continue;
      int e = t_last;
      for (OpIndex p : t_.op(x).after) e = std::max(e, finish_[p] >= 0 ? finish_[p] : est_[p] + minp_[p]);
      int agent_free = INT_MAX;  // the earliest an agent able to do x is free
      for (int a = 0; a < kNumAgents; ++a)
        if (dur_[a][x] >= 0) agent_free = std::min(agent_free, std::max(free_[a], t_last));
      est_[x] = std::max(e, agent_free);
      lb = std::max(lb, est_[x] + tail_[x]);
    }
    return std::max(lb, load_bound(t_last));
  }

  // Load: each agent is busy until it is free (and until the last start), then the work left
  // must fit under the best fractional assignment: every operation either agent can do starts
  // on the human, and moves to the robot in order of the robot's relative speed until the two
  // agents' loads cross.
  int load_bound(int t_last) const {
    double robot = std::max(free_[0], t_last) + static_cast<double>(only_[0]);
    double human = std::max(free_[1], t_last) + static_cast<double>(only_[1]);
    for (int x : by_robot_advantage_)
      if (finish_[x] < 0) human += dur_[1][x];
    if (robot < human)
      for (int x : by_robot_advantage_) {
        if (finish_[x] >= 0) continue;
        const double r = dur_[0][x], h = dur_[1][x];
        if (robot + r <= human - h) {
          robot += r, human -= h;
          continue;
        }
        human = robot = robot + r * (human - robot) / (r + h);  // the loads meet part-way through x
        break;
      }
    return static_cast<int>(std::ceil(std::max(robot, human) - 1e-6));
  }

  // A hash of everything the rest of the search depends on: which operations are placed, when
  // the placed ones that still have unplaced successors end, the latest end of the others, when
  // each agent is free, and the last start (the order rule). Two 64-bit halves: a collision would need both to agree.
  std::pair<uint64_t, uint64_t> key(int t_last, int last_agent) const {
    uint64_t a = 0x9E3779B97F4A7C15ull, b = 0xC2B2AE3D27D4EB4Full;
    auto mix = [&](uint64_t v) {
      a = (a ^ v) * 0xBF58476D1CE4E5B9ull;
      a ^= a >> 31;
      b = (b + v) * 0x94D049BB133111EBull;
      b ^= b >> 29;
    };
    int ended = 0;  // the latest end among the others: part of the makespan
    for (int x = 0; x < n_; ++x) {
      if (finish_[x] < 0) continue;
      bool matters = false;
      for (OpIndex s : succ_[x]) matters |= finish_[s] < 0;
      if (!matters) ended = std::max(ended, finish_[x]);
      mix(static_cast<uint64_t>(x) << 32 | static_cast<uint32_t>(matters ? finish_[x] : -1));
    }
    mix(static_cast<uint64_t>(ended));
    mix(static_cast<uint64_t>(free_[0]) << 32 | static_cast<uint32_t>(free_[1]));
    mix(static_cast<uint64_t>(t_last) << 8 | static_cast<uint64_t>(last_agent + 1));
    return {a, b};
  }

  struct PairHash {
    size_t operator()(const std::pair<uint64_t, uint64_t>& k) const { return k.first ^ (k.second * 31); }
  };

  void dfs(int t_last, int last_agent) {
    if (++nodes_ > max_nodes_ || ((nodes_ & 1023) == 0 && Clock::now() > deadline_)) throw Stop{};
    const bool limited = discrepancies_ != kNoDiscrepancyLimit;
    if (limited && --lds_nodes_left_ < 0) return;  // (every caller unwinds as the probe ends)
    if (placed_ == n_) {
      const int makespan = std::max(free_[0], free_[1]);  // each agent's last operation ends last
      if (makespan < best_.makespan) record(makespan);
      if (best_.makespan <= lower_) throw Proven{};  // nothing can be shorter
      return;
    }
    if (bound(t_last) >= best_.makespan) return;
    if (seen_.size() < kMaxSeen && !seen_.insert(key(t_last, last_agent)).second) return;

    std::vector<Child>& children = children_[placed_];  // this depth's buffer, kept across nodes
    children.clear();
    for (int x : ready_) {
      int e = 0;
      for (OpIndex p : t_.op(x).after) e = std::max(e, finish_[p]);
      for (int a = 0; a < kNumAgents; ++a) {
        if (dur_[a][x] < 0) continue;
        int s = std::max({e, free_[a], t_last});
        if (s == t_last && a < last_agent) ++s;  // (start, agent) never goes down
        children.push_back({x, a, s});
      }
    }
    // A child that starts x at s is dominated when another operation could be done entirely
    // before s: later operations all start at s or after, so that gap would stay empty, and
    // doing the other one in it first is never worse.
    int first_end = INT_MAX, first_op = -1, second_end = INT_MAX;  // the earliest ends, of two operations
    for (const Child& c : children) {
      const int end = c.s + dur_[c.a][c.x];
      if (c.x == first_op) first_end = std::min(first_end, end);
      else if (end < first_end) second_end = first_end, first_end = end, first_op = c.x;
      else second_end = std::min(second_end, end);
    }
    std::erase_if(children, [&](const Child& c) {
      const int other_end = c.x == first_op ? second_end : first_end;
      return other_end <= c.s || c.s + dur_[c.a][c.x] + tail_[c.x] - minp_[c.x] >= best_.makespan;
    });
    // Earliest first; among equal starts the longer path to the end, then the shorter task.
    std::sort(children.begin(), children.end(), [&](const Child& p, const Child& q) {
      if (p.s != q.s) return p.s < q.s;
      if (tail_[p.x] != tail_[q.x]) return tail_[p.x] > tail_[q.x];
      return dur_[p.a][p.x] < dur_[q.a][q.x];
    });
    for (size_t i = 0; i < children.size(); ++i) {
      const Child c = children[i];  // (the buffer of this depth is refilled by the children's)
      if (c.s + dur_[c.a][c.x] + tail_[c.x] - minp_[c.x] >= best_.makespan) continue;  // best may have improved
      const bool departs = limited && i > 0;  // from the children's order
      if (departs && discrepancies_ == 0) break;
      discrepancies_ -= departs;
      place(c.x, c.a, c.s);
      dfs(c.s, c.a);
      unplace(c.x, c.a);
      discrepancies_ += departs;
    }
  }

  void place(int x, int a, int s) {
    const int f = s + dur_[a][x];
    saved_free_.push_back(free_[a]);
    free_[a] = f;
    finish_[x] = f;
    start_of_[x] = s;
    agent_of_[x] = a;
    ++placed_;
    if (dur_[1 - a][x] < 0) only_[a] -= dur_[a][x];
    ready_.erase(std::find(ready_.begin(), ready_.end(), x));
    for (OpIndex q : succ_[x])
      if (--missing_[q] == 0) ready_.push_back(q);
  }
  void unplace(int x, int a) {
    for (OpIndex q : succ_[x])
      if (missing_[q]++ == 0) ready_.erase(std::find(ready_.begin(), ready_.end(), q));
    ready_.push_back(x);
    if (dur_[1 - a][x] < 0) only_[a] += dur_[a][x];
    --placed_;
    finish_[x] = -1;
    agent_of_[x] = -1;
    free_[a] = saved_free_.back();
    saved_free_.pop_back();
  }

  void record(int makespan) {
    best_.makespan = makespan;
    best_.schedule = {};
    for (int x = 0; x < n_; ++x)
      best_.schedule.work.push_back({kAgents[agent_of_[x]], Work::start, static_cast<OpIndex>(x), start_of_[x], finish_[x]});
    finish_plan(best_);
  }

  static constexpr size_t kMaxSeen = 4'000'000;  // about 200 MB of remembered nodes at most
  static constexpr int kMostDiscrepancies = 2;
  static constexpr int kNoDiscrepancyLimit = 1 << 30;
  static constexpr int64_t kDiscrepancyNodes = 20'000'000;  // over the operations: its node cap
  int discrepancies_ = kNoDiscrepancyLimit;  // departures from the children's order still allowed
  int64_t lds_nodes_left_ = 0;

  struct Child {
    int x, a, s;  // start x on agent a at s
  };

  const AssemblyTask& t_;
  int n_, lower_;
  std::vector<std::vector<OpIndex>> succ_;
  std::vector<OpIndex> order_;
  std::vector<int> tail_, minp_, missing_, finish_, est_, agent_of_, start_of_, ready_, saved_free_;
  std::vector<int> dur_[kNumAgents];  // -1: the agent cannot do it
  std::vector<int> by_robot_advantage_;  // operations either agent can do, robot's relative speed first
  long long only_[kNumAgents] = {0, 0};  // work left that only one agent can do
  int free_[kNumAgents] = {0, 0};
  int placed_ = 0;
  int64_t nodes_ = 0, max_nodes_;
  Clock::time_point deadline_;
  TimedPlan best_;
  std::unordered_set<std::pair<uint64_t, uint64_t>, PairHash> seen_;
  std::vector<std::vector<Child>> children_;  // by the number of operations placed
};

}  // namespace

NominalSearch nominal_branch_and_bound(const AssemblyTask& task, const TimedPlan& start, int lower, int64_t max_nodes,
                                       double max_seconds, bool probe) {
  const auto begin = Clock::now();
  NominalSearch out;
  Search search(task, start, lower, max_nodes, max_seconds);
  out.proven = search.run(probe);
  out.best = search.best();
  out.lower = out.proven ? out.best.makespan : std::min(lower, out.best.makespan);
  out.nodes = search.nodes();
  out.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  return out;
}

}  // namespace rarl

#pragma once
// A second implementation of the assembly rules (docs/assembly-model.md), kept deliberately
// plain: one time unit at a time, legality by looping over predecessors, observations written
// from scratch, and a minimax over (time, state) with a horizon instead of memoised jumps.
// The random-play harness checks the game against it step by step, and the solver tests check
// the exact values against its brute force. Nothing here is shared with src/.
#include <algorithm>
#include <climits>
#include <map>
#include <string>
#include <vector>

#include "kinds/assembly/assembly_task.hpp"

namespace rarl::reference {

enum Status { todo, active, done, defective, reworking };
enum Kind { free_, start, mistake, rework, hold, wait };

struct Act {
  int verb = 0;  // 0 wait, 1 start, 2 rework, 3 hold, 4 await (the robot waits until the unit before the human is free)
  int op = -1;
  bool operator==(const Act&) const = default;
};

struct Job {
  Kind kind = free_;
  int op = -1;
  int left = 0;
  int length = 0;
};

struct Game {
  const AssemblyTask* task = nullptr;
  std::vector<Status> status;
  Job robot, human;
  int t = 0, k = 0, d = 0;
  int held = -1;  // the op whose hold ended at this instant

  explicit Game(const AssemblyTask& tk) : task(&tk), status(tk.size(), todo), k(tk.human.mistakes), d(tk.human.delay) {}

  int n() const { return task->size(); }
  const Operation& op(int x) const { return task->operations[x]; }
  bool complete() const { return std::all_of(status.begin(), status.end(), [](Status s) { return s == done; }); }
  bool preds_done(int x) const {
    for (int p : op(x).after)
      if (status[p] != done) return false;
    return true;
  }
  bool human_open() const {
    for (int x = 0; x < n(); ++x) {
      if (op(x).duration.human == 0) continue;
      if (status[x] == defective) return true;
      if (status[x] == todo && preds_done(x) && x != held) return true;
    }
    return false;
  }
  bool human_at_work() const { return human.kind == start || human.kind == mistake || human.kind == rework; }
  bool legal(bool is_human, const Act& a, bool open_at_start) const {
    if (a.verb == 0) return !is_human || !open_at_start || d > 0;
    if (a.verb == 4) return !is_human && a.op == -1 && human_at_work() && human.left >= 2;
    if (a.op < 0 || a.op >= n()) return false;
    const int dur = is_human ? op(a.op).duration.human : op(a.op).duration.robot;
    if (a.verb == 1) {
      if (status[a.op] != todo || dur == 0) return false;
      if (is_human) return a.op != held && (preds_done(a.op) || k > 0);
      return preds_done(a.op);
    }
    if (a.verb == 2) return status[a.op] == defective && dur > 0;
    return !is_human && task->rules.robot_hold && status[a.op] == todo;
  }

  std::vector<Act> legal_actions(bool is_human, bool open_at_start) const {
    std::vector<Act> out;
    for (int v = 0; v < 5; ++v)
      for (int x = (v == 0 || v == 4 ? -1 : 0); x < (v == 0 || v == 4 ? 0 : n()); ++x)
        if (legal(is_human, {v, x}, open_at_start)) out.push_back({v, x});
    return out;
  }

  // The shield, as README's "A robot that never stalls" states it: at a robot decision, a wait
  // (when the robot could start or rework something) or a hold is left out when the human's
  // answer may be a wait that uses nothing; a hold is kept even then under simultaneous turns
  // when the robot has work, the human could start the part and no hold ending now keeps one.
  bool robot_has_work() const {
    for (int x = 0; x < n(); ++x)
      if (legal(false, {1, x}, false) || legal(false, {2, x}, false)) return true;
    return false;
  }
  bool human_may_idle(int x) const {
    if (human.kind == wait) return !human_open();
    if (human.kind != free_) return false;
    if (!human_open()) return true;
    return d == 0 && human_could_start(x) && x != held;
  }
  bool human_could_start(int x) const {
    return x >= 0 && op(x).duration.human > 0 && status[x] == todo && (k > 0 || preds_done(x));
  }
  bool robot_stalls(const Act& a) const {
    if (a.verb == 0) return robot_has_work() && human_may_idle(-1);
    if (a.verb != 3) return false;
    const bool once = human.kind == free_ && robot_has_work() && human_could_start(a.op) && !human_could_start(held);
    return human_may_idle(a.op) && !once;
  }

  void apply(bool is_human, const Act& a, bool open_at_start) {
    Job& j = is_human ? human : robot;
    const Operation& o = a.op >= 0 ? op(a.op) : op(0);
    if (a.verb == 0) {
      if (is_human && open_at_start && d > 0) --d;
      j = {wait, -1, 1, 1};
    } else if (a.verb == 4) {
      j = {wait, -1, human.left - 1, human.left - 1};
    } else if (a.verb == 1) {
      const int dur = is_human ? o.duration.human : o.duration.robot;
      const bool wrong = !preds_done(a.op);
      if (wrong) --k;
      j = {wrong ? mistake : start, a.op, dur, dur};
      status[a.op] = active;
    } else if (a.verb == 2) {
      const int dur = o.rework > 0 ? o.rework : (is_human ? o.duration.human : o.duration.robot);
      j = {rework, a.op, dur, dur};
      status[a.op] = reworking;
    } else {
      j = {hold, a.op, 1, 1};
    }
  }

  // One instant's decisions (null: the agent does not decide). A human action on the operation
  // the robot takes at the same instant (simultaneous turns) is a wait, judged on the state at
  // the start of the instant.
  void decide(const Act* robot_act, const Act* human_act) {
    const bool open0 = human_open();
    if (robot_act) apply(false, *robot_act, open0);
    if (!human_act) return;
    const bool conflict = robot_act && robot_act->op >= 0 && human_act->verb != 0 && human_act->op == robot_act->op;
    apply(true, conflict ? Act{0, -1} : *human_act, open0);
  }

  // One time unit passes.
  void tick() {
    ++t;
    held = -1;
    for (Job* j : {&robot, &human}) {
      if (j->kind == free_) continue;
      if (--j->left > 0) continue;
      if (j->kind == start) status[j->op] = done;
      if (j->kind == mistake) status[j->op] = defective;
      if (j->kind == rework) status[j->op] = todo;
      if (j->kind == hold) held = j->op;
      *j = Job{};
    }
  }

  std::string key() const {
    std::string s = std::to_string(t) + "|" + std::to_string(k) + "|" + std::to_string(d) + "|" + std::to_string(held) + "|";
    for (Status st : status) s += char('0' + st);
    for (const Job* j : {&robot, &human})
      s.append("|").append(std::to_string(j->kind)).append(",").append(std::to_string(j->op)).append(",").append(std::to_string(j->left));
    return s;
  }

  // An operation's time at the faster agent that can do it.
  int fastest(int x) const {
    const int r = op(x).duration.robot, h = op(x).duration.human;
    return r == 0 ? h : h == 0 ? r : std::min(r, h);
  }

  // The longest chain of operations at the faster agent's time (at least 1), by longest paths
  // to each operation's end in list order repeated until nothing changes.
  int critical_path() const {
    std::vector<int> end(n(), 0);
    for (bool changed = true; changed;) {
      changed = false;
      for (int x = 0; x < n(); ++x) {
        int before = 0;
        for (int p : op(x).after) before = std::max(before, end[p]);
        const int d = fastest(x);
        if (before + d != end[x]) end[x] = before + d, changed = true;
      }
    }
    return std::max(1, *std::max_element(end.begin(), end.end()));
  }

  // Each operation's longest path from its start to the end, at the faster agent's times, by the
  // same fixed point run backwards (over the operations that list it as a predecessor).
  std::vector<int> tails() const {
    std::vector<int> tail(n(), 0);
    for (bool changed = true; changed;) {
      changed = false;
      for (int x = 0; x < n(); ++x) {
        int after = 0;
        for (int y = 0; y < n(); ++y)
          if (std::find(op(y).after.begin(), op(y).after.end(), x) != op(y).after.end()) after = std::max(after, tail[y]);
        const int d = fastest(x);
        if (after + d != tail[x]) tail[x] = after + d, changed = true;
      }
    }
    return tail;
  }

  // The observation of one agent, from scratch (docs/assembly-model.md, "Observations").
  std::vector<float> observation(bool is_human) const {
    std::vector<float> o;
    for (int x = 0; x < n(); ++x) {
      for (int s = 0; s < 5; ++s) o.push_back(status[x] == s ? 1.0f : 0.0f);
      const bool r_on = robot.kind != free_ && robot.kind != wait && robot.op == x;
      const bool h_on = human.kind != free_ && human.kind != wait && human.op == x;
      o.push_back(r_on ? 1.0f : 0.0f);
      o.push_back(h_on ? 1.0f : 0.0f);
      const Job* j = r_on ? &robot : h_on ? &human : nullptr;
      o.push_back(j ? static_cast<float>(j->left) / static_cast<float>(j->length) : 0.0f);
      bool open = false;
      const int dur = is_human ? op(x).duration.human : op(x).duration.robot;
      if (dur > 0) {
        if (status[x] == defective) open = true;
        else if (status[x] == todo && preds_done(x) && !(is_human && x == held)) open = true;
      }
      o.push_back(open ? 1.0f : 0.0f);
      o.push_back(0.0f);  // the longest open, below
    }
    // The critical-path rule's choice: open, with the longest path to the end among the open ones.
    const std::vector<int> tail = tails();
    int longest = -1;
    for (int x = 0; x < n(); ++x)
      if (o[x * 10 + 8] > 0.5f) longest = std::max(longest, tail[x]);
    for (int x = 0; x < n(); ++x)
      if (o[x * 10 + 8] > 0.5f && tail[x] == longest) o[x * 10 + 9] = 1.0f;
    o.push_back(static_cast<float>(std::count(status.begin(), status.end(), done)) / static_cast<float>(n()));
    o.push_back(static_cast<float>(k));
    o.push_back(static_cast<float>(d));
    const Job& self = is_human ? human : robot;
    const Job& other = is_human ? robot : human;
    o.push_back(self.kind == free_ ? 1.0f : 0.0f);
    o.push_back(other.kind == free_ ? 1.0f : 0.0f);
    o.push_back(other.kind == free_ ? 0.0f : static_cast<float>(other.left) / static_cast<float>(critical_path()));
    o.push_back(other.kind != free_ && other.left == 1 ? 1.0f : 0.0f);
    return o;
  }
};

// Brute-force values: minimax over (time, state), one unit at a time, up to a horizon.
constexpr int kInf = INT_MAX / 4;
enum class Goal { nominal, robust, worst };

struct BruteForce {
  const AssemblyTask& task;
  Goal goal;
  std::vector<int> rank;  // worst: the robot's priority rule
  int horizon;
  std::map<std::string, int> memo;

  BruteForce(const AssemblyTask& t, Goal g, int h, std::vector<int> r = {}) : task(t), goal(g), rank(std::move(r)), horizon(h) {}

  bool simultaneous() const { return goal != Goal::nominal && task.rules.turns == Turns::simultaneous; }

  std::vector<Act> robot_options(const Game& g) const {
    std::vector<Act> all = g.legal_actions(false, false);
    if (goal == Goal::nominal)
      all.erase(std::remove_if(all.begin(), all.end(), [](const Act& a) { return a.verb == 3; }), all.end());
    if (goal != Goal::worst) return all;
    Act best{0, -1};
    int best_rank = INT_MAX;
    for (const Act& a : all)
      if ((a.verb == 1 || a.verb == 2) && rank[a.op] < best_rank) best_rank = rank[a.op], best = a;
    return {best};
  }

  std::vector<Act> human_options(const Game& g) const {
    std::vector<Act> all = g.legal_actions(true, g.human_open());
    if (goal == Goal::nominal) {  // the planner: correct work and free waits only
      std::vector<Act> out{{0, -1}};
      for (const Act& a : all)
        if (a.verb == 1 && g.preds_done(a.op)) out.push_back(a);
      return out;
    }
    return all;
  }

  int value(const Game& g) {
    if (g.complete()) return 0;
    if (g.t >= horizon) return kInf;
    const std::string key = g.key();
    if (auto it = memo.find(key); it != memo.end()) return it->second;
    const bool rf = g.robot.kind == free_, hf = g.human.kind == free_;
    const bool human_max = goal != Goal::nominal;
    auto after = [&](Game next) {
      next.tick();
      const int v = value(next);
      return v >= kInf ? kInf : 1 + v;
    };
    int best;
    if (!rf && !hf) {
      best = after(g);
    } else if (simultaneous() && rf && hf) {
      best = kInf;
      for (const Act& r : robot_options(g)) {
        int worst = -1;
        for (const Act& h : human_options(g)) {
          Game next = g;
          next.decide(&r, &h);
          worst = std::max(worst, after(next));
        }
        best = std::min(best, worst);
      }
    } else if (hf) {
      best = human_max ? -1 : kInf;
      for (const Act& h : human_options(g)) {
        Game mid = g;
        const bool open0 = g.human_open();
        mid.apply(true, h, open0);
        int v;
        if (rf) {
          v = kInf;
          for (const Act& r : robot_options(mid)) {
            Game next = mid;
            next.apply(false, r, open0);
            v = std::min(v, after(next));
          }
        } else {
          v = after(mid);
        }
        best = human_max ? std::max(best, v) : std::min(best, v);
      }
    } else {
      best = kInf;
      for (const Act& r : robot_options(g)) {
        Game next = g;
        next.apply(false, r, false);
        best = std::min(best, after(next));
      }
    }
    memo[key] = best;
    return best;
  }
};

// The robust-then-fast robot by brute force: values are pairs (worst case, makespan with the
// cooperative human), the robot takes the least pair, a human decision the largest worst case
// and the cooperative human's pair's makespan. The cooperative human takes the correct start or
// rework of lowest rank, skipping the operation the robot takes at the same instant; else it
// waits if it may, else its action is the robot's (lost to it), else its first legal action.
struct LexBruteForce {
  using Pair = std::pair<int, int>;
  const AssemblyTask& task;
  std::vector<int> rank;  // the cooperative human's
  int horizon;
  std::map<std::string, Pair> memo;

  LexBruteForce(const AssemblyTask& t, std::vector<int> r, int h) : task(t), rank(std::move(r)), horizon(h) {}

  Act cooperative(const Game& g, const std::vector<Act>& options, const Act* robot_now) const {
    const bool robot_takes = robot_now && robot_now->verb != 0;
    Act best{0, -1};
    int best_rank = INT_MAX;
    for (const Act& a : options) {
      if (a.verb == 0 || a.verb == 3 || (robot_takes && a.op == robot_now->op)) continue;
      const bool correct = a.verb == 2 || (a.verb == 1 && g.preds_done(a.op));
      if (correct && rank[a.op] < best_rank) best = a, best_rank = rank[a.op];
    }
    if (best_rank < INT_MAX) return best;
    for (const Act& a : options)
      if (a.verb == 0) return a;
    if (robot_takes) {
      const Act same{robot_now->verb == 2 ? 2 : 1, robot_now->op};
      if (std::find(options.begin(), options.end(), same) != options.end()) return same;
    }
    return options.front();
  }

  Pair value(const Game& g) {
    if (g.complete()) return {0, 0};
    if (g.t >= horizon) return {kInf, kInf};
    const std::string key = g.key();
    if (auto it = memo.find(key); it != memo.end()) return it->second;
    const bool rf = g.robot.kind == free_, hf = g.human.kind == free_;
    auto after = [&](Game next) {
      next.tick();
      const Pair v = value(next);
      return v.first >= kInf ? Pair{kInf, kInf} : Pair{1 + v.first, 1 + v.second};
    };
    auto robot_options = [](const Game& at) { return at.legal_actions(false, false); };
    // A human decision: the worst case over its options, the makespan of the cooperative one.
    auto human_decides = [&](const std::vector<Act>& options, const Act* robot_now, auto value_of) {
      const Act coop = cooperative(g, options, robot_now);
      int worst = -1, coop_makespan = kInf;
      for (const Act& h : options) {
        const Pair v = value_of(h);
        worst = std::max(worst, v.first);
        if (h == coop) coop_makespan = v.second;
      }
      return worst >= kInf || coop_makespan >= kInf ? Pair{kInf, kInf} : Pair{worst, coop_makespan};
    };
    Pair best{kInf, kInf};
    if (!rf && !hf) {
      best = after(g);
    } else if (task.rules.turns == Turns::simultaneous && rf && hf) {
      const std::vector<Act> options = g.legal_actions(true, g.human_open());
      for (const Act& r : robot_options(g))
        best = std::min(best, human_decides(options, &r, [&](const Act& h) {
                          Game next = g;
                          next.decide(&r, &h);
                          return after(next);
                        }));
    } else if (hf) {
      const bool open0 = g.human_open();
      best = human_decides(g.legal_actions(true, open0), nullptr, [&](const Act& h) {
        Game mid = g;
        mid.apply(true, h, open0);
        if (!rf) return after(mid);
        Pair v{kInf, kInf};
        for (const Act& r : robot_options(mid)) {
          Game next = mid;
          next.apply(false, r, open0);
          v = std::min(v, after(next));
        }
        return v;
      });
    } else {
      for (const Act& r : robot_options(g)) {
        Game next = g;
        next.apply(false, r, false);
        best = std::min(best, after(next));
      }
    }
    memo[key] = best;
    return best;
  }
};

}  // namespace rarl::reference

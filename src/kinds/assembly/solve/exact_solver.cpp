#include "kinds/assembly/solve/exact_solver.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "kinds/assembly/assembly_layout.hpp"
#include "kinds/assembly/solve/solver_state.hpp"
#include "kinds/assembly/solve/state_bounds.hpp"
#include "util/deep_stack.hpp"

namespace rarl {
namespace {

using namespace solver;

// The exact programme, the threshold search and the fixed robots' worst cases, on the game's
// moves (SolverMoves) and the bounds at a state (StateBounds).
template <int W>
class Core : public StateBounds<W> {
  using Moves = SolverMoves<W>;
  using Bounds = StateBounds<W>;
  using Moves::n_, Moves::objective_, Moves::budget_, Moves::simultaneous_, Moves::alternating_, Moves::hold_, Moves::shield_,
      Moves::shielded_, Moves::pred_, Moves::all_, Moves::robot_can_, Moves::human_can_, Moves::dur_, Moves::rework_;
  using Moves::worked, Moves::ready, Moves::todo_free, Moves::instant, Moves::robot_applied, Moves::for_every_robot_move,
      Moves::for_human_moves, Moves::human_applied, Moves::run_to_next_instant, Moves::human_decides, Moves::await_length;
  using typename Moves::Instant;
  using Bounds::rule_work_bound;

 public:
  using Moves::start, Moves::from_state;
  using Bounds::lower_bound;

  Core(const AssemblyTask& t, const SolveRequest& req)
      : Bounds(t, req.objective, req.budget), max_states_(req.max_states), known_(req.max_states), table_(req.max_states) {
    if (objective_ == Objective::robust) {
      lexicographic_ = true;
      unit_ = (int64_t{1} << 32) + 1;
      cooperative_rank_ = critical_path_ranks(t);
    }
    shield_ = req.shield;
    on_question_ = req.on_question;
    shielded_ = req.shield || req.policy;
    if (objective_ == Objective::worst_case) {
      if (req.policy) {
        policy_ = *req.policy;
        if (req.policies) policies_ = *req.policies;
        // Bounded past the limit, the search first gathers its states (gather()): a policy given
        // one state at a time is asked there, a state at a time, and its answers kept.
        if (!policies_ && req.bound_past_limit)
          policies_ = [one = policy_](std::span<const float> obs, std::span<const uint8_t> masks, int n, std::span<int32_t> actions) {
            const size_t o = obs.size() / static_cast<size_t>(n), m = masks.size() / static_cast<size_t>(n);
            for (int i = 0; i < n; ++i) actions[static_cast<size_t>(i)] = one(obs.subspan(i * o, o), masks.subspan(i * m, m));
          };
        observer_.emplace(t);
        bound_past_limit_ = req.bound_past_limit;
      } else if (!req.robot || static_cast<int>(req.robot->rank.size()) != n_) {
        throw std::invalid_argument("worst_case needs a robot rule with a rank per operation, or a policy");
      } else {
        rank_ = req.robot->rank;
        bound_past_limit_ = req.bound_past_limit;
        if (req.lookahead > 0) {
          // The worst case of the robot one step of lookahead less (the rule, at the last),
          // from which this one's moves are chosen: among every move the robust robot may make
          // (holds too), under the shield, as a learned robot plays.
          SolveRequest less = req;
          less.lookahead = req.lookahead - 1, less.bound_past_limit = false;
          base_ = std::make_unique<Core<W>>(t, less);
          base_->hold_ = t.rules.robot_hold;
          base_->shield_ = base_->shielded_ = shielded_ = true;
          bound_past_limit_ = false;
        }
      }
    }
  }

  // The states memoised, the lookahead's programmes of the robots with fewer steps included.
  int64_t states() const { return memoised_ + (base_ ? base_->states() : 0); }

  // The robust objective's values are pairs, packed into one integer so that the programme's
  // comparisons order them lexicographically: (worst case, makespan with the cooperative human)
  // as worst << 32 | cooperative. A robot decision takes the least pair, so among the moves
  // that keep the worst case it takes the one soonest done with the cooperative human; a human
  // decision takes the largest worst case and the cooperative human's move's makespan. Other
  // objectives have plain values.
  int64_t worst_of(int64_t v) const { return v >= kInf ? kInf : lexicographic_ ? v >> 32 : v; }
  int64_t cooperative_of(int64_t v) const { return v >= kInf ? kInf : lexicographic_ ? v & 0xFFFFFFFF : v; }
  bool lexicographic() const { return lexicographic_; }
  int64_t leaf_bounds() const { return leaf_bounds_; }



  int64_t value(const State<W>& s, int depth, int& low) {
    if (depth > kMaxDepth)
      throw StateLimit{fmt::format("episodes longer than {} decisions: the exact programme stopped", kMaxDepth / 2)};
    const Key<W> key = pack(s);
    // Past the limit: the states the gathering did not reach (gather()), or, with no gathering,
    // those that find the table full.
    const auto outside = [&] { return gathering_full_ ? !gathered_.lookup(key) : table_.full() && !table_.lookup(key); };
    if (bound_past_limit_ && outside()) {
      ++leaf_bounds_;  // past the limit: a bound instead of a search
      return work_bound(s);
    }
    {
      auto& e = table_.insert(key);
      if (e.mark == Table<W>::kDone) return e.value;
      if (e.mark == Table<W>::kWorking) {
        low = std::min(low, e.depth);
        return kInf;
      }
      e.mark = Table<W>::kWorking;
      e.depth = depth;
    }
    int my_low = INT_MAX;
    const int64_t v = with_stack_room([&] { return expand(s, depth, my_low); });
    auto& e = table_.find(key);  // the table may have grown meanwhile
    if (my_low >= depth) {
      e.mark = Table<W>::kDone;
      e.value = v;
      ++memoised_;
    } else {
      e.mark = Table<W>::kReleased;
      low = std::min(low, my_low);
    }
    return v;
  }

  // The best action of the deciding side at a game state. The robust robot's ties: the first
  // move tried, or (fastest) the one soonest done with the cooperative human; a wait that an
  // await matches is the await (the same play in one decision, which a learner copies cheaply).
  // `preferred`, when given, is taken wherever its worst case is the best move's.
  AssemblyAction best_robot(const State<W>& s, bool fastest, const AssemblyAction* preferred = nullptr) {
    AssemblyAction best;
    int64_t best_v = kInf + 1, best_worst = kInf + 1, preferred_worst = kInf + 1;
    int low = INT_MAX;
    const auto consider = [&](const AssemblyAction& a, const State<W>& child, bool to_pending) {
      const int64_t v = value_after_robot(child, to_pending, low);
      const int64_t key = fastest ? v : worst_of(v);
      if (key < best_v || (key == best_v && a.verb == Verb::await)) best_v = key, best = a, best_worst = worst_of(v);
      if (preferred && a == *preferred) preferred_worst = worst_of(v);
    };
    for_robot_moves(s, consider);
    if (await_length(s) > 0 && (best.verb == Verb::wait || (preferred && preferred->verb == Verb::await))) {
      const AssemblyAction await{Verb::await, -1};
      consider(await, robot_applied(s, await, instant(s)), false);
    }
    return preferred && preferred_worst <= best_worst ? *preferred : best;
  }

  // The value after a robot's move at a decision asked from outside the search (best_robot,
  // lookahead_choice): of the human's pending choice, or from the next instant on.
  int64_t value_after_robot(const State<W>& child, bool to_pending, int& low) {
    return to_pending ? value(child, 1, low) : advance(child, 1, low);
  }

  // worst_case: the fixed robot's move.
  AssemblyAction robot_choice(const State<W>& s) {
    return base_ ? base_->lookahead_choice(s) : policy_ ? policy_choice(s) : rule_choice(s, ready(s));
  }

  AssemblyAction best_human(State<W> s, const AssemblyAction& robot_now) {
    // Under simultaneous turns the robot has chosen at this instant too: the human answers it.
    // (The nominal search orders the two choices of an instant as it likes, so a plan played
    // through the game must still answer the robot's, or both may pick the same operation.)
    if (simultaneous_ && s.r.kind == kFree && s.h.kind == kFree) s = robot_applied(s, robot_now, instant(s));
    gather(s);
    const bool maximise = objective_ != Objective::nominal;
    AssemblyAction best;
    int64_t best_v = maximise ? -1 : kInf + 1;
    int low = INT_MAX;
    for_human_moves(s, [&](const HumanMove& m) {
      const State<W> child = human_applied(s, m);
      const int64_t v = worst_of((alternating_ && child.r.kind == kFree) ? value(child, 1, low) : advance(child, 1, low));
      if (maximise ? v > best_v : v < best_v) best_v = v, best = m.action;
    });
    return best;
  }

  // The root value by threshold search: "can the robot guarantee to finish within B?" answered
  // for B between the bounds given (bisected), each answer cut short as soon as it is known (one
  // robot move that succeeds, one human move that defeats it), and cut at once where a lower
  // bound on the time to go exceeds the budget or, for a fixed robot (worst_case), its work
  // bound is within it. Each state keeps the interval its value is known to lie in, across the
  // bisection's steps while the cache (known_) keeps it. Only the worst case is searched (not
  // the cooperative makespan), and no table of values is left to play from. `upper` must be proven (for the robust objective a
  // value some robot is known to guarantee: a rule's worst case, exact or bounded); a state's
  // first upper bound (first_upper) stands in for it where lower. What the bisection has proven
  // is kept as it goes: stopped part-way (the state limit), the interval is still an exact
  // statement about the value.
  // A question that does not fit (ask) is followed, up to kEasierQuestions times in the whole
  // search, by an easier one, halfway from it to the upper end proven so far (a budget nearer
  // one some robot keeps) or, where only the lower end matters, to the lower end: where the
  // whole search stops, that end has still moved (random tasks with a sixteenth of the states
  // the search needs: 44 of 227 stopped searches end below the rule's worst case, 13 above
  // T_nom; toward the lower end, 118 above T_nom). Not for a fixed robot's worst case: there one
  // question (the one at the value) takes nearly all the states, and a search that stops is
  // followed by the bounded programme (values.cpp).
  static constexpr int kEasierQuestions = 3;
  int64_t threshold_value(int64_t lower, int64_t upper, ExactSolver::Narrow narrow) {
    const bool toward_upper = narrow == ExactSolver::Narrow::upper;
    const State<W> s0 = start();
    int64_t& lo = proven_[0];
    int64_t& hi = proven_[1];
    lo = std::max(lower, lower_bound(s0)), hi = std::min(upper, first_upper(s0));
    int easier_left = objective_ == Objective::robust ? kEasierQuestions : 0;
    // The question at the upper end first: its answer is known (yes), but asking it records, at
    // every robot move it rejects on the way, that the move cannot keep within it, which cuts
    // those moves at once in every later question (random tasks with half or three quarters of
    // the states needed: 100 of 480 searches exact with it, 78 without). Where it stops, what it
    // proved on the way stays in the cache.
    try {
      if (!ask(s0, hi)) throw std::logic_error("the upper bound given is not guaranteed");
    } catch (const StateLimit&) {
    }
    while (lo < hi) {
      int64_t mid = lo + (hi - lo) / 2;
      bool within_mid = false;
      for (;;) {
        try {
          within_mid = ask(s0, mid);
          told(mid, within_mid ? "yes" : "no");
          break;
        } catch (const StateLimit&) {
          told(mid, "stopped");
          if (easier_left-- == 0 || met_ >= kSearchStates * max_states_ || (toward_upper ? mid + 1 >= hi : mid <= lo)) throw;
          mid = toward_upper ? mid + (hi - mid) / 2 : mid - (mid - lo) / 2;
        }
      }
      if (within_mid) hi = mid;
      else lo = mid + 1;
    }
    return lo;
  }
  void told(int64_t budget, const char* answer) const {
    if (on_question_) on_question_(budget, answer, threshold_states());
  }
  std::pair<int64_t, int64_t> threshold_interval() const { return {proven_[0], proven_[1]}; }
  int64_t threshold_states() const { return met_; }

  // One question of the threshold search, "within `budget` from s0?", from what the cache holds
  // of the earlier ones. A question may search kQuestionStates times the state limit's states
  // (more than the cache holds: it gives up the entries cheapest to prove again, and proves
  // them again if met again), the whole search kSearchStates times.
  static constexpr int64_t kQuestionStates = 2, kSearchStates = 8;
  bool ask(const State<W>& s0, int64_t budget) {
    question_start_ = met_;
    met_limit_ = std::min(met_ + kQuestionStates * max_states_, kSearchStates * max_states_);
    known_.next_question();
    kids_.clear();  // what a stopped question left
    return within(s0, pack(s0), budget, 0);
  }

 private:



  // The robot's rule for worst_case: the open operation of lowest rank, else wait.
  AssemblyAction rule_choice(const State<W>& s, const Bits<W>& rdy) const {
    const Bits<W> starts = todo_free(s) & rdy & robot_can_, reworks = s.bad.minus(worked(s)) & robot_can_;
    AssemblyAction best;
    int best_rank = INT_MAX;
    starts.each([&](int x) {
      if (rank_[x] < best_rank) best_rank = rank_[x], best = {Verb::start, static_cast<OpIndex>(x)};
    });
    reworks.each([&](int x) {
      if (rank_[x] < best_rank) best_rank = rank_[x], best = {Verb::rework, static_cast<OpIndex>(x)};
    });
    return best;
  }

  // One step of lookahead (SolveRequest::lookahead) over this core's own robot (the rule, or
  // the robot of one step less), asked of this core: the move whose worst case, with that robot
  // playing after it, is least; that robot's own move where no other is less. So its worst case
  // is at most that robot's from every state (policy improvement: by induction on the time to
  // go, each decision's move costs at most what the robot's own would).
  AssemblyAction lookahead_choice(const State<W>& s) {
    const Instant now = instant(s);
    const bool to_pending = !alternating_ && s.h.kind == kFree;
    int low = INT_MAX;
    const AssemblyAction own = robot_choice(s);
    AssemblyAction best = own;
    int64_t best_v = value_after_robot(robot_applied(s, own, now), to_pending, low);
    for_every_robot_move(s, [&](const AssemblyAction& a, const State<W>& child, bool pending) {
      if (a == own) return;
      const int64_t v = value_after_robot(child, pending, low);
      if (v < best_v) best_v = v, best = a;
    });
    return best;
  }

  // The policy's choice at a robot decision: the state set into a game's buffers, observed as
  // the game would show it, and the policy asked.
  AssemblyAction policy_choice(const State<W>& s) {
    if (const auto* e = gathered_.lookup(pack(s)); e && e->value >= 0) return action_at(static_cast<int32_t>(e->value), n_);
    Observer& o = *observer_;
    observe(s, o.observation.data(), o.mask.data());
    const int32_t i = policy_(o.observation, o.mask);
    check_legal(i, o.mask.data());
    return action_at(i, n_);
  }
  void check_legal(int32_t i, const uint8_t* mask) const {
    if (i < 0 || i >= observer_->layout.num_actions || !mask[i]) throw std::logic_error("the robot's policy chose an illegal action");
  }

 public:
  // Before a search from `root` (worst_case with a batched policy, or bounded past the limit):
  // the states reachable from it, gathered breadth first through the same moves as expand(),
  // a policy's decisions of each wave asked in one batch and kept for policy_choice. Every state
  // gathered but the roots is one the search will put in its table (it meets every reachable
  // state), so past max_states gathered the search would stop: without bounds past the limit it
  // stops now. With them, the search bounds every state the gathering did not reach (value()),
  // so its leaves are a breadth-first frontier: a depth-first search that bounds what it meets
  // once its table is full leaves states next to the root unsearched, whose bound is nearly
  // the root's own (the rules' on the study's 50-operation product: 197 with 4 M states or with
  // 20 M; 192 with these leaves). Both tables then hold the same states: half the limit each.
  void gather(const State<W>& root) {
    if ((!policies_ && !bound_past_limit_) || gathering_full_) return;
    const int64_t limit = bound_past_limit_ ? max_states_ / 2 : max_states_;
    std::vector<State<W>> todo, deciding;
    const auto meet = [&](const State<W>& c) {  // each state once, as value() meets it
      if (gathering_full_) return false;
      if (gathered_.used() >= limit + roots_) {
        gathering_full_ = true;
        return false;
      }
      const int64_t before = gathered_.used();
      auto& e = gathered_.insert(pack(c));
      if (gathered_.used() == before) return false;
      e.value = -1;  // no answer (yet)
      todo.push_back(c);
      return true;
    };
    const auto after = [&](State<W> c) {  // advance(): to the next instant, unless the product is done
      run_to_next_instant(c);
      if (c.done != all_) meet(c);
    };
    roots_ += meet(root);
    while (!todo.empty()) {
      while (!todo.empty()) {
        const State<W> s = todo.back();
        todo.pop_back();
        if (!human_decides(s)) {
          deciding.push_back(s);
          continue;
        }
        const bool robot_free = s.r.kind == kFree;
        for_human_moves(s, [&](const HumanMove& m) {
          const State<W> child = human_applied(s, m);
          if (!s.pending && robot_free) meet(child);
          else after(child);
        });
      }
      if (policies_) ask_in_batches(deciding);
      for (size_t k = 0; k < deciding.size(); ++k) {
        const State<W>& s = deciding[k];
        const Instant now = instant(s);
        const AssemblyAction a = policies_ ? action_at(batch_actions_[k], n_) : rule_choice(s, now.ready);
        const State<W> child = robot_applied(s, a, now);
        if (!alternating_ && s.h.kind == kFree) meet(child);
        else after(child);
      }
      deciding.clear();
    }
    if (gathering_full_ && !bound_past_limit_)
      throw StateLimit{fmt::format("more than {} states: the exact programme stopped", max_states_)};
  }

 private:
  // The robot's answers at `states`, in batch_actions_ (one per state) and in gathered_.
  void ask_in_batches(const std::vector<State<W>>& states) {
    const AssemblyLayout& L = observer_->layout;
    constexpr size_t kBatch = 512;
    batch_actions_.resize(states.size());
    for (size_t first = 0; first < states.size(); first += kBatch) {
      const int n = static_cast<int>(std::min(kBatch, states.size() - first));
      batch_observations_.resize(static_cast<size_t>(n) * L.obs_size);
      batch_masks_.resize(static_cast<size_t>(n) * L.num_actions);
      for (int i = 0; i < n; ++i)
        observe(states[first + i], batch_observations_.data() + static_cast<size_t>(i) * L.obs_size,
                batch_masks_.data() + static_cast<size_t>(i) * L.num_actions);
      const std::span<int32_t> answers(batch_actions_.data() + first, static_cast<size_t>(n));
      policies_(batch_observations_, batch_masks_, n, answers);
      for (int i = 0; i < n; ++i) {
        check_legal(answers[i], batch_masks_.data() + static_cast<size_t>(i) * L.num_actions);
        gathered_.find(pack(states[first + i])).value = answers[i];
      }
    }
  }

  // A robot decision state as the game would show it to the robot: its observation and mask.
  void observe(const State<W>& s, float* observation, uint8_t* mask) {
    Observer& o = *observer_;
    const AssemblyLayout& L = o.layout;
    AssemblyEpisode ep;
    ep.mistakes_left = s.k;
    ep.delay_left = s.d;
    ep.held = static_cast<OpIndex>(s.held);
    AgentWork& h = ep.agent[index_of(Agent::human)];
    static constexpr Work kWorkOf[] = {Work::free, Work::start, Work::mistake, Work::rework, Work::hold, Work::wait};
    h.work = kWorkOf[s.h.kind];
    if (s.h.kind != kFree) {
      h.op = s.h.op;
      h.remaining = s.h.rem;
      h.length = s.h.kind == kStart || s.h.kind == kMistake ? dur_[1][s.h.op] : s.h.kind == kRework ? rework_[1][s.h.op] : 1;
    }
    for (int x = 0; x < n_; ++x) {
      OpStatus st = OpStatus::todo;
      if (s.done.test(x)) st = OpStatus::done, ++ep.done_count;
      else if (s.bad.test(x)) st = s.h.kind == kRework && s.h.op == x ? OpStatus::reworking : OpStatus::defective;
      else if ((s.h.kind == kStart || s.h.kind == kMistake) && s.h.op == x) st = OpStatus::active;
      o.status[x] = static_cast<uint8_t>(st);
      o.missing[x] = static_cast<int16_t>(pred_[x].minus(s.done).count());
    }
    const AssemblyBuffers b{o.status.data(), o.missing.data(), {observation, nullptr}, {mask, nullptr}};
    observe_assembly(L, ep, b);
  }




  // Every robot action at a robot decision; f(action, child, child_is_pending_node).
  template <class F>
  void for_robot_moves(const State<W>& s, F f) {
    const Instant now = instant(s);
    const bool to_pending = !alternating_ && s.h.kind == kFree;
    if (objective_ == Objective::worst_case) {
      const AssemblyAction a = robot_choice(s);
      f(a, robot_applied(s, a, now), to_pending);
      return;
    }
    for_every_robot_move(s, f);
  }




  int64_t advance(State<W> s, int depth, int& low) {
    const int32_t delta = run_to_next_instant(s);
    if (s.done == all_) return delta * unit_;
    const int64_t rest = value(s, depth + 1, low);
    if (rest >= kInf) return kInf;
    if (lexicographic_ && worst_of(rest) + delta >= kMaxPackedValue)
      throw StateLimit{fmt::format("makespans beyond {} time units: the exact programme stopped", kMaxPackedValue)};
    return delta * unit_ + rest;
  }

  // An upper bound on the time to go of this core's fixed robot (worst_case): a policy's or a
  // lookahead's, under the shield, or a rule's (StateBounds).
  int64_t work_bound(const State<W>& s) const { return policy_ || base_ ? this->shielded_work_bound(s) : rule_work_bound(s); }


  // A state's known interval [lower, upper] of the worst case's time to go, in one integer.
  static int64_t interval(int64_t lower, int64_t upper) { return lower << 32 | upper; }
  static constexpr int64_t kNoUpper = 0xFFFFFFFF;

  // `key`: pack(s), which the caller has at hand.
  bool within(const State<W>& s, const Key<W>& key, int64_t budget, int depth) {
    if (budget < 0) return false;
    if (depth > kMaxDepth)
      throw StateLimit{fmt::format("episodes longer than {} decisions: the exact programme stopped", kMaxDepth / 2)};
    const auto entry = [&] {
      bool fresh = false;
      auto& e = known_.insert(key, fresh);
      if (fresh) {
        e.value = interval(lower_bound(s), first_upper(s));  // first: an entry may have held another state
        if (++met_ > met_limit_)
          throw StateLimit{met_limit_ == kSearchStates * max_states_
                               ? fmt::format("more than {} states in all its questions: the threshold search stopped", met_limit_)
                               : fmt::format("a question met more than {} states: the threshold search stopped", met_limit_ - question_start_)};
      }
      return &e;
    };
    auto* e = entry();
    if ((e->value & kNoUpper) <= budget) return true;
    if ((e->value >> 32) > budget) return false;
    const int64_t before = met_;
    const bool ok = with_stack_room([&] { return within_expand(s, budget, depth); });
    e = entry();  // it may have moved (the cache grew) or given way to another meanwhile
    int64_t lower = e->value >> 32, upper = e->value & kNoUpper;
    if (ok) upper = std::min(upper, budget);
    else lower = std::max(lower, budget + 1);
    e->value = interval(lower, upper);
    e->work = static_cast<uint32_t>(std::min<int64_t>(int64_t{e->work} + met_ - before + 1, UINT32_MAX));
    return ok;
  }

  // What is known of a state's time to go before it is searched: for a fixed robot (a rule, or
  // a policy under the shield) its work_bound. For the robust objective, a rule's: from any
  // state the robot may play a rule for the rest of the episode (the shield allows it: a rule
  // never holds, and waits only with no work), so T_rob from s is at most the rule's worst
  // case, at most its work bound, plus a unit for a hold or wait of the robot's still under way
  // and one for a part held from the human now (the human may wait that unit for free while
  // the rule has no work; left_of counts neither).
  int64_t first_upper(const State<W>& s) const {
    if (objective_ == Objective::worst_case) return std::min(work_bound(s), kNoUpper);
    if (objective_ == Objective::robust) return std::min(rule_work_bound(s) + 2, kNoUpper);
    return kNoUpper;
  }

  // The decisions of expand(), asked a yes-or-no question. Every child is first looked up in the
  // cache, as chess programs do before searching any move ("enhanced transposition cutoffs"): one
  // already known to answer the question (a human move known to exceed the budget, a robot move
  // known to keep within it) answers it without a search, and those known to answer nothing
  // (a human move known to keep within, a robot move known to exceed) are not searched. Only the
  // rest are, in the order of the moves. The children wait on one stack for all depths (kids_).
  struct Kid {
    State<W> state;
    int64_t budget;
    Key<W> key;
  };
  bool within_expand(const State<W>& s, int64_t budget, int depth) {
    const bool robot_free = s.r.kind == kFree, human = human_decides(s);
    const size_t first = kids_.size();
    bool answered = false;
    // A child of this instant (a decision now) or of the next one; answered: it settles the question.
    const auto add = [&](State<W> c, bool now) {
      if (answered) return;
      int64_t b = budget;
      if (!now) {
        b -= run_to_next_instant(c);
        if (c.done == all_) {
          answered = human ? b < 0 : b >= 0;
          return;
        }
      }
      if (b < 0) {
        answered = human;
        return;
      }
      kids_.push_back({c, b, pack(c)});
      known_.prefetch(kids_.back().key);  // the lookups below then wait on memory together
    };
    if (human) {
      for_human_moves(s, [&](const HumanMove& m) { add(human_applied(s, m), !s.pending && robot_free); });
    } else {
      for_robot_moves(s, [&](const AssemblyAction&, const State<W>& child, bool to_pending) { add(child, to_pending); });
    }
    size_t kept = first;
    for (size_t i = first; i < kids_.size() && !answered; ++i) {
      if (const auto* e = known_.find(kids_[i].key)) {
        const int64_t lower = e->value >> 32, upper = e->value & kNoUpper, b = kids_[i].budget;
        if (human ? lower > b : upper <= b) answered = true;
        if (answered || (human ? upper <= b : lower > b)) continue;
      }
      if (kept != i) kids_[kept] = kids_[i];
      ++kept;
    }
    kids_.resize(answered ? first : kept);
    // Without a child that settles it, a human node is within unless a child is not, a robot node
    // is not unless a child is.
    bool result = answered ? !human : human;
    for (size_t i = first; i < kids_.size(); ++i) {
      const Kid k = kids_[i];  // a copy: the search below pushes onto kids_
      if (within(k.state, k.key, k.budget, depth + 1) != human) {
        result = !human;
        break;
      }
    }
    kids_.resize(first);
    return result;
  }



  int64_t expand(const State<W>& s, int depth, int& low) {
    const bool robot_free = s.r.kind == kFree;
    const bool maximise = objective_ != Objective::nominal;
    if (human_decides(s)) {
      // The human decides (first, under alternating turns; knowing the robot's choice, under
      // simultaneous turns). After it, the robot decides at the same instant if it is free.
      int64_t best = maximise ? -1 : kInf;
      int64_t cooperative = kInf;  // the value of the cooperative human's move
      int cooperative_rank = INT_MAX;
      for_human_moves(s, [&](const HumanMove& m) {
        const State<W> child = human_applied(s, m);
        const int64_t v = (!s.pending && robot_free) ? value(child, depth + 1, low) : advance(child, depth, low);
        if (!lexicographic_) {
          best = maximise ? std::max(best, v) : std::min(best, v);
          return;
        }
        best = std::max(best, worst_of(v));
        // The cooperative human: the correct start or rework of the longest remaining path,
        // else its one way to wait (priority_action, in the game).
        if (m.kind == kStart || m.kind == kRework) {
          const int r = cooperative_rank_[m.action.op];
          if (r < cooperative_rank) cooperative_rank = r, cooperative = v;
        } else if (m.kind == kWait && cooperative_rank == INT_MAX) {
          cooperative = v;
        }
      });
      if (!lexicographic_) return best;
      return best >= kInf || cooperative >= kInf ? kInf : best << 32 | cooperative_of(cooperative);
    }
    int64_t best = kInf;
    for_robot_moves(s, [&](const AssemblyAction&, const State<W>& child, bool to_pending) {
      best = std::min(best, to_pending ? value(child, depth + 1, low) : advance(child, depth, low));
    });
    return best;
  }

  bool lexicographic_ = false;  // robust: values are (worst, cooperative) pairs
  int64_t max_states_;  // the state limit of each table (gather() takes up to it, or half)
  Cache<W> known_;
  std::vector<Kid> kids_;  // within_expand's children not yet searched, of every depth
  // The threshold search's states met (a state met again after the cache gave it up counts
  // again), where its question began, and where it must stop.
  int64_t met_ = 0, question_start_ = 0, met_limit_ = 0;
  // worst_case past the state limit, and how many bounds stood in for searches.
  bool bound_past_limit_ = false;
  int64_t leaf_bounds_ = 0;
  int64_t proven_[2] = {0, 0};
  std::function<void(int64_t, const char*, int64_t)> on_question_;  // SolveRequest::on_question
  int64_t unit_ = 1;            // one time unit as a value
  std::vector<int> cooperative_rank_;
  std::vector<int> rank_;
  std::unique_ptr<Core<W>> base_;  // worst_case with lookahead: the core of the robot of one step less
  // The policy of worst_case, and the buffers it observes states through.
  struct Observer {
    explicit Observer(const AssemblyTask& t)
        : layout(t), status(layout.n), missing(layout.n), observation(layout.obs_size), mask(layout.num_actions) {}
    AssemblyLayout layout;
    std::vector<uint8_t> status;
    std::vector<int16_t> missing;
    std::vector<float> observation;
    std::vector<uint8_t> mask;
  };
  ObservedPolicy policy_;
  std::optional<Observer> observer_;
  // The batched policy, the states gathered for it and the robot's answers (gather()).
  ObservedPolicies policies_;
  // Every state gathered, with the robot's answer where it decides (value: the action index,
  // else -1). A flat table, not nodes: small allocations between the network's large buffers
  // kept the freed buffers from being reused (measured 8.5 KB of heap per state gathered).
  Table<W> gathered_{INT64_MAX};
  int64_t roots_ = 0;  // gathered as roots (a best_human root need not be a state of the table)
  bool gathering_full_ = false;
  std::vector<float> batch_observations_;
  std::vector<uint8_t> batch_masks_;
  std::vector<int32_t> batch_actions_;
  Table<W> table_;
  int64_t memoised_ = 0;
};

// The four sizes of state, behind one virtual interface.
struct AnyCore {
  virtual ~AnyCore() = default;
  // The objective's value and, for the robust one, the cooperative human's makespan with the
  // robust-then-fast robot (else kInf); each kInf when unbounded.
  virtual std::pair<int64_t, int64_t> value_from_start() = 0;
  virtual int64_t value_of(const AssemblyEpisode& ep, AssemblyView view) = 0;
  virtual int64_t lower_bound_of(const AssemblyEpisode& ep, AssemblyView view) = 0;
  virtual AssemblyAction best_robot(const AssemblyEpisode& ep, AssemblyView view, bool fastest, const AssemblyAction* preferred) = 0;
  virtual AssemblyAction best_human(const AssemblyEpisode& ep, AssemblyView view, const AssemblyAction& robot_now) = 0;
  virtual AssemblyAction fixed_robot(const AssemblyEpisode& ep, AssemblyView view) = 0;
  virtual int64_t threshold_value(int64_t lower, int64_t upper, ExactSolver::Narrow narrow) = 0;
  virtual int64_t threshold_states() const = 0;
  virtual int64_t leaf_bounds() const = 0;
  virtual std::pair<int64_t, int64_t> threshold_interval() const = 0;
  virtual int64_t states() const = 0;
};

template <int W>
struct CoreOf final : AnyCore {
  CoreOf(const AssemblyTask& t, const SolveRequest& r) : core(t, r) {}
  std::pair<int64_t, int64_t> value_from_start() override {
    int low = INT_MAX;
    core.gather(core.start());
    const int64_t v = core.value(core.start(), 0, low);
    return {core.worst_of(v), core.lexicographic() ? core.cooperative_of(v) : kInf};
  }
  int64_t lower_bound_of(const AssemblyEpisode& ep, AssemblyView view) override { return core.lower_bound(core.from_state(ep, view)); }
  int64_t value_of(const AssemblyEpisode& ep, AssemblyView view) override {
    int low = INT_MAX;
    core.gather(core.from_state(ep, view));
    return core.worst_of(core.value(core.from_state(ep, view), 0, low));
  }
  AssemblyAction best_robot(const AssemblyEpisode& ep, AssemblyView view, bool fastest, const AssemblyAction* preferred) override {
    return core.best_robot(core.from_state(ep, view), fastest, preferred);
  }
  AssemblyAction best_human(const AssemblyEpisode& ep, AssemblyView view, const AssemblyAction& robot_now) override {
    return core.best_human(core.from_state(ep, view), robot_now);
  }
  AssemblyAction fixed_robot(const AssemblyEpisode& ep, AssemblyView view) override {
    return core.robot_choice(core.from_state(ep, view));
  }
  int64_t threshold_value(int64_t lower, int64_t upper, ExactSolver::Narrow narrow) override {
    return core.threshold_value(lower, upper, narrow);
  }
  int64_t threshold_states() const override { return core.threshold_states(); }
  int64_t leaf_bounds() const override { return core.leaf_bounds(); }
  std::pair<int64_t, int64_t> threshold_interval() const override { return core.threshold_interval(); }
  int64_t states() const override { return core.states(); }
  Core<W> core;
};

}  // namespace

std::string too_large_for_exact(const AssemblyTask& task, const HumanBudget& budget) {
  if (task.size() > kMaxExactOps)
    return fmt::format("{} operations: the exact programme takes at most {}", task.size(), kMaxExactOps);
  for (const auto& op : task.operations)
    for (Agent a : kAgents)
      if (op.duration[a] > kMaxExactDuration || op.rework_time(a) > kMaxExactDuration)
        return fmt::format("operation '{}' lasts longer than {} time units, the exact programme's limit", op.id, kMaxExactDuration);
  if (budget.mistakes > kMaxExactMistakes || budget.delay > kMaxExactDelay)
    return fmt::format("budgets above {} mistakes or {} delay units are beyond the exact programme", kMaxExactMistakes, kMaxExactDelay);
  return {};
}

struct ExactSolver::Impl {
  SolveRequest request;
  std::string too_large;
  std::unique_ptr<AnyCore> core;
  std::optional<SolveResult> solved;  // solve() searches once
  // Why a search stopped part-way: the table then holds states still marked as in progress, so
  // the solver answers nothing more.
  std::string stopped;

  template <class F>
  auto guarded(F f) {
    if (!core) throw std::runtime_error(too_large);
    if (!stopped.empty()) throw std::runtime_error(stopped);
    try {
      return f();
    } catch (const StateLimit& e) {
      stopped = e.why;
      throw std::runtime_error(e.why);
    }
  }
};

ExactSolver::ExactSolver(const AssemblyTask& task, const SolveRequest& request) : impl_(std::make_unique<Impl>()) {
  impl_->request = request;
  impl_->too_large = too_large_for_exact(task, request.objective == Objective::nominal ? HumanBudget{} : request.budget);
  if (!impl_->too_large.empty()) return;
  const int words = (task.size() + 63) / 64;
  if (words == 1) impl_->core = std::make_unique<CoreOf<1>>(task, request);
  else if (words == 2) impl_->core = std::make_unique<CoreOf<2>>(task, request);
  else impl_->core = std::make_unique<CoreOf<4>>(task, request);
}

ExactSolver::~ExactSolver() = default;

SolveResult ExactSolver::solve() {
  if (impl_->solved) return *impl_->solved;
  SolveResult r;
  const auto begin = std::chrono::steady_clock::now();
  try {
    const auto [v, cooperative] = impl_->guarded([&] { return impl_->core->value_from_start(); });
    r.exact = true;
    r.value = v >= kInf ? kUnbounded : static_cast<int>(v);
    if (const int64_t bounded = impl_->core->leaf_bounds(); bounded > 0) {
      // Past the limit the search stood bounds in for values: the result is a bound, and the
      // table holds bounds, so the solver answers nothing more.
      r.exact = false;
      r.upper = r.value;
      r.lower = 0;
      r.why_not = impl_->stopped = fmt::format(
          "more than {} states: past them, {} states were bounded from the work left (an upper bound)", impl_->request.max_states, bounded);
    }
    if (impl_->request.objective == Objective::robust && v < kInf) r.fastest_cooperative = static_cast<int>(cooperative);
  } catch (const std::runtime_error& e) {
    r.why_not = e.what();
  }
  r.states = states();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  impl_->solved = r;
  return r;
}

int ExactSolver::lower_bound_of(const AssemblyGame& game) {
  return static_cast<int>(impl_->guarded([&] { return impl_->core->lower_bound_of(game.state(), game.view()); }));
}

int ExactSolver::value_of(const AssemblyGame& game) {
  const int64_t v = impl_->guarded([&] { return impl_->core->value_of(game.state(), game.view()); });
  return v >= kInf ? kUnbounded : static_cast<int>(v);
}

AssemblyAction ExactSolver::best_robot(const AssemblyGame& game, RobustTies ties) {
  return best_robot(game.state(), game.view(), ties);
}

AssemblyAction ExactSolver::best_robot(const AssemblyEpisode& ep, AssemblyView view, RobustTies ties) {
  return impl_->guarded([&] { return impl_->core->best_robot(ep, view, ties == RobustTies::fastest, nullptr); });
}

AssemblyAction ExactSolver::fixed_robot(const AssemblyGame& game) { return fixed_robot(game.state(), game.view()); }

AssemblyAction ExactSolver::fixed_robot(const AssemblyEpisode& ep, AssemblyView view) {
  if (impl_->request.objective != Objective::worst_case) throw std::logic_error("fixed_robot: the worst_case objective's robot");
  return impl_->guarded([&] { return impl_->core->fixed_robot(ep, view); });
}

AssemblyAction ExactSolver::robust_or(const AssemblyEpisode& ep, AssemblyView view, const AssemblyAction& preferred) {
  return impl_->guarded([&] { return impl_->core->best_robot(ep, view, true, &preferred); });
}

AssemblyAction ExactSolver::best_human(const AssemblyGame& game, AssemblyAction robot_now) {
  return best_human(game.state(), game.view(), robot_now);
}

AssemblyAction ExactSolver::best_human(const AssemblyEpisode& ep, AssemblyView view, AssemblyAction robot_now) {
  return impl_->guarded([&] { return impl_->core->best_human(ep, view, robot_now); });
}

SolveResult ExactSolver::root_value_between(int lower, int upper, Narrow narrow) {
  SolveResult r;
  const auto begin = std::chrono::steady_clock::now();
  try {
    if (impl_->request.objective == Objective::nominal)
      throw std::logic_error("the threshold search is for the robust and worst-case objectives");
    r.value = r.lower = r.upper = static_cast<int>(impl_->guarded([&] { return impl_->core->threshold_value(lower, upper, narrow); }));
    r.exact = true;
  } catch (const std::runtime_error& e) {
    r.why_not = e.what();
    r.lower = lower, r.upper = upper;
    if (impl_->core) {
      const auto [lo, hi] = impl_->core->threshold_interval();
      r.lower = std::max(lower, static_cast<int>(lo)), r.upper = std::min(upper, static_cast<int>(hi));
    }
  }
  r.states = impl_->core ? impl_->core->threshold_states() : 0;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return r;
}

int64_t ExactSolver::states() const { return impl_->core ? impl_->core->states() : 0; }

}  // namespace rarl

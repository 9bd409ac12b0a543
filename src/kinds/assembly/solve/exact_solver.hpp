#pragma once
// Exact values of an assembly task by dynamic programming over the reachable states of the
// game (docs/assembly-model.md, section 4), memoised, with the number of states reported:
//   nominal     T_nom: both agents controlled together, no mistakes, no delay
//   robust      T_rob(K, D): the least makespan a robot policy guarantees against every human
//               within the budgets (the human also chooses freely among correct work); and,
//               by the same programme, the robust-then-fast robot: among the moves that keep
//               the guarantee, the one soonest done with the cooperative human
//   worst_case  T_worst(pi): for a fixed robot rule, the largest makespan a human within the
//               budgets can force
// Values are time-to-go from a decision instant; they ignore max_time. The solver plays the
// same rules as the game and can answer, at any decision of a live game, what the optimal
// robot or the worst human would do, so plans are played through the game itself.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kinds/assembly/assembly_game.hpp"
#include "kinds/assembly/assembly_task.hpp"

namespace rarl {

enum class Objective : uint8_t { nominal, robust, worst_case };

// A robot rule the solver can replay: among the operations open to it (to start or to rework),
// the one with the lowest rank; it waits when none is open and never holds. Critical-path
// list scheduling and the nominal plan replayed are both such rules.
struct PriorityRule {
  std::vector<int> rank;  // [op]; lower goes first
};

// A robot policy of what the robot observes (a learned robot, played greedily): the action
// index it takes given its observation and action mask. It must be deterministic and legal.
using ObservedPolicy = std::function<int32_t(std::span<const float> observation, std::span<const uint8_t> mask)>;
// The same policy asked for n states at once ([n][observation] floats, [n][actions] masks, an
// action each): a learned robot answers a batch in one forward pass, where it spends most of a
// one-state call on overhead.
using ObservedPolicies =
    std::function<void(std::span<const float> observations, std::span<const uint8_t> masks, int n, std::span<int32_t> actions)>;

struct SolveRequest {
  Objective objective = Objective::robust;
  HumanBudget budget;                  // K and D (nominal ignores them)
  const PriorityRule* robot = nullptr;  // worst_case: the robot's rule, or
  // worst_case with `robot`: the rule improved by this many steps of lookahead. At each decision
  // the robot takes, among its moves under the shield (holds too, where the task allows them),
  // the one whose worst case with the robot of one step less playing after it is least (that
  // robot's own move where none is less); the rule at 0. Each step's programme has its own
  // table of max_states; none is bounded past the limit (bound_past_limit is ignored).
  int lookahead = 0;
  const ObservedPolicy* policy = nullptr;  // worst_case: the robot's policy, asked once per state
  // worst_case with `policy`, optional: the same policy batched. Before searching from a state,
  // the states reachable from it are gathered breadth first and the robot's decisions asked in
  // batches, so `policy` is not asked at all; past max_states the search stops at once, or with
  // bound_past_limit it goes on, asking `policy` for the states the gathering did not reach.
  const ObservedPolicies* policies = nullptr;
  int64_t max_states = 4'000'000;      // beyond this the solver gives up and says so
  // worst_case: past max_states, states not yet met are bounded instead of searched (from the
  // work left, see work_bound; sound for a rule and for a policy under the shield), so the
  // result is an upper bound (`upper`).
  bool bound_past_limit = false;
  // Optional, for a long search's progress: told, as the threshold search answers each question
  // "within `budget`?", the answer ("yes", "no", or "stopped" at the state limit) and the states
  // it has met so far.
  std::function<void(int64_t budget, const char* answer, int64_t states)> on_question;
  // robust and nominal: the robot's moves under the shield (robot_stalls in assembly_rules.hpp),
  // which must change no value: the tests solve with and without it.
  bool shield = false;
};

inline constexpr int kUnbounded = std::numeric_limits<int>::max();

struct SolveResult {
  bool exact = false;    // false: the state limit was reached (or the task is too large)
  int value = 0;         // time units; kUnbounded when the robot cannot guarantee completion
  int64_t states = 0;    // decision states explored (memoised)
  // robust: the makespan of the robust-then-fast robot with the cooperative human (its worst
  // case is `value`); empty when unbounded or for other objectives
  std::optional<int> fastest_cooperative;
  // When not exact, what is proven: robust_value_between's interval for T_rob; worst_case with
  // bound_past_limit: `upper` (a makespan the robot never exceeds; kUnbounded: none found)
  int lower = 0, upper = 0;
  double seconds = 0;
  std::string why_not;   // when not exact
};

// Whether the dynamic programme can represent the task at all (operations, durations, budgets).
std::string too_large_for_exact(const AssemblyTask& task, const HumanBudget& budget);

class ExactSolver {
 public:
  ExactSolver(const AssemblyTask& task, const SolveRequest& request);
  ~ExactSolver();
  ExactSolver(const ExactSolver&) = delete;
  ExactSolver& operator=(const ExactSolver&) = delete;

  // The value from the start of an episode, searched once (later calls return the same result).
  // Throws nothing; a failure is reported in the result.
  SolveResult solve();

  // At a decision of a live game of the same task and budgets: the time still to go under the
  // objective, and the action the optimal side would take. best_human under simultaneous
  // turns answers the robot's action of the same instant (the human knows it). Each throws
  // std::runtime_error when the task is too large or a search has reached the state limit.
  int value_of(const AssemblyGame& game);
  // A lower bound on that time to go, whatever either side does, with no search (the threshold
  // search's bound at each state it meets: the nominal relaxation, and what the human can still
  // waste by a mistake and its delay); for a task too large, the same exception.
  int lower_bound_of(const AssemblyGame& game);
  // The robust robot breaks ties between moves of equal worst case by taking the first tried
  // (work, then waiting, then holding), or the one soonest done with the cooperative human.
  enum class RobustTies { first, fastest };
  AssemblyAction best_robot(const AssemblyGame& game, RobustTies ties = RobustTies::first);
  AssemblyAction best_human(const AssemblyGame& game, AssemblyAction robot_now = {});
  // The same at a state held in other buffers (a batched game's).
  AssemblyAction best_robot(const AssemblyEpisode& ep, AssemblyView view, RobustTies ties = RobustTies::first);
  AssemblyAction best_human(const AssemblyEpisode& ep, AssemblyView view, AssemblyAction robot_now = {});
  // worst_case: the fixed robot's move at this state (the rule's, the policy's, or the rule's
  // with lookahead: SolveRequest::lookahead).
  AssemblyAction fixed_robot(const AssemblyGame& game);
  AssemblyAction fixed_robot(const AssemblyEpisode& ep, AssemblyView view);
  // `preferred` where it keeps the robust robot's worst case from this state, else the
  // robust-then-fast move (a rule corrected only where it would lose the guarantee).
  AssemblyAction robust_or(const AssemblyEpisode& ep, AssemblyView view, const AssemblyAction& preferred);

  // The root value alone, by threshold search between a lower bound and an upper one: often far
  // fewer states than solve(), which computes every state's value. `upper` must be proven:
  // for the robust objective (T_rob) a makespan some robot is known to guarantee (a rule's worst
  // case, exact or bounded); for worst_case (T_worst of a rule, or of a policy under the shield)
  // kUnbounded will do, as each state's work bound prunes the states whose time to go it proves
  // within the question's budget. The solver's other answers do not use it. Its memory holds
  // max_states states, giving up the cheapest to prove again past them; it stops once a question
  // has met twice as many, or the whole search eight times as many (`states`: those met, a
  // state met again after it was given up counted again). Where the search stops short,
  // `narrow` says which end its easier questions lower or raise.
  enum class Narrow { upper, lower };
  SolveResult root_value_between(int lower, int upper, Narrow narrow = Narrow::upper);

  int64_t states() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rarl

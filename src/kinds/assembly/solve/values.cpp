#include "kinds/assembly/solve/values.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "kinds/assembly/solve/baselines.hpp"
#include "kinds/assembly/solve/bounds.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"
#include "kinds/assembly/solve/milp.hpp"
#include "kinds/assembly/solve/nominal_search.hpp"
#include "kinds/assembly/solve/plan.hpp"

namespace rarl {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr int kLongestForTheProgramme = 5000;  // T_nom's lower bound, in time units

}  // namespace

ValueBounds nominal_makespan(const AssemblyTask& task, const ValueOptions& o, Schedule& plan) {
  const auto begin = Clock::now();
  ValueBounds v;
  const NominalBounds b = nominal_bounds(task);
  v.lower = b.lower;
  v.upper = b.upper();
  plan = b.best.schedule;
  if (b.closed()) {
    v.value = b.lower;
    const char* which = b.lower == b.critical_path ? "the critical path" : b.lower == b.load ? "the load bound" : "energetic reasoning";
    v.method = fmt::format("bounds meet: a list schedule reaches {}", which);
    v.seconds = since(begin);
    return v;
  }
  // Branch and bound on the schedule itself, a first second of it: it proves most products
  // whose bounds leave a gap at once, where the exact programme may take seconds (task times in
  // the hundreds) or stop; on the others the programme is tried, then the rest of the search.
  auto proven = [&](const NominalSearch& search, const char* which) {
    plan = search.best.schedule;
    v.upper = search.best.makespan;
    if (!search.proven) return false;
    v.value = v.lower = search.best.makespan;
    v.method = fmt::format("branch and bound{}, {} nodes", which, search.nodes);
    v.seconds = since(begin);
    return true;
  };
  const double first_seconds = std::min(1.0, o.search_seconds);
  const NominalSearch first = nominal_branch_and_bound(task, b.best, b.lower, o.search_nodes, first_seconds);
  if (proven(first, "")) return v;
  // The programme walks time one unit at a time: with makespans of thousands of units it only
  // fills its table (tens of seconds) before it stops, and is not tried.
  SolveRequest request;
  request.objective = Objective::nominal;
  request.max_states = o.max_states;
  ExactSolver solver(task, request);
  SolveResult exact;
  if (b.lower <= kLongestForTheProgramme) exact = solver.solve();
  else exact.why_not = fmt::format("not tried past {} time units", kLongestForTheProgramme);
  v.states = exact.states;
  if (exact.exact) {
    v.value = v.lower = exact.value;
    v.upper = exact.value;
    v.method = "dynamic programme";
    plan = play(planning_task(task), solver_robot(solver), solver_human(solver)).schedule;
    v.seconds = since(begin);
    return v;
  }
  const NominalSearch search = o.search_seconds > first_seconds
                                   ? nominal_branch_and_bound(task, first.best, b.lower, o.search_nodes, o.search_seconds - first_seconds,
                                                              /*probe=*/false)
                                   : first;
  if (proven(search, " (continued)")) return v;
  const std::string stopped = fmt::format("the branch and bound stopped after {:.1f} s", first.seconds + search.seconds);
  const MilpResult milp = solve_nominal_milp(task, search.best, b.lower, o.milp_seconds);
  v.lower = milp.lower;
  v.upper = milp.upper;
  plan = milp.plan.schedule;
  if (milp.lower == milp.upper) {
    v.value = milp.upper;
    v.method = fmt::format("MILP (CBC), optimal; {}; the dynamic programme stopped: {}", stopped, exact.why_not);
  } else {
    v.method = fmt::format("bounds: MILP (CBC) {}, gap {:.1f}%; {}; the dynamic programme stopped: {}", milp.status,
                           100.0 * (milp.upper - milp.lower) / milp.upper, stopped, exact.why_not);
  }
  v.seconds = since(begin);
  return v;
}

namespace {

BaselineValues baseline(const std::string& name, const AssemblyTask& task, const PriorityRule& rule, const ValueOptions& o) {
  const auto begin = Clock::now();
  BaselineValues b;
  b.name = name;
  b.nominal = cooperative_makespan(task, rule);
  SolveRequest request;
  request.objective = Objective::worst_case;
  request.budget = o.budget;
  request.robot = &rule;
  request.max_states = o.max_states;
  request.bound_past_limit = true;
  const SolveResult worst = ExactSolver(task, request).solve();
  if (worst.exact) b.worst = worst.value;
  else if (worst.upper > 0 && worst.upper < kUnbounded) b.worst_upper = worst.upper;
  b.states = worst.states;
  b.seconds = since(begin);
  return b;
}

// A proven lower bound on T_rob for the human's budgets in `o`, past the state limit: the exact
// value or the threshold search's proven lower end (0 when neither). The threshold search needs
// an upper end some rule is proven to achieve: the rules' exact worst cases for those budgets.
int robust_lower_bound(const AssemblyTask& task, const Schedule& nominal_plan, int nominal_lower, const ValueOptions& o) {
  SolveRequest request;
  request.budget = o.budget;
  request.max_states = o.max_states;
  const SolveResult whole = ExactSolver(task, request).solve();
  if (whole.exact) return static_cast<int>(whole.value);
  std::optional<int> upper;
  for (const BaselineValues& b : {baseline("critical-path", task, critical_path_rule(task), o),
                                  baseline("nominal-plan", task, plan_rule(task, nominal_plan), o)})
    if (b.worst && (!upper || *b.worst < *upper)) upper = b.worst;
  if (!upper) return 0;
  const SolveResult root = ExactSolver(task, request).robust_value_between(nominal_lower, *upper);
  return static_cast<int>(root.exact ? root.value : root.lower);
}

}  // namespace

AssemblyValues compute_values(const AssemblyTask& task_as_given, const ValueOptions& o) {
  const auto begin = Clock::now();
  // Plans are played through the game, whose human must have the budgets being solved for.
  AssemblyTask task = task_as_given;
  task.human = o.budget;
  AssemblyValues out;
  out.budget = o.budget;
  out.nominal = nominal_makespan(task, o, out.nominal_plan);

  out.baselines.push_back(baseline("critical-path", task, critical_path_rule(task), o));
  out.baselines.push_back(baseline("nominal-plan", task, plan_rule(task, out.nominal_plan), o));

  const auto robust_begin = Clock::now();
  SolveRequest request;
  request.budget = o.budget;
  request.max_states = o.max_states;
  auto solver = std::make_unique<ExactSolver>(task, request);
  const SolveResult robust = solver->solve();
  out.robust.states = robust.states;
  if (robust.exact) {
    out.robust.value = out.robust.lower = robust.value;
    out.robust.upper = robust.value;
    out.robust.method = "dynamic programme";
    out.robust_line = play(task, solver_robot(*solver), solver_human(*solver)).schedule;
    // The cooperative human never dawdles nor errs, so the task's own budgets do not bind it.
    out.robust_cooperative = play(task, solver_robot(*solver), rule_chooser(cooperative_human_rule(task), Agent::human)).end.t;
    out.fastest_cooperative = robust.fastest_cooperative;
  } else {
    // T_rob >= T_nom, and no worse than what any robot rule guarantees.
    out.robust.lower = out.nominal.lower;
    for (const auto& b : out.baselines)
      if (const auto w = b.worst ? b.worst : b.worst_upper; w && (!out.robust.upper || *w < *out.robust.upper)) out.robust.upper = w;
    std::string why = "the dynamic programme stopped: " + robust.why_not;
    // The root value alone, between those bounds, by threshold search: its upper end must be a
    // worst case some rule is proven to achieve (not only bounded).
    const bool exact_upper = out.robust.upper && std::any_of(out.baselines.begin(), out.baselines.end(), [&](const BaselineValues& b) {
                               return b.worst == out.robust.upper;
                             });
    if (exact_upper) {
      solver = std::make_unique<ExactSolver>(task, request);
      const SolveResult root = solver->robust_value_between(out.robust.lower, *out.robust.upper);
      out.robust.states += root.states;
      if (root.exact) {
        out.robust.value = out.robust.lower = *out.robust.upper = root.value;
        out.robust.method = fmt::format("threshold search, {} states; {}", root.states, why);
      } else {
        why += fmt::format("; the threshold search proved [{}, {}], then stopped: {}", root.lower, root.upper, root.why_not);
        out.robust.lower = root.lower;
        out.robust.upper = root.upper;
      }
    }
    // A human with less budget can do less (T_rob(K', D') <= T_rob(K, D) for K' <= K, D' <= D),
    // and the game with only one budget is often within the programme's reach where the whole
    // is not.
    std::string restricted;
    for (const HumanBudget less : {HumanBudget{0, o.budget.delay}, HumanBudget{o.budget.mistakes, 0}}) {
      if (out.robust.exact() || less == o.budget) continue;
      ValueOptions lesser = o;
      lesser.budget = less;
      AssemblyTask with_less = task;
      with_less.human = less;
      const int lower = robust_lower_bound(with_less, out.nominal_plan, out.nominal.lower, lesser);
      if (lower <= 0) continue;
      restricted += fmt::format("{}T_rob({}, {}) >= {}", restricted.empty() ? "" : ", ", less.mistakes, less.delay, lower);
      if (lower > out.robust.lower) out.robust.lower = lower;
      if (out.robust.upper && out.robust.lower == *out.robust.upper) out.robust.value = out.robust.lower;
    }
    if (!restricted.empty()) why += "; the human restricted: " + restricted;
    if (!out.robust.exact())
      out.robust.method = "bounds: below, T_nom's lower bound (or the threshold search's, or the value with the human restricted); "
                          "above, the best baseline's worst case (or the threshold search's); " + why;
    else if (!restricted.empty())
      out.robust.method = "bounds meet: the value with the human restricted reaches the best baseline's worst case; " + why;
  }
  out.robust.seconds = since(robust_begin);
  out.seconds = since(begin);
  return out;
}

}  // namespace rarl

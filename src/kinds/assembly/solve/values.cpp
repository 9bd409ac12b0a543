#include "kinds/assembly/solve/values.hpp"

#include <algorithm>
#include <chrono>
#include <memory>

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

void tell(const ValueOptions& o, const std::string& line) {
  if (o.progress) o.progress(line);
}
std::string states_text(int64_t states) {
  return states < 100'000 ? fmt::format("{} states", states) : fmt::format("{:.1f} M states", static_cast<double>(states) / 1e6);
}
// The threshold search's questions about `what`, told as they are answered.
std::function<void(int64_t, const char*, int64_t)> questions(const ValueOptions& o, const std::string& what) {
  if (!o.progress) return {};
  return [&o, what](int64_t budget, const char* answer, int64_t states) {
    o.progress(fmt::format("{} <= {}? {} ({} so far)", what, budget, answer, states_text(states)));
  };
}
}  // namespace

std::string value_text(const ValueBounds& v) {
  if (v.value) return std::to_string(*v.value);
  return v.upper ? fmt::format("{} to {}", v.lower, *v.upper) : fmt::format(">= {}", v.lower);
}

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
  NominalSearch first = nominal_branch_and_bound(task, b.best, b.lower, o.search_nodes, first_seconds);
  if (proven(first, "")) return v;
  // What is left open is worth the many list schedules nominal_bounds leaves out: a better start
  // for the rest of the search, and the upper end if nothing closes the gap.
  if (TimedPlan more = list_schedule(task, kMoreOrders, 4, b.lower); more.makespan < first.best.makespan) {
    first.best = std::move(more);
    plan = first.best.schedule;
    v.upper = first.best.makespan;
  }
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
  request.on_question = questions(o, fmt::format("the {} rule's worst case", name));
  // The root value alone first: the threshold search needs a half to a fifth of the programme's
  // states (the study's 50-operation product: 22 M against 43 M). Stopped, the programme bounds
  // the states past the limit for an upper bound.
  const SolveResult root = ExactSolver(task, request).root_value_between(0, kUnbounded);
  b.states = root.states;
  if (root.exact) {
    b.worst = root.value;
  } else {
    request.bound_past_limit = true;
    const SolveResult worst = ExactSolver(task, request).solve();
    b.states += worst.states;
    if (worst.exact) b.worst = worst.value;
    else if (const int upper = std::min(worst.upper, root.upper); upper > 0 && upper < kUnbounded) b.worst_upper = upper;
  }
  b.seconds = since(begin);
  tell(o, fmt::format("the {} rule's worst case: {} ({:.1f} s)", name,
                      b.worst ? std::to_string(*b.worst) : b.worst_upper ? fmt::format("at most {}", *b.worst_upper) : "unbounded", b.seconds));
  return b;
}

// T_rob for the human's budgets in `o`: the programme; past its state limit, the interval from
// T_nom's lower bound to the best rule's worst case (exact, or its proven bound: a makespan
// some robot guarantees either way), narrowed by the threshold search for the root value
// alone, its proven interval if it stops too. `why` says what stopped.
struct RobustSearch {
  ValueBounds bounds;
  std::string why;
  std::unique_ptr<ExactSolver> programme;  // its table, when the programme was exact
  SolveResult whole;                       // the programme's result
};

// `with_table`: the programme first, whose table plays the robust robot; without, where only the
// value is wanted (the restricted games), the threshold search alone.
RobustSearch search_robust(const AssemblyTask& task, const std::vector<BaselineValues>& baselines, int nominal_lower,
                           const ValueOptions& o, ExactSolver::Narrow narrow, bool with_table) {
  RobustSearch r;
  const std::string what = fmt::format("T_rob({}, {})", o.budget.mistakes, o.budget.delay);
  SolveRequest request;
  request.budget = o.budget;
  request.max_states = o.max_states;
  ValueBounds& v = r.bounds;
  if (with_table) {
    r.programme = std::make_unique<ExactSolver>(task, request);
    r.whole = r.programme->solve();
    v.states = r.whole.states;
    tell(o, fmt::format("{}: the dynamic programme {} ({}, {:.1f} s)", what, r.whole.exact ? "is exact" : "stopped",
                        states_text(r.whole.states), r.whole.seconds));
    if (r.whole.exact) {
      v.value = v.lower = static_cast<int>(r.whole.value);
      v.upper = v.value;
      v.method = "dynamic programme";
      return r;
    }
    r.programme.reset();  // its memory goes, as the threshold search needs its own
    r.why = "the dynamic programme stopped: " + r.whole.why_not;
  }
  // T_rob >= T_nom, and no worse than what any robot rule guarantees.
  v.lower = nominal_lower;
  for (const auto& b : baselines)
    if (const auto w = b.worst ? b.worst : b.worst_upper; w && (!v.upper || *w < *v.upper)) v.upper = w;
  if (!v.upper) return r;
  tell(o, fmt::format("{}: the threshold search between {} and {}", what, v.lower, *v.upper));
  request.on_question = questions(o, what);
  const SolveResult root = ExactSolver(task, request).root_value_between(v.lower, *v.upper, narrow);
  v.states += root.states;
  if (root.exact) {
    v.value = v.lower = *v.upper = static_cast<int>(root.value);
    v.method = fmt::format("threshold search, {} states{}{}", root.states, r.why.empty() ? "" : "; ", r.why);
  } else {
    r.why += fmt::format("{}the threshold search proved [{}, {}], then stopped: {}", r.why.empty() ? "" : "; ", root.lower, root.upper, root.why_not);
    v.lower = root.lower;
    v.upper = root.upper;
  }
  tell(o, fmt::format("{}: {} ({:.1f} s)", what, value_text(v), root.seconds));
  return r;
}

std::vector<BaselineValues> baselines_of(const AssemblyTask& task, const Schedule& nominal_plan, const ValueOptions& o) {
  return {baseline("critical-path", task, critical_path_rule(task), o),
          baseline("nominal-plan", task, plan_rule(task, nominal_plan), o)};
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
  tell(o, fmt::format("T_nom: {} ({:.1f} s)", value_text(out.nominal), out.nominal.seconds));

  out.baselines = baselines_of(task, out.nominal_plan, o);

  const auto robust_begin = Clock::now();
  RobustSearch robust = search_robust(task, out.baselines, out.nominal.lower, o, ExactSolver::Narrow::upper, true);
  out.robust = robust.bounds;
  if (robust.programme) {
    ExactSolver& solver = *robust.programme;
    out.robust_line = play(task, solver_robot(solver), solver_human(solver)).schedule;
    // The cooperative human never dawdles nor errs, so the task's own budgets do not bind it.
    out.robust_cooperative = play(task, solver_robot(solver), rule_chooser(cooperative_human_rule(task), Agent::human)).end.t;
    out.fastest_cooperative = robust.whole.fastest_cooperative;
  } else if (!out.robust.exact()) {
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
      // The rules' worst cases against the whole budget bound this game's from above too, and
      // only its lower end is used: its own baselines would cost two searches each for nothing.
      const ValueBounds r = search_robust(with_less, out.baselines, out.nominal.lower, lesser, ExactSolver::Narrow::lower, false).bounds;
      if (!r.exact() && r.lower <= out.nominal.lower) continue;  // it learnt nothing
      restricted += fmt::format("{}T_rob({}, {}) >= {}", restricted.empty() ? "" : ", ", less.mistakes, less.delay, r.lower);
      if (r.lower > out.robust.lower) out.robust.lower = r.lower;
      if (out.robust.upper && out.robust.lower == *out.robust.upper) out.robust.value = out.robust.lower;
    }
    if (!restricted.empty()) robust.why += "; the human restricted: " + restricted;
    if (!out.robust.exact())
      out.robust.method = "bounds: below, T_nom's lower bound (or the threshold search's, or the value with the human restricted); "
                          "above, the best baseline's worst case (or the threshold search's); " + robust.why;
    else
      out.robust.method = "bounds meet: the value with the human restricted reaches the best baseline's worst case; " + robust.why;
  }
  out.robust.seconds = since(robust_begin);
  out.seconds = since(begin);
  return out;
}

}  // namespace rarl

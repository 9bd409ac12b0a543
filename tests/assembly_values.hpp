#pragma once
// Exact values for tests: the solver's answer, which must be exact.
#include <gtest/gtest.h>

#include "kinds/assembly/solve/exact_solver.hpp"

namespace rarl::testing {

inline int exact_value(const AssemblyTask& t, Objective objective, HumanBudget budget = {}, const PriorityRule* robot = nullptr) {
  SolveRequest r;
  r.objective = objective;
  r.budget = budget;
  r.robot = robot;
  const SolveResult res = ExactSolver(t, r).solve();
  EXPECT_TRUE(res.exact) << res.why_not;
  return res.value;
}

inline int nominal(const AssemblyTask& t) { return exact_value(t, Objective::nominal); }
inline int robust(const AssemblyTask& t, int k, int d) { return exact_value(t, Objective::robust, {k, d}); }
inline int worst(const AssemblyTask& t, const PriorityRule& rule, int k, int d) {
  return exact_value(t, Objective::worst_case, {k, d}, &rule);
}

}  // namespace rarl::testing

#include "kinds/assembly/assembly_teacher.hpp"

#include <stdexcept>

#include "kinds/assembly/solve/baselines.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"

namespace rarl {

AssemblyTeacher::AssemblyTeacher(const std::vector<AssemblyTask>& products, const std::string& kind, int64_t max_states) {
  if (kind != "exact" && kind != "critical-path" && kind != "mixed" && kind != "guided" && kind != "lookahead" &&
      kind != "lookahead2")
    throw std::invalid_argument("no teacher named " + kind);
  guided_ = kind == "guided";
  lookahead_ = kind == "lookahead" ? 1 : kind == "lookahead2" ? 2 : 0;
  for (const AssemblyTask& t : products) {
    const PriorityRule critical_path = critical_path_rule(t);  // taught, or what the lookahead improves
    std::unique_ptr<ExactSolver> solver;
    if (kind != "critical-path") {
      SolveRequest r;
      r.budget = t.human;
      r.max_states = max_states;
      if (lookahead_ > 0) r.objective = Objective::worst_case, r.robot = &critical_path, r.lookahead = lookahead_;
      solver = std::make_unique<ExactSolver>(t, r);
      if (!solver->solve().exact) solver.reset();  // past the limit: its memory goes with it
    }
    // The rule teaches where no search does (mixed, lookahead), everywhere (critical-path, guided).
    const bool rule = kind == "critical-path" || guided_ || ((kind == "mixed" || lookahead_ > 0) && !solver);
    ranks_.push_back(rule ? critical_path.rank : std::vector<int>{});
    solvers_.push_back(std::move(solver));
  }
}

AssemblyTeacher::~AssemblyTeacher() = default;

int AssemblyTeacher::products_taught() const {
  int n = 0;
  for (size_t p = 0; p < solvers_.size(); ++p) n += solvers_[p] || !ranks_[p].empty();
  return n;
}

// The teacher's move at game i's robot decision, in its product's own actions; throws
// std::runtime_error where an exact search did not reach the state within its limit.
AssemblyAction AssemblyTeacher::move_of(const AssemblyVecGame& batch, int game) {
  const AssemblyEpisode& ep = batch.episode(game);
  const int product = batch.product(game);
  if (solvers_[product] && lookahead_ > 0) return solvers_[product]->fixed_robot(ep, batch.view(game));
  if (solvers_[product] && !guided_) return solvers_[product]->best_robot(ep, batch.view(game), ExactSolver::RobustTies::fastest);
  const AssemblyAction rule = priority_action({batch.layout(game), ep, batch.view(game), batch.robot_mask(game), {}}, ranks_[product]);
  return solvers_[product] ? solvers_[product]->robust_or(ep, batch.view(game), rule) : rule;
}

void AssemblyTeacher::label(const AssemblyVecGame& batch, std::span<int32_t> expert) {
  const int A = batch.num_actions(), slots = batch.num_agents();
  for (int i = 0; i < batch.num_games(); ++i) {
    expert[i] = -1;
    const AssemblyEpisode& ep = batch.episode(i);
    const int p = batch.product(i);
    if ((!solvers_[p] && ranks_[p].empty()) || ep.over() || !ep.decides(Agent::robot)) continue;
    try {
      const int32_t a = batch.batch_action(move_of(batch, i));
      if (batch.action_masks()[(static_cast<size_t>(i) * slots) * A + a]) expert[i] = a;
    } catch (const std::runtime_error&) {
      // a state the search did not reach within its limit: no label
    }
  }
}

}  // namespace rarl

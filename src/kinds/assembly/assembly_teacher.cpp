#include "kinds/assembly/assembly_teacher.hpp"

#include <stdexcept>

#include "kinds/assembly/solve/exact_solver.hpp"

namespace rarl {

AssemblyTeacher::AssemblyTeacher(const std::vector<AssemblyTask>& products, int64_t max_states) {
  for (const AssemblyTask& t : products) {
    SolveRequest r;
    r.budget = t.human;
    r.max_states = max_states;
    auto solver = std::make_unique<ExactSolver>(t, r);
    if (!solver->solve().exact) solver.reset();  // past the limit: its memory goes with it
    solvers_.push_back(std::move(solver));
  }
}

AssemblyTeacher::~AssemblyTeacher() = default;

int AssemblyTeacher::products_taught() const {
  int n = 0;
  for (const auto& s : solvers_) n += s != nullptr;
  return n;
}

void AssemblyTeacher::label(const AssemblyVecGame& batch, std::span<int32_t> expert) {
  const int A = batch.num_actions(), slots = batch.num_agents();
  for (int i = 0; i < batch.num_games(); ++i) {
    expert[i] = -1;
    ExactSolver* solver = solvers_[batch.product(i)].get();
    const AssemblyEpisode& ep = batch.episode(i);
    if (!solver || ep.over() || !ep.decides(Agent::robot)) continue;
    try {
      const int32_t a = batch.batch_action(solver->best_robot(ep, batch.view(i), ExactSolver::RobustTies::fastest));
      if (batch.action_masks()[(static_cast<size_t>(i) * slots) * A + a]) expert[i] = a;
    } catch (const std::runtime_error&) {
      // a state the search did not reach within its limit: no label
    }
  }
}

}  // namespace rarl

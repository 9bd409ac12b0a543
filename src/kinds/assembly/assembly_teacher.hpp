#pragma once
// The exact programme as a teacher (train.teach): for each product of a run within the exact
// frontier, the robust-then-fast robot (T_rob in the worst case, among those moves the soonest
// done with the cooperative human) names its move at every robot decision the learner meets
// (DAgger: the learner's own states, labelled by the expert), and the learner's loss adds the
// cross-entropy to it. Products past train.teach_states get no labels.
#include <memory>
#include <span>
#include <vector>

#include "kinds/assembly/assembly_task.hpp"
#include "kinds/assembly/assembly_vec_game.hpp"

namespace rarl {

class ExactSolver;

class AssemblyTeacher {
 public:
  // One solver per product (the batch's product order); each searched once, here.
  AssemblyTeacher(const std::vector<AssemblyTask>& products, int64_t max_states);
  ~AssemblyTeacher();

  // expert[game]: the expert's move at each game's robot decision, as the batch's action index;
  // -1 where the robot does not decide, the product has no solver, or the shield leaves the move out.
  void label(const AssemblyVecGame& batch, std::span<int32_t> expert);

  int products_taught() const;

 private:
  std::vector<std::unique_ptr<ExactSolver>> solvers_;  // null: past the limit
};

}  // namespace rarl

#pragma once
// A teacher for the robot (train.teach, DAgger): at every robot decision the learner meets, the
// teacher names its move and the learner's loss adds the cross-entropy to it.
//   exact          for each product within the exact frontier, the robust-then-fast robot (T_rob
//                  in the worst case, among those moves the soonest done with the cooperative
//                  human); products past train.teach_states get no labels
//   critical-path  the critical-path rule (baselines.hpp), on every product of any size: a
//                  start a generalist can hold to where no exact programme runs
//   mixed          the exact robot on the products within train.teach_states, the rule on the others
//   guided         the rule's move on every product, except, on those within train.teach_states,
//                  where the rule's move would lose the exact robot's worst case from that state:
//                  there the exact robot's (the exact robot is indifferent among many moves, and
//                  what it picks among them does not carry over to other products; the rule does)
//   lookahead      the critical-path rule improved by one step of lookahead (SolveRequest::
//   lookahead2     lookahead; two steps), on the products whose worst case with it is searched
//                  within train.teach_states, the rule on the others: its moves depart from the
//                  rule's only where they lower the worst case with the rule (or the robot of
//                  one step less) playing after them
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "kinds/assembly/assembly_task.hpp"
#include "kinds/assembly/assembly_vec_game.hpp"

namespace rarl {

class ExactSolver;

class AssemblyTeacher {
 public:
  // One teacher per product (the batch's product order); each exact one searched once, here.
  // `kind`: exact, critical-path, mixed or guided.
  AssemblyTeacher(const std::vector<AssemblyTask>& products, const std::string& kind, int64_t max_states);
  ~AssemblyTeacher();

  // expert[game]: the teacher's move at each game's robot decision, as the batch's action index;
  // -1 where the robot does not decide, the product has no teacher, or the shield leaves the move out.
  void label(const AssemblyVecGame& batch, std::span<int32_t> expert);

  int products_taught() const;

 private:
  AssemblyAction move_of(const AssemblyVecGame& batch, int game);

  // Per product: its exact robot (null: none, or past the limit); its rule's ranks (empty: none).
  std::vector<std::unique_ptr<ExactSolver>> solvers_;
  std::vector<std::vector<int>> ranks_;
  bool guided_ = false;
  int lookahead_ = 0;  // lookahead, lookahead2: the rule's steps of lookahead
};

}  // namespace rarl

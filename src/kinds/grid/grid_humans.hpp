#pragma once
// The grid's human models for robustness evaluation: who the robot may meet in a workcell.
//   trained          the adversary trained with the robot (from the run)
//   random           uniform random actions
//   wrong-terminal[:ID]  shortest path to a wrong product (default: the non-designated terminal
//                    the human is paid most for; 10 in the case study)
//   noisy-expert[:EPS]   shortest path to the designated terminal with probability 1 - EPS
//                    (default 0.1), a random action otherwise
//   yielding[:N]     heads for the wrong product wrong-terminal would; after being blocked N
//                    times (default 3) it gives way and heads for the correct product
//   turn-back        heads for that wrong product; once blocked, walks back to its start and
//                    from there heads for the correct product
//   stubborn         waits
//   scripted:ACTIONS a fixed action string (then waits)
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "kinds/grid/grid_game.hpp"

namespace rarl {

class Policy;

class GridHuman {
 public:
  virtual ~GridHuman() = default;
  virtual void reset() {}
  virtual GridAction act(const GridGame& game) = 0;
  const std::string& name() const { return name_; }

 protected:
  explicit GridHuman(std::string name) : name_(std::move(name)) {}

 private:
  std::string name_;
};

// Parses a model spec (see above); `trained` may be null when the run has no human learner.
// Bad specs are InputErrors naming `source` (e.g. "--human").
std::unique_ptr<GridHuman> make_grid_human(std::string_view spec, const GridTask& task, Policy* trained,
                                             bool greedy, uint64_t seed, const std::string& source);

// The action along a shortest path (through open cells, ignoring the other agent) from `cell`
// to `target`; wait when there or when no path exists.
GridAction shortest_path_action(const GridLayout& layout, const std::vector<int>& distance_to_target, int cell);
std::vector<int> distances_to(const GridLayout& layout, int target_cell);

}  // namespace rarl

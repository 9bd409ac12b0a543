#pragma once
// What a kind gives the trainer for one run: the batch of games it learns on, the input of the
// network, the kind's words for how an episode ended, and an opponent that answers the robot
// as it is being trained (the assembly's worst-case human), if the run has one.
#include <functional>
#include <span>
#include <memory>
#include <string>
#include <string_view>

#include "core/batched_game.hpp"
#include "core/json.hpp"
#include "core/observation_shape.hpp"

namespace rarl {

// Which share of a data-parallel run (rl/collective.hpp) one rank plays: its games, and its
// learner's sampling, are seeded apart (rank 0 as a run of one process), and where the run trains
// across products each rank plays its own share of them.
struct RankShare {
  int rank = 0, ranks = 1;
  uint64_t seed(uint64_t run_seed) const { return run_seed + 1000000007ull * static_cast<uint64_t>(rank); }
};

// Meets the robot as it is now: the trainer hands it the robot's latest policy at the start and
// every train.oracle_every iterations, logs whether it answered exactly, and keeps in each
// checkpoint the policy it answers, so a resumed run meets the same opponent.
class TrainingOpponent {
 public:
  virtual ~TrainingOpponent() = default;
  virtual void refresh(std::string_view robot_policy) = 0;  // Policy::save_policy bytes
  virtual const std::string& policy() const = 0;            // the policy it answers now
  virtual bool stopped() const = 0;  // its last answer was cut short (it fell back on another human)
};

struct TrainingGames {
  std::unique_ptr<BatchedGame> batch;
  ObservationShape shape;
  // Adds to the metrics line of an episode that ended in game `game` what it came to for `slot`
  // (the grid: the terminal reached; an assembly: the makespan).
  std::function<void(int game, int slot, Json& line)> describe;
  std::shared_ptr<TrainingOpponent> opponent;  // null: the run has none
  // The kind's expert for the robot (train.teach): its move at each game's current state, as an
  // action index, or -1 where it has none; empty: the kind has no teacher.
  std::function<void(std::span<int32_t> expert)> teacher;
  // Told at the start of every iteration (a resumed run's first included) the share of the run
  // done, so that what the games draw may follow it (train.curriculum); empty: nothing follows.
  std::function<void(double progress)> curriculum;
};

}  // namespace rarl

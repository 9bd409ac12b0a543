#pragma once
// The ranks of one data-parallel run, as every layer sees them: what they reduce together. The
// rendezvous and the implementation (PyTorch's c10d) are rl/collective.hpp's.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace rarl {

// Another rank died or stopped answering within the timeout: training on this rank cannot go on.
struct RanksLost : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Collective {
 public:
  virtual ~Collective() = default;
  virtual int rank() const = 0;
  virtual int world_size() const = 0;
  // In place, over every rank; each throws RanksLost naming `what` when a rank is gone.
  virtual void sum(std::span<float> values, const char* what) = 0;
  virtual void sum(std::span<double> values, const char* what) = 0;
  virtual void max(std::span<int64_t> values, const char* what) = 0;
  // Rank 0's bytes, on every rank.
  virtual void broadcast(std::string& bytes, const char* what) = 0;
  // Seconds spent in the calls above so far (waiting for the slowest rank included).
  virtual double seconds() const = 0;
  // Blocks until every rank has called it, however long the others take, as long as each is
  // alive: a rank whose heartbeat (every second, from joining on) stops for the timeout is lost
  // (RanksLost naming it). For work of unknown length between reductions (a study's runs).
  virtual void wait_for_all(const char* what) = 0;
};

}  // namespace rarl

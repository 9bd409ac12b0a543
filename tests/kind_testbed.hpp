#pragma once
// What each kind's tests give the conformance suite every kind runs (test_kinds.cpp, after
// OpenSpiel's basic_tests): the games to play, covering its rule settings, and a plain second
// implementation of its rules to play beside them. A kind's testbed registers itself
// (grid_testbed.cpp, assembly_testbed.cpp); the suite fails for a registered kind without one.
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "core/kind.hpp"

namespace rarl::testing {

// One episode of a kind's plain reference, driven as an Environment is.
class ReferencePlay {
 public:
  virtual ~ReferencePlay() = default;
  virtual void reset() = 0;
  virtual void step(std::span<const int32_t> actions) = 0;  // actions[index_of(a)] for the live agents
  virtual std::vector<Agent> agents() const = 0;              // live
  virtual bool decides(Agent a) const = 0;
  virtual std::vector<float> observation(Agent a) const = 0;
  virtual std::vector<uint8_t> mask(Agent a) const = 0;       // empty: the kind has no masks
  virtual double reward(Agent a) const = 0;                   // of the last step
  virtual bool terminated(Agent a) const = 0;
  virtual bool truncated(Agent a) const = 0;
};

struct ConformanceCase {
  std::string label;  // a test name: letters, digits and '_'
  TaskFile task;
  PlaySettings settings;  // for make_batch and make_environment alike
  // The reference of this case's game; null where the kind has none for it (a scripted human).
  std::function<std::unique_ptr<ReferencePlay>()> reference;
};

inline void PrintTo(const ConformanceCase& c, std::ostream* os) { *os << c.label; }

struct TestbedRegisterer {
  TestbedRegisterer(std::string kind, std::function<std::vector<ConformanceCase>()> cases);
};

// The kinds that have a testbed, and every case of every testbed.
std::vector<std::string> kinds_with_testbeds();
std::vector<ConformanceCase> conformance_cases();

}  // namespace rarl::testing

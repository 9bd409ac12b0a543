#pragma once
// Scripted humans of the assembly game: who the robot may meet in a workcell, as functions of
// the shared state. The batched game plays one itself when the robot learns alone (train
// --mode single, with the cooperative human) and evaluation plays them against trained robots.
//   cooperative   among the correct starts and reworks open to it, the operation with the
//                 longest remaining path; never waits while work is open; no mistakes
//   random        uniform over its legal actions (within the budgets, which the mask enforces)
//   sloppy[:P]    a mistake (an out-of-order start) with probability P while its mistake
//                 budget lasts, else cooperative (P = 0.2)
//   slow[:P]      waits with probability P while its delay budget lasts and work is open, else
//                 cooperative (P = 1: it uses its whole delay budget)
// Nothing here allocates after construction.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kinds/assembly/assembly_rules.hpp"
#include "util/random.hpp"

namespace rarl {

// One decision of one agent: the state, its mask, and under simultaneous turns the robot's
// action of the same instant (a human chooses knowing it), else wait.
struct AssemblyDecision {
  const AssemblyLayout& layout;
  const AssemblyEpisode& ep;
  AssemblyView view;
  std::span<const uint8_t> mask;  // of the deciding agent
  AssemblyAction robot_now;
};

// Among the operations open to the deciding agent (a correct start or a rework), the one of lowest rank,
// skipping the one the robot takes at the same instant; else wait. A human that may not wait
// (work is open, no delay left) while the robot takes its only work reaches for the same part,
// the wait it is allowed (it loses); failing that, its first legal action.
AssemblyAction priority_action(const AssemblyDecision& d, std::span<const int> rank);

class ScriptedHuman {
 public:
  virtual ~ScriptedHuman() = default;
  virtual AssemblyAction act(const AssemblyDecision& d, SplitMix64& rng) const = 0;
  const std::string& name() const { return name_; }

 protected:
  explicit ScriptedHuman(std::string name) : name_(std::move(name)) {}

 private:
  std::string name_;
};

// Parses a spec (above). Throws std::invalid_argument with the reason on an unknown name or a
// bad parameter.
std::unique_ptr<ScriptedHuman> make_scripted_human(std::string_view spec, const AssemblyTask& task);
inline constexpr const char* kScriptedHumanNames = "cooperative, random, sloppy[:P], slow[:P]";

}  // namespace rarl

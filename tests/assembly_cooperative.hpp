#pragma once
// The best a robot can do with the cooperative human, by exhaustive search over the robot's
// actions in the game itself (the human's choices are fixed): what a robot that learns with
// the cooperative human should reach. For tiny tasks only.
#include <algorithm>
#include <memory>

#include "kinds/assembly/assembly_game.hpp"
#include "kinds/assembly/assembly_humans.hpp"

namespace rarl::testing {

class BestWithCooperative {
 public:
  explicit BestWithCooperative(const AssemblyTask& task)
      : human_(make_scripted_human("cooperative", task)), start_(task) {}

  // The least makespan; searches below `bound` (a known makespan, e.g. a baseline's, + 1).
  int value(int bound) {
    best_ = bound;
    search(start_);
    return best_;
  }

 private:
  void search(const AssemblyGame& g) {
    if (g.state().t >= best_) return;
    if (g.over()) {
      if (g.state().terminated) best_ = g.state().t;
      return;
    }
    if (!g.decides(Agent::robot)) {
      AssemblyGame next = g;
      next.step({}, human(g, {}));
      search(next);
      return;
    }
    const auto mask = g.mask(Agent::robot);
    for (int i = 0; i < g.layout().num_actions; ++i) {
      if (!mask[i]) continue;
      const AssemblyAction r = action_at(i, g.layout().n);
      AssemblyGame next = g;
      next.step(r, g.decides(Agent::human) ? human(g, r) : AssemblyAction{});
      search(next);
    }
  }

  AssemblyAction human(const AssemblyGame& g, AssemblyAction robot_now) {
    return human_->act({g.layout(), g.state(), g.view(), g.mask(Agent::human), robot_now}, rng_);
  }

  std::unique_ptr<ScriptedHuman> human_;
  AssemblyGame start_;
  SplitMix64 rng_;
  int best_ = 0;
};

}  // namespace rarl::testing

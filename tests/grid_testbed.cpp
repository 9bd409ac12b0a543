// The grid's testbed for the conformance suite: both example tasks, every mode, and each value of
// every rule setting (the full product of the settings is the grid's own random-play harness,
// test_random_play.cpp), played beside the plain reference of reference_game.hpp.
#include <array>

#include "kind_testbed.hpp"
#include "reference_game.hpp"
#include "test_tasks.hpp"

namespace rarl::testing {
namespace {

class GridReference final : public ReferencePlay {
 public:
  GridReference(GridTask task, GridMode mode) : task_(std::move(task)), mode_(mode), game_(task_, mode_) {}

  void reset() override {
    game_.reset();
    last_ = {};
  }
  void step(std::span<const int32_t> actions) override {
    const auto action = [&](Agent a) { return game_.acts(index_of(a)) ? static_cast<GridAction>(actions[index_of(a)]) : GridAction::wait; };
    last_ = game_.step(action(Agent::robot), action(Agent::human));
  }
  std::vector<Agent> agents() const override {
    std::vector<Agent> live;
    for (Agent a : kAgents)
      if (game_.acts(index_of(a))) live.push_back(a);
    return live;
  }
  bool decides(Agent a) const override { return game_.acts(index_of(a)); }
  std::vector<float> observation(Agent a) const override { return game_.observation(index_of(a)); }
  std::vector<uint8_t> mask(Agent) const override { return {}; }
  double reward(Agent a) const override { return last_[index_of(a)].reward; }
  bool terminated(Agent a) const override { return game_.terminated() || (last_[index_of(a)].events & kDone); }
  bool truncated(Agent) const override { return game_.truncated(); }

 private:
  GridTask task_;
  GridMode mode_;
  ReferenceGame game_;
  std::array<ReferenceGame::Record, kNumAgents> last_{};
};

ConformanceCase grid_case(const std::string& label, GridTask task, GridMode mode) {
  const std::string mode_name(name_of(mode));
  return {label, file_of(task), PlaySettings{mode_name, "", std::nullopt},
          [task, mode] { return std::make_unique<GridReference>(task, mode); }};
}

std::vector<ConformanceCase> grid_cases() {
  const GridTask room = task_from(kRoom, {{"rules.max_steps", "60"}});
  return {
      grid_case("grid_workcell_multi", workcell({{"rules.max_steps", "80"}}), GridMode::multi),
      grid_case("grid_workcell_single", workcell(), GridMode::single),
      grid_case("grid_workcell_single_human", workcell(), GridMode::single_human),
      grid_case("grid_room_simultaneous_any_both_any_done",
                task_from(kRoom, {{"rules.turns", "simultaneous"}, {"rules.explored_by", "any"},
                                  {"rules.collision_reward_to", "both"}, {"rules.episode_ends_when", "any_done"}}),
                GridMode::multi),
      grid_case("grid_room_alternating", room, GridMode::multi),
      grid_case("grid_corridor_simultaneous", task_from(kCorridor, {{"rules.turns", "simultaneous"}}), GridMode::multi),
  };
}

const TestbedRegisterer registered("grid", grid_cases);

}  // namespace
}  // namespace rarl::testing

// The assembly's testbed for the conformance suite: the example products under both turn rules,
// hold on and off, budgets from none to two, and the robot alone with the scripted cooperative
// human (the full product of the settings is the assembly's own random-play harness,
// test_assembly_random_play.cpp), played beside the plain reference of assembly_reference.hpp,
// which advances one time unit at a time.
#include "assembly_reference.hpp"
#include "assembly_tasks.hpp"
#include "kind_testbed.hpp"
#include "kinds/assembly/assembly_action.hpp"

namespace rarl::testing {
namespace {

class AssemblyReference final : public ReferencePlay {
 public:
  explicit AssemblyReference(AssemblyTask task) : task_(std::move(task)), game_(task_) {}

  void reset() override {
    game_ = reference::Game(task_);
    elapsed_ = 0;
  }
  void step(std::span<const int32_t> actions) override {
    const bool robot = decides(Agent::robot), human = decides(Agent::human);
    const reference::Act r = act(actions[0]), h = act(actions[1]);
    const int t0 = game_.t;
    game_.decide(robot ? &r : nullptr, human ? &h : nullptr);
    // Then one unit at a time until someone is free.
    while (game_.robot.kind != reference::free_ && game_.human.kind != reference::free_ && !over()) game_.tick();
    elapsed_ = game_.t - t0;
  }
  std::vector<Agent> agents() const override {
    if (over()) return {};
    return {Agent::robot, Agent::human};
  }
  bool decides(Agent a) const override {
    const bool human = game_.human.kind == reference::free_;
    if (a == Agent::human) return human;
    return game_.robot.kind == reference::free_ && (task_.rules.turns == Turns::simultaneous || !human);
  }
  std::vector<float> observation(Agent a) const override { return game_.observation(a == Agent::human); }
  std::vector<uint8_t> mask(Agent a) const override {
    const int n = task_.size();
    std::vector<uint8_t> m(num_assembly_actions(n), 0);
    if (!decides(a)) {
      m[0] = 1;  // an agent that does not decide waits
      return m;
    }
    const bool open = game_.human_open();
    // The robot's mask is the rules less the shield's stalling moves.
    for (int i = 0; i < static_cast<int>(m.size()); ++i)
      m[i] = game_.legal(a == Agent::human, act(i), open) && !(a == Agent::robot && game_.robot_stalls(act(i)));
    return m;
  }
  // Time is the only reward: the robot pays each unit, the human earns it.
  double reward(Agent a) const override { return a == Agent::robot ? -elapsed_ : elapsed_; }
  bool terminated(Agent) const override { return game_.complete(); }
  bool truncated(Agent) const override { return !game_.complete() && game_.t >= task_.rules.max_time; }

 private:
  bool over() const { return game_.complete() || game_.t >= task_.rules.max_time; }
  reference::Act act(int32_t index) const {
    const AssemblyAction a = action_at(index, task_.size());
    return {static_cast<int>(a.verb), a.op};
  }

  AssemblyTask task_;
  reference::Game game_;
  int elapsed_ = 0;
};

ConformanceCase assembly_case(const std::string& label, AssemblyTask task) {
  return {label, file_of(task), PlaySettings{}, [task] { return std::make_unique<AssemblyReference>(task); }};
}

std::vector<ConformanceCase> assembly_cases() {
  std::vector<ConformanceCase> cases = {
      assembly_case("assembly_gearbox_alternating_K1_D2", with_budget(kGearboxAssembly, 1, 2)),
      assembly_case("assembly_gearbox_simultaneous_K2_D1", with_budget(kGearboxAssembly, 2, 1, "simultaneous")),
      assembly_case("assembly_diamond_alternating_no_hold_K0_D0", with_budget(kDiamond, 0, 0, "alternating", false)),
      assembly_case("assembly_diamond_simultaneous_K1_D1", with_budget(kDiamond, 1, 1, "simultaneous")),
      assembly_case("assembly_two_chains_simultaneous_no_hold_K2_D2", with_budget(kTwoChains, 2, 2, "simultaneous", false)),
  };
  // The robot alone with a scripted human: the reference has no script, so it is not played.
  for (const char* turns : {"alternating", "simultaneous"})
    cases.push_back({std::string("assembly_two_chains_") + turns + "_cooperative_human", file_of(with_budget(kTwoChains, 1, 2, turns)),
                     PlaySettings{"multi", "cooperative", Agent::robot}, nullptr});
  return cases;
}

const TestbedRegisterer registered("assembly", assembly_cases);

}  // namespace
}  // namespace rarl::testing

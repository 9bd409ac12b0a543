// Assembly task files: what a valid file means, the round trip through to_yaml, kind dispatch,
// overrides, and the located errors of each kind of mistake (the bad-task corpus covers them
// through the command line too).
#include <gtest/gtest.h>

#include "assembly_tasks.hpp"
#include "core/kind.hpp"
#include "kinds/assembly/assembly_loader.hpp"
#include "kinds/grid/grid_loader.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

using testing::assembly_from;

std::string error_of(const std::string& text) {
  try {
    load_assembly_text(text, "t.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AssemblyLoader, ReadsTheModelsExample) {
  const AssemblyTask t = load_assembly_file(RARL_TEST_SOURCE_DIR "/tasks/gearbox_assembly.yaml");
  ASSERT_EQ(t.size(), 5);
  EXPECT_EQ(t.name, "gearbox-assembly");
  const Operation& gear = t.op(t.find("gear"));
  EXPECT_EQ(gear.after, (std::vector<OpIndex>{t.find("bearing"), t.find("shaft")}));
  EXPECT_FALSE(gear.can(Agent::robot));
  EXPECT_EQ(gear.duration.human, 5);
  EXPECT_EQ(t.op(t.find("shaft")).duration.robot, 5);
  EXPECT_FALSE(t.op(t.find("shaft")).can(Agent::human));
  // rework: given for cover (both agents), otherwise the reworker's own duration.
  EXPECT_EQ(t.op(t.find("cover")).rework_time(Agent::robot), 4);
  EXPECT_EQ(t.op(t.find("cover")).rework_time(Agent::human), 4);
  EXPECT_EQ(t.op(t.find("housing")).rework_time(Agent::human), 6);
  EXPECT_EQ(t.human, (HumanBudget{1, 3}));
  EXPECT_EQ(t.rules.turns, Turns::alternating);
  EXPECT_TRUE(t.rules.robot_hold);
  EXPECT_EQ(t.rules.max_time, 1000);
  EXPECT_EQ(t.count_only(Agent::robot), 1);
  EXPECT_EQ(t.count_only(Agent::human), 1);
}

TEST(AssemblyLoader, DefaultsAndScalarAfter) {
  const AssemblyTask t = assembly_from("kind: assembly\nname: x\noperations:\n  - {id: a, robot: 1}\n  - {id: b, after: a, human: 2}\n");
  EXPECT_EQ(t.op(1).after, std::vector<OpIndex>{0});
  EXPECT_EQ(t.human, (HumanBudget{0, 0}));
  EXPECT_EQ(t.rules, AssemblyRules{});
}

TEST(AssemblyLoader, RoundTripsThroughYaml) {
  for (const char* text : {testing::kGearboxAssembly, testing::kDiamond, testing::kTwoChains}) {
    const AssemblyTask t = assembly_from(text, {{"rules.turns", "simultaneous"}, {"human.delay", "7"}});
    EXPECT_EQ(load_assembly_text(to_yaml(t), "<round trip>"), t) << to_yaml(t);
  }
  AssemblyTask odd = assembly_from("kind: assembly\nname: x\nsource: here\noperations: [{id: 'null', robot: 1}, {id: '7', after: ['null'], human: 2}]\n");
  EXPECT_EQ(odd.op(0).id, "null");
  EXPECT_EQ(load_assembly_text(to_yaml(odd), "<round trip>"), odd);
}

TEST(AssemblyLoader, OverridesAreLocatedAtTheArgument) {
  const AssemblyTask t = assembly_from(testing::kGearboxAssembly, {{"human.mistakes", "2"}, {"rules.robot_hold", "false"}});
  EXPECT_EQ(t.human.mistakes, 2);
  EXPECT_FALSE(t.rules.robot_hold);
  try {
    assembly_from(testing::kGearboxAssembly, {{"human.mistakes", "-3"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().source, "--set human.mistakes=-3");
  }
  try {
    assembly_from(testing::kGearboxAssembly, {{"rules.max_step", "3"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'rules.max_time'?"), std::string::npos) << e.what();
  }
}

TEST(AssemblyLoader, KindDispatch) {
  EXPECT_EQ(load_task_text(testing::kGearboxAssembly, "a.yaml").kind().name(), "assembly");
  EXPECT_EQ(load_task_text(builtin_task_text(), "w.yaml").kind().name(), "grid");
  // A grid file may say so.
  const std::string grid = "kind: grid\n" + std::string(builtin_task_text());
  EXPECT_EQ(load_task_text(grid, "w.yaml").as<GridTask>(), builtin_grid_task());
  try {
    load_task_text(testing::kGearboxAssembly, "a.yaml", std::vector<Override>{{"kind", "grid"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().source, "--set kind=grid");
  }
}

TEST(AssemblyLoader, EveryKindOfMistakeIsLocated) {
  const std::string head = "kind: assembly\nname: x\noperations:\n";
  struct Case {
    std::string body, located, fragment;
  };
  const Case cases[] = {
      {"  - {id: a, robot: 1}\n  - {id: a, human: 1}\n", "t.yaml:5:10", "operation id 'a' is used twice"},
      {"  - {id: a, robot: 1}\n  - {id: b, after: [c], human: 1}\n", "t.yaml:5:21", "comes after 'c', which is not an operation"},
      {"  - {id: a, after: [b], robot: 1}\n  - {id: b, after: [a], human: 1}\n", "t.yaml:5:21", "cycle: b -> a -> b"},
      {"  - {id: a}\n", "t.yaml:4:5", "operation 'a' has no agent"},
      {"  - {id: a, robot: -2}\n", "t.yaml:4:20", "out of range"},
      {"  - {id: a, robot: 1, rework: 1.5}\n", "t.yaml:4:31", "operations[1].rework is '1.5'"},
      {"  - {id: '', robot: 1}\n", "t.yaml:4:10", "operation id '' is empty"},
      {"  - {id: a, robot: 1}\nhuman: {delay: -1}\n", "t.yaml:5:16", "human.delay is -1, out of range"},
      {"  - {id: a, robot: 1}\nrules: {max_time: 0}\n", "t.yaml:5:19", "rules.max_time is 0, out of range"},
      {"  - {id: a, robot: 1}\nrules: {turn: alternating}\n", "t.yaml:5:9", "did you mean 'turns'?"},
      {"  - [a, 1]\n", "t.yaml:4:5", "operations[1] is a list"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(head + c.body);
    EXPECT_EQ(e.rfind(c.located + ": ", 0), 0u) << c.body << "\n" << e;
    EXPECT_NE(e.find(c.fragment), std::string::npos) << c.body << "\n" << e;
  }
}

TEST(AssemblyLoader, OrderStrengthAndTopologicalOrder) {
  const AssemblyTask chain = assembly_from("kind: assembly\nname: c\noperations: [{id: a, robot: 1}, {id: b, after: [a], robot: 1}, {id: c, after: [b], robot: 1}]\n");
  EXPECT_DOUBLE_EQ(order_strength(chain), 1.0);
  const AssemblyTask free = assembly_from("kind: assembly\nname: f\noperations: [{id: a, robot: 1}, {id: b, robot: 1}, {id: c, robot: 1}]\n");
  EXPECT_DOUBLE_EQ(order_strength(free), 0.0);
  // The gearbox: housing precedes all 4 others, bearing and shaft precede gear and cover, gear
  // precedes cover: 4 + 2 + 2 + 1 = 9 of the 10 pairs.
  EXPECT_DOUBLE_EQ(order_strength(assembly_from(testing::kGearboxAssembly)), 0.9);
  const AssemblyTask t = assembly_from(testing::kTwoChains);
  std::vector<int> position(t.size());
  const auto order = t.topological_order();
  for (size_t i = 0; i < order.size(); ++i) position[order[i]] = static_cast<int>(i);
  for (int x = 0; x < t.size(); ++x)
    for (OpIndex p : t.op(x).after) EXPECT_LT(position[p], position[x]);
}

}  // namespace
}  // namespace rarl

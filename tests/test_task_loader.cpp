// Grid task files: the built-in case study, defaults, overrides and the located errors.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "kinds/grid/grid_loader.hpp"
#include "test_tasks.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

using testing::task_from;

// Runs `load` and returns the InputError it throws (fails the test when it throws none).
template <class F>
InputError error_of(F&& load) {
  try {
    load();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError({}, "none");
}

TEST(GridBuiltinTask, IsTheCaseStudyOfTheSpec) {
  const GridTask t = builtin_grid_task();
  EXPECT_EQ(t.name, "workcell");
  EXPECT_EQ(t.rows, 15);
  EXPECT_EQ(t.cols, 7);
  EXPECT_EQ(t.num_states(), 20);
  // The published terminal positions, 1-based (row, col): 10 (3,4), 11 (5,4), 17 (9,5), 20 (15,5).
  const std::pair<StateId, Cell> published[] = {{10, {2, 3}}, {11, {4, 3}}, {17, {8, 4}}, {20, {14, 4}}};
  for (const auto& [s, at] : published) {
    ASSERT_NE(t.terminal(s), nullptr) << s;
    EXPECT_EQ(t.cell_coords(t.cell_of(s)), at) << s;
  }
  EXPECT_EQ(t.terminal(10)->reward, (PerAgent<double>{1, 5}));
  EXPECT_EQ(t.terminal(20)->reward, (PerAgent<double>{5, 1}));
  EXPECT_EQ(t.designated, std::vector<StateId>{20});
  EXPECT_EQ(t.start, (PerAgent<StateId>{1, 2}));
  EXPECT_EQ(t.rewards.illegal, (PerAgent<double>{-10, -10}));
  EXPECT_EQ(t.rewards.idle, (PerAgent<double>{-10, -10}));
  EXPECT_EQ(t.rewards.move, (PerAgent<double>{-1, -1}));
  EXPECT_EQ(t.rewards.explored, (PerAgent<double>{0.5, -0.5}));
  EXPECT_EQ(t.rewards.collision, (PerAgent<double>{1, -1}));
  EXPECT_EQ(t.rules.turns, Turns::alternating);
  EXPECT_EQ(t.rules.explored_by, ExploredBy::self);
  EXPECT_EQ(t.rules.collision_reward_to, CollisionRewardTo::mover);
  EXPECT_EQ(t.rules.episode_ends_when, EpisodeEndsWhen::all_done);
  EXPECT_DOUBLE_EQ(t.rules.robot_minus_human_fraction, 0.1);
  EXPECT_EQ(t.rules.max_steps, 200);
  ASSERT_EQ(t.labels.size(), 7u);
  EXPECT_EQ(t.labels.front(), (Label{1, 2, Agent::human}));
  EXPECT_EQ(t.labels.back(), (Label{19, 20, Agent::human}));
}

TEST(GridBuiltinTask, EqualsTheShippedFile) {
  EXPECT_EQ(load_grid_file(RARL_TEST_SOURCE_DIR "/tasks/workcell.yaml"), builtin_grid_task());
}

TEST(GridTaskDefaults, AFileNeedsOnlyWhatDiffers) {
  const GridTask t = load_grid_text("name: quick\nrules: {max_steps: 50}\nrewards: {idle: {human: -3}}\n", "<t>");
  GridTask expected = builtin_grid_task();
  expected.name = "quick";
  expected.rules.max_steps = 50;
  expected.rewards.idle.human = -3;
  EXPECT_EQ(t, expected);
}

TEST(GridTaskDefaults, OwnGridStartsWithoutTheCaseStudyLabels) {
  const GridTask t = task_from(testing::kCorridor);
  EXPECT_EQ(t.rows, 2);
  EXPECT_EQ(t.cols, 3);
  EXPECT_TRUE(t.labels.empty());
  EXPECT_EQ(t.rewards, builtin_grid_task().rewards);
  EXPECT_EQ(t.rules, builtin_grid_task().rules);
}

TEST(GridTaskOverrides, SetRulesAndRewards) {
  const GridTask t = builtin_grid_task({{{"rules.explored_by", "any"}, {"rewards.collision.robot", "2"},
                                {"rules.turns", "simultaneous"}, {"rewards.idle", "{robot: -4, human: -6}"}}});
  EXPECT_EQ(t.rules.explored_by, ExploredBy::any);
  EXPECT_EQ(t.rules.turns, Turns::simultaneous);
  EXPECT_EQ(t.rewards.collision, (PerAgent<double>{2, -1}));
  EXPECT_EQ(t.rewards.idle, (PerAgent<double>{-4, -6}));
}

TEST(GridTaskOverrides, OverrideWinsOverTheFile) {
  const GridTask t = task_from("rules: {max_steps: 9}\n", {{"rules.max_steps", "12"}});
  EXPECT_EQ(t.rules.max_steps, 12);
}

TEST(GridTaskOverrides, BadOverridesNameTheArgument) {
  const InputError unknown = error_of([] { builtin_grid_task({{{"rules.turn", "x"}}}); });
  EXPECT_EQ(unknown.where().source, "--set rules.turn=x");
  EXPECT_NE(unknown.problem().find("did you mean 'rules.turns'"), std::string::npos) << unknown.what();

  const InputError bad_value = error_of([] { builtin_grid_task({{{"rules.max_steps", "0"}}}); });
  EXPECT_EQ(bad_value.where().source, "--set rules.max_steps=0");
  EXPECT_EQ(bad_value.where().line, 0);

  const InputError clash = error_of([] { builtin_grid_task({{{"start.robot", "2"}}}); });
  EXPECT_EQ(clash.where().source, "--set start.robot=2") << clash.what();

  EXPECT_THROW(parse_override("rules.max_steps"), InputError);
  EXPECT_EQ(parse_override("a.b=c=d").value, "c=d");
}

struct BadText {
  const char* text;
  int line, column;
  const char* fragment;
};

void PrintTo(const BadText& b, std::ostream* os) { *os << b.fragment; }

class GridTaskErrors : public ::testing::TestWithParam<BadText> {};

TEST_P(GridTaskErrors, AreLocatedAndExplained) {
  const BadText& bad = GetParam();
  const InputError e = error_of([&] { load_grid_text(bad.text, "t.yaml"); });
  EXPECT_EQ(e.where().source, "t.yaml");
  EXPECT_EQ(e.where().line, bad.line) << e.what();
  EXPECT_EQ(e.where().column, bad.column) << e.what();
  EXPECT_NE(std::string(e.what()).find(bad.fragment), std::string::npos) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Examples, GridTaskErrors,
    ::testing::Values(
        BadText{"name: x\nrewrds: {}\n", 2, 1, "did you mean 'rewards'"},
        BadText{"rules:\n  max_steps: 0\n", 2, 14, "expected an integer from 1"},
        BadText{"rewards:\n  idle: {robot: \"-10\", human: 1}\n", 2, 17, "quoted"},
        BadText{"grid:\n  - \"# 1 2\"\n  - \"# 3\"\n", 3, 5, "row 2 has 2 cells but row 1 has 3"},
        BadText{"grid:\n  - \"# 1 2 x\"\n", 2, 12, "'x'"},
        BadText{"grid:\n  - \"1 2 1\"\n", 2, 10, "state 1 appears twice"},
        BadText{"a: [1, 2\n", 2, 1, "YAML syntax error"},
        BadText{",RE\n", 1, 1, "unexpected ','"},
        BadText{"terminals: [{state: 9, robot: 1, human: 3}]\n", 1, 12, "designated terminal 20 is not among"},  // yaml-cpp's LoadAll never returns on it (found by fuzzing)
        BadText{"name: a\n---\nname: b\n---\nname: c\n", 3, 0, "holds 3 YAML documents"},
        BadText{"start: {robot: 2}\n", 1, 8, "both start on state 2"},
        BadText{"start: {robot: 10}\n", 1, 16, "is a terminal"},
        BadText{"start: {robot: 99}\n", 1, 16, "not a state of the grid"},
        BadText{"rules: {turns: alternate}\n", 1, 16, "did you mean 'alternating'"},
        BadText{"name: a\nname: b\n", 2, 1, "duplicate key 'name'"},
        BadText{"rules: {robot_minus_human_fraction: .inf}\n", 1, 37, "finite"},
        BadText{"rules: {max_steps: 1.5}\n", 1, 20, "expected an integer"},
        BadText{"designated: [11, 12]\n", 1, 18, "not a terminal"},
        BadText{"rewards: {move: 3}\n", 1, 17, "expected a mapping with keys robot and human"},
        BadText{"- 1\n- 2\n", 1, 1, "top level is a list"},
        BadText{"grid:\n  - \"1 2 # 3\"\nterminals: [{state: 3, robot: 1, human: 1}]\ndesignated: [3]\n"
                "start: {robot: 1, human: 2}\n",
                4, 14, "cannot be reached from the robot's start"},
        BadText{"grid:\n  - \"1 2 3\"\n", 1, 1, "missing key 'terminals'"},
        BadText{"labels: [{from: 1, to: 12, agent: robot}]\n", 1, 10, "not an admissible transition"},
        BadText{"labels: [{from: 1, to: 2, agent: cobot}]\n", 1, 34, "expected robot or human"},
        BadText{"terminals: [{state: 10, robot: 1}]\n", 1, 13, "missing key 'terminals[1].human'"}));

TEST(GridTaskErrors, GridSizeLimit) {
  std::string rows = "grid:\n";
  for (int i = 0; i < 65; ++i) rows += "  - \"1\"\n";
  const InputError e = error_of([&] { load_grid_text(rows, "t.yaml"); });
  EXPECT_NE(std::string(e.what()).find("65 rows"), std::string::npos) << e.what();
}

TEST(GridTaskErrors, EmptyCommentOnlyAndBinaryText) {
  EXPECT_NE(std::string(error_of([] { load_grid_text("", "t"); }).what()).find("empty"), std::string::npos);
  EXPECT_NE(std::string(error_of([] { load_grid_text("# hello\n\n", "t"); }).what()).find("only comments"),
            std::string::npos);
  const InputError bin = error_of([] { load_grid_text(std::string("name: a\nx\0y", 11), "t"); });
  EXPECT_EQ(bin.where().line, 2);
  EXPECT_EQ(bin.where().column, 2);
  EXPECT_NE(std::string(bin.what()).find("binary"), std::string::npos);
}

}  // namespace
}  // namespace rarl

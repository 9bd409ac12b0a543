// `rarl rollout`: every row of Table 1, every rule setting and the edge cases of section 6,
// through the command line and its JSON Lines.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

#include "cli_runner.hpp"
#include "temp_folder.hpp"

namespace rarl {
namespace {

using nlohmann::json;
using testing::run_rarl;

const std::string kSource = RARL_SOURCE_DIR;

struct Rollout {
  testing::CliResult raw;
  std::vector<json> records;  // without the summary
  json summary;
};

Rollout rollout(std::vector<std::string> args) {
  args.insert(args.begin(), "rollout");
  Rollout r{run_rarl(args), {}, {}};
  EXPECT_EQ(r.raw.exit_code, 0) << r.raw.err;
  if (r.raw.exit_code != 0) return r;
  r.records = r.raw.json_lines();
  EXPECT_FALSE(r.records.empty());
  if (r.records.empty()) return r;
  r.summary = r.records.back();
  r.records.pop_back();
  EXPECT_TRUE(r.summary.value("summary", false));
  return r;
}

std::vector<json> of(const Rollout& r, const std::string& agent) {
  std::vector<json> out;
  for (const auto& rec : r.records)
    if (rec["agent"] == agent) out.push_back(rec);
  return out;
}

TEST(RolloutCli, RecordKeysInOrder) {
  const Rollout r = rollout({"--robot", "D"});
  ASSERT_EQ(r.records.size(), 1u);
  std::vector<std::string> keys;
  for (auto it = r.records[0].begin(); it != r.records[0].end(); ++it) keys.push_back(it.key());
  // nlohmann::json sorts keys on parse, so check the printed line itself for the order.
  const std::string line = r.raw.out.substr(0, r.raw.out.find('\n'));
  EXPECT_EQ(line,
            R"({"step":0,"agent":"robot","action":"D","from":[10,3],"to":[11,3],"state":2,"events":["move"],)"
            R"("reward":-1.0,"shaped_reward":-1.0,"terminated":false,"truncated":false})");
  const std::string summary = r.raw.out.substr(line.size() + 1);
  EXPECT_EQ(summary,
            R"({"summary":true,"steps":1,"terminated":false,"truncated":false,"returns":{"robot":-1.0},)"
            R"("shaped_returns":{"robot":-1.0}})"
            "\n");
}

TEST(RolloutCli, RedPathAlone) {
  const Rollout r = rollout({"--robot", "D D, R R, D D D"});
  ASSERT_EQ(r.records.size(), 7u);
  std::vector<int> states;
  for (const auto& rec : r.records) states.push_back(rec["state"]);
  EXPECT_EQ(states, (std::vector<int>{2, 12, 13, 14, 18, 19, 20}));
  EXPECT_EQ(r.records.back()["events"], json({"move", "terminal:20", "done"}));
  EXPECT_EQ(r.records.back()["reward"], 4.0);
  EXPECT_EQ(r.records.back()["to"], json({15, 5}));
  EXPECT_TRUE(r.records.back()["terminated"]);
  EXPECT_EQ(r.summary["steps"], 7);
  EXPECT_TRUE(r.summary["terminated"]);
  EXPECT_EQ(r.summary["returns"]["robot"], -2.0);
  EXPECT_FALSE(r.summary["returns"].contains("human"));
}

struct Row {
  std::string name;
  std::vector<std::string> args;
  std::string agent;
  size_t index;  // which of that agent's records
  json events;
  double reward;
};

void PrintTo(const Row& row, std::ostream* os) { *os << row.name; }

class Table1Cli : public ::testing::TestWithParam<Row> {};

TEST_P(Table1Cli, RecordShowsTheEventAndReward) {
  const Row& row = GetParam();
  const Rollout r = rollout(row.args);
  const auto recs = of(r, row.agent);
  ASSERT_GT(recs.size(), row.index) << r.raw.out;
  EXPECT_EQ(recs[row.index]["events"], row.events) << r.raw.out;
  EXPECT_DOUBLE_EQ(recs[row.index]["reward"].get<double>(), row.reward) << r.raw.out;
}

std::string corridor_file() {
  const std::string path = (testing::temp_root() / "corridor.yaml").string();
  std::ofstream(path) << "name: corridor\ngrid: [\"1 2 3\", \"# 4 #\"]\n"
                         "terminals: [{state: 4, robot: 5, human: 1}]\ndesignated: [4]\nstart: {robot: 1, human: 3}\n";
  return path;
}

INSTANTIATE_TEST_SUITE_P(
    Rows, Table1Cli,
    ::testing::Values(
        Row{"IllegalRobot", {"--robot", "L"}, "robot", 0, {"illegal"}, -10},
        Row{"IllegalHuman", {"--human", "R", "--robot", "W"}, "human", 0, {"illegal"}, -10},
        Row{"OffGrid", {"--task", corridor_file(), "--robot", "U"}, "robot", 0, {"illegal"}, -10},
        Row{"IdleRobot", {"--robot", "W"}, "robot", 0, {"idle"}, -10},
        Row{"IdleHuman", {"--human", "W", "--robot", "U"}, "human", 0, {"idle"}, -10},
        Row{"Move", {"--robot", "U"}, "robot", 0, {"move"}, -1},
        Row{"ExploredRobot", {"--robot", "UD"}, "robot", 1, {"move", "explored"}, -0.5},
        Row{"ExploredHuman", {"--human", "DU", "--robot", "WW"}, "human", 1, {"move", "explored"}, -1.5},
        Row{"CollisionRobot", {"--human", "W", "--robot", "D"}, "robot", 0, {"collision"}, 1},
        Row{"CollisionHuman", {"--human", "U", "--robot", "W"}, "human", 0, {"collision"}, -1},
        Row{"Terminal10Robot", {"--robot", "UUUUUUUR"}, "robot", 7, {"move", "terminal:10", "done"}, 0},
        Row{"Terminal11Robot", {"--robot", "UUUUUR"}, "robot", 5, {"move", "terminal:11", "done"}, 0},
        Row{"Terminal17Robot", {"--robot", "DDRRUUU"}, "robot", 6, {"move", "terminal:17", "done"}, 0},
        Row{"Terminal20Robot", {"--robot", "DDRRDDD"}, "robot", 6, {"move", "terminal:20", "done"}, 4},
        Row{"Terminal10Human", {"--mode", "single-human", "--human", "UUUUUUUUR"}, "human", 8,
            {"move", "terminal:10", "done"}, 4},
        Row{"Terminal11Human", {"--mode", "single-human", "--human", "UUUUUUR"}, "human", 6,
            {"move", "terminal:11", "done"}, 0},
        Row{"Terminal17Human", {"--mode", "single-human", "--human", "DRRUUU"}, "human", 5,
            {"move", "terminal:17", "done"}, 0},
        Row{"Terminal20Human", {"--mode", "single-human", "--human", "DRRDDD"}, "human", 5,
            {"move", "terminal:20", "done"}, 0},
        Row{"NonDesignatedTerminalInMulti", {"--human", "WWWWWW", "--robot", "UUUUUR"}, "robot", 5,
            {"move", "terminal:11"}, 0}),
    [](const auto& info) { return info.param.name; });

TEST(RolloutCli, SetExploredByAny) {
  const auto self = of(rollout({"--human", "D", "--robot", "D"}), "robot");
  const auto any = of(rollout({"--human", "D", "--robot", "D", "--set", "rules.explored_by=any"}), "robot");
  EXPECT_EQ(self[0]["events"], json({"move"}));
  EXPECT_EQ(any[0]["events"], json({"move", "explored"}));
  EXPECT_EQ(any[0]["reward"], -0.5);
}

TEST(RolloutCli, SetCollisionRewardToBoth) {
  const Rollout r = rollout({"--human", "W", "--robot", "D", "--set", "rules.collision_reward_to=both"});
  EXPECT_EQ(of(r, "human")[0]["events"], json({"idle", "collision"}));
  EXPECT_EQ(of(r, "human")[0]["reward"], -11.0);
  EXPECT_EQ(of(r, "robot")[0]["reward"], 1.0);
  // The robot's shaped reward uses the human's whole reward of the time step.
  EXPECT_DOUBLE_EQ(of(r, "robot")[0]["shaped_reward"].get<double>(), 1 - 0.1 * -11);
}

TEST(RolloutCli, SetTurnsSimultaneous) {
  const std::string corridor = corridor_file();
  const Rollout alt = rollout({"--task", corridor, "--human", "L", "--robot", "R"});
  EXPECT_EQ(of(alt, "human")[0]["events"], json({"move"}));
  EXPECT_EQ(of(alt, "robot")[0]["events"], json({"collision"}));
  const Rollout sim = rollout({"--task", corridor, "--human", "L", "--robot", "R", "--set", "rules.turns=simultaneous"});
  EXPECT_EQ(of(sim, "human")[0]["events"], json({"collision"}));
  EXPECT_EQ(of(sim, "robot")[0]["events"], json({"collision"}));
  EXPECT_EQ(of(sim, "human")[0]["to"], json({1, 3}));
  // Simultaneous records carry the status after the whole step, and the human's comes first.
  EXPECT_EQ(sim.records[0]["agent"], "human");
}

TEST(RolloutCli, SetEpisodeEndsWhenAnyDone) {
  const Rollout all = rollout({"--human", "DRRDDD", "--robot", "DDRRDDD"});
  EXPECT_EQ(all.summary["steps"], 7);
  EXPECT_EQ(of(all, "robot").size(), 7u);
  EXPECT_EQ(of(all, "human").size(), 6u);
  EXPECT_EQ(all.summary["returns"], json({{"robot", -2.0}, {"human", -5.0}}));
  EXPECT_EQ(all.summary["shaped_returns"]["robot"], -1.5);
  const Rollout any = rollout({"--human", "DRRDDD", "--robot", "DDRRDDD", "--set", "rules.episode_ends_when=any_done"});
  EXPECT_EQ(any.summary["steps"], 6);
  EXPECT_EQ(of(any, "robot").size(), 5u);  // the robot does not act in the step the human finished
  EXPECT_TRUE(any.records.back()["terminated"]);
  EXPECT_EQ(any.records.back()["agent"], "human");
}

TEST(RolloutCli, SetRobotMinusHumanFraction) {
  const Rollout r = rollout({"--human", "R", "--robot", "U", "--set", "rules.robot_minus_human_fraction=0.5"});
  EXPECT_EQ(of(r, "robot")[0]["reward"], -1.0);
  EXPECT_EQ(of(r, "robot")[0]["shaped_reward"], 4.0);  // -1 - 0.5 * (-10)
  EXPECT_EQ(of(r, "human")[0]["shaped_reward"], -10.0);
}

TEST(RolloutCli, SetRewards) {
  const Rollout r = rollout({"--robot", "W", "--set", "rewards.idle.robot=-3"});
  EXPECT_EQ(r.records[0]["reward"], -3.0);
  const Rollout both = rollout({"--robot", "W", "--set", "rewards.idle={robot: -4, human: -6}"});
  EXPECT_EQ(both.records[0]["reward"], -4.0);
}

TEST(RolloutCli, TruncationFlagsOnlyTheLastRecordOfTheLastStep) {
  const Rollout r = rollout({"--human", "WWWW", "--robot", "WWWW", "--set", "rules.max_steps=2"});
  ASSERT_EQ(r.records.size(), 4u);
  EXPECT_EQ(r.summary["steps"], 2);
  EXPECT_TRUE(r.summary["truncated"]);
  EXPECT_FALSE(r.summary["terminated"]);
  EXPECT_EQ(r.records[2]["agent"], "human");
  EXPECT_FALSE(r.records[2]["truncated"]);
  EXPECT_TRUE(r.records[3]["truncated"]);
  EXPECT_FALSE(r.records[1]["truncated"]);
}

TEST(RolloutCli, TerminatingInTheLastAllowedStepIsTerminated) {
  const Rollout r = rollout({"--robot", "DDRRDDD", "--set", "rules.max_steps=7"});
  EXPECT_TRUE(r.summary["terminated"]);
  EXPECT_FALSE(r.summary["truncated"]);
}

TEST(RolloutCli, StopsBeforeAStepWhenAnActingAgentHasNoLetterLeft) {
  const Rollout r = rollout({"--human", "DRR", "--robot", "DD"});
  EXPECT_EQ(r.summary["steps"], 2);
  EXPECT_EQ(r.records.size(), 4u);
  EXPECT_FALSE(r.summary["terminated"]);
  EXPECT_FALSE(r.summary["truncated"]);
}

TEST(RolloutCli, DoneAgentLettersAreIgnored) {
  // The human is done after 6 letters; its 3 extra letters neither play nor stop the robot.
  const Rollout r = rollout({"--human", "DRRDDDUUU", "--robot", "DDRRDDD"});
  EXPECT_EQ(r.summary["steps"], 7);
  EXPECT_EQ(of(r, "human").size(), 6u);
  EXPECT_TRUE(r.summary["terminated"]);
  // Nor does an empty list of a done agent stop the others.
  const Rollout exact = rollout({"--human", "DRRDDD", "--robot", "DDRRDDD"});
  EXPECT_TRUE(exact.summary["terminated"]);
}

TEST(RolloutCli, HumanAlone) {
  const Rollout r = rollout({"--mode", "single-human", "--human", "U"});
  ASSERT_EQ(r.records.size(), 1u);
  EXPECT_EQ(r.records[0]["agent"], "human");
  EXPECT_EQ(r.records[0]["state"], 1);  // the absent robot's start is free
  EXPECT_FALSE(r.summary["returns"].contains("robot"));
}

TEST(RolloutCli, UsageErrors) {
  const auto single_with_human = run_rarl({"rollout", "--mode", "single", "--robot", "D", "--human", "D"});
  EXPECT_EQ(single_with_human.exit_code, 2);
  EXPECT_NE(single_with_human.err.find("--mode single"), std::string::npos);
  EXPECT_TRUE(single_with_human.out.empty());
  const auto bad_letter = run_rarl({"rollout", "--robot", "DDX"});
  EXPECT_EQ(bad_letter.exit_code, 2);
  EXPECT_EQ(bad_letter.err, "error: --robot: character 3 is 'X' (expected the letters U D L R W: up, down, left, right, wait)\n");
  EXPECT_EQ(run_rarl({"rollout"}).exit_code, 2);
  EXPECT_EQ(run_rarl({"rollout", "--mode", "multi", "--robot", "D"}).exit_code, 2);
  EXPECT_EQ(run_rarl({"rollout", "--mode", "triple", "--robot", "D"}).exit_code, 2);
  EXPECT_EQ(run_rarl({"rollout", "--mode", "single-human", "--robot", "D", "--human", "D"}).exit_code, 2);
  const auto bad_set = run_rarl({"rollout", "--robot", "D", "--set", "rules.explored=any"});
  EXPECT_EQ(bad_set.exit_code, 2);
  EXPECT_NE(bad_set.err.find("did you mean 'rules.explored_by'?"), std::string::npos) << bad_set.err;
  const auto train_key = run_rarl({"rollout", "--robot", "D", "--set", "train.seed=3"});
  EXPECT_EQ(train_key.exit_code, 2);
  EXPECT_NE(train_key.err.find("train.* keys belong to rarl train"), std::string::npos) << train_key.err;
  const auto bad_value = run_rarl({"rollout", "--robot", "D", "--set", "rules.turns=sideways"});
  EXPECT_EQ(bad_value.exit_code, 2);
  EXPECT_EQ(bad_value.err.rfind("error: --set rules.turns=sideways: ", 0), 0u) << bad_value.err;
}

}  // namespace
}  // namespace rarl

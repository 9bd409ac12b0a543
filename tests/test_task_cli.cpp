// `rarl task validate` and `rarl task show` as a user runs them, and the bad-task corpus.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "cli_runner.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using testing::run_rarl;

const std::string kSource = RARL_SOURCE_DIR;

TEST(TaskCli, ValidatesEveryShippedTask) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kSource + "/tasks")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const auto r = run_rarl({"task", "validate", entry.path().string()});
    EXPECT_EQ(r.exit_code, 0) << entry.path() << "\n" << r.err;
    EXPECT_NE(r.out.find(": ok ("), std::string::npos) << r.out;
  }
  EXPECT_GE(count, 2);
}

TEST(TaskCli, ShowDrawsTheGrid) {
  const auto r = run_rarl({"task", "show", "--color", "never"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("workcell — 15 x 7 grid, 20 states, 4 terminals"), std::string::npos);
  EXPECT_NE(r.out.find("  <20> "), std::string::npos);  // designated terminal
  EXPECT_NE(r.out.find("  [10] "), std::string::npos);  // other terminal
  EXPECT_NE(r.out.find("    1R"), std::string::npos);   // robot start
  EXPECT_NE(r.out.find("    2H"), std::string::npos);   // human start
  // Row 10 of the case study, as drawn: obstacles, state 1 with the robot, obstacle, 16.
  EXPECT_NE(r.out.find("  10     #     #     1R    #    16     #     # "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\033["), std::string::npos);  // no colour codes with --color never
  const auto colored = run_rarl({"task", "show", "--color", "always"});
  EXPECT_NE(colored.out.find("\033["), std::string::npos);
}

TEST(TaskCli, ShowAppliesOverrides) {
  const auto r = run_rarl({"task", "show", "--color", "never", "--set", "start.robot=3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("    3R"), std::string::npos);
  EXPECT_NE(r.out.find("robot start (state 3)"), std::string::npos);
}

TEST(TaskCli, HelpForEveryCommand) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--help"}, {"task", "--help"}, {"task", "validate", "--help"}, {"task", "show", "--help"},
           {"rollout", "--help"}}) {
    const auto r = run_rarl(args);
    EXPECT_EQ(r.exit_code, 0) << args.front();
    EXPECT_NE(r.out.find("Usage"), std::string::npos);
  }
}

TEST(TaskCli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run_rarl({}).exit_code, 2);
  EXPECT_EQ(run_rarl({"frobnicate"}).exit_code, 2);
  EXPECT_EQ(run_rarl({"task", "validate"}).exit_code, 2);
  const auto missing = run_rarl({"task", "validate", "/no/such/file.yaml"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "error: /no/such/file.yaml: cannot open: No such file or directory (expected a readable task file)\n");
  const auto dir = run_rarl({"task", "validate", kSource + "/tasks"});
  EXPECT_EQ(dir.exit_code, 2);
  EXPECT_NE(dir.err.find("is a directory"), std::string::npos);
}

// Every command-line mistake is one line `error: rarl COMMAND: ...`, with the nearest right
// spelling where there is one (CLI11's own messages ran to two lines, without suggestions).
TEST(TaskCli, CommandLineMistakesAreOneLocatedLineWithASuggestion) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"train", "--seeds", "2"}, "error: rarl train: unknown option --seeds; did you mean --seed?"},
      {{"trian"}, "error: rarl: unknown command 'trian'; did you mean train?"},
      {{"assembly", "solv", "x.yaml"}, "error: rarl assembly: unknown command 'solv'; did you mean solve?"},
      {{"train", "--mode", "singel"}, "error: rarl train --mode: 'singel' is not one of single or adversarial; did you mean single?"},
      {{"task", "show", "--colour", "never"}, "error: rarl task show: unknown option --colour; did you mean --color?"},
      {{"train", "surplus"}, "error: rarl train: unexpected argument surplus"},
      {{}, "error: rarl: a command is required"},
  };
  for (const auto& [args, start] : cases) {
    const auto r = run_rarl(args);
    EXPECT_EQ(r.exit_code, 2) << start;
    EXPECT_EQ(r.err.rfind(start, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

struct Expectation {
  std::string file, location, fragment;
};

std::vector<Expectation> corpus_expectations() {
  std::ifstream in(kSource + "/tests/bad_tasks/EXPECTED.tsv");
  std::vector<Expectation> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Expectation e;
    std::getline(fields, e.file, '\t');
    std::getline(fields, e.location, '\t');
    std::getline(fields, e.fragment);
    out.push_back(e);
  }
  return out;
}

TEST(BadTaskCorpus, EveryFileIsListed) {
  std::set<std::string> listed, present;
  for (const auto& e : corpus_expectations()) listed.insert(e.file);
  for (const auto& entry : fs::directory_iterator(kSource + "/tests/bad_tasks"))
    if (entry.path().extension() == ".yaml") present.insert(entry.path().filename().string());
  EXPECT_EQ(listed, present);
  EXPECT_GE(present.size(), 40u);
}

TEST(BadTaskCorpus, EachGetsOneLocatedMessageAndExitCodeTwo) {
  for (const auto& e : corpus_expectations()) {
    const std::string path = kSource + "/tests/bad_tasks/" + e.file;
    const auto r = run_rarl({"task", "validate", path});
    EXPECT_EQ(r.exit_code, 2) << e.file << "\n" << r.err;
    const std::string prefix = "error: " + path + (e.location == "-" ? std::string(": ") : ":" + e.location + ": ");
    EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << e.file << ": " << r.err;
    EXPECT_NE(r.err.find(e.fragment), std::string::npos) << e.file << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << e.file << ": " << r.err;  // one message
    EXPECT_TRUE(r.out.empty()) << e.file;
    // The same file through a command that loads a task: the same message.
    const auto rollout = run_rarl({"rollout", "--task", path, "--robot", "W"});
    EXPECT_EQ(rollout.exit_code, 2) << e.file;
    EXPECT_EQ(rollout.err, r.err) << e.file;
  }
}

}  // namespace
}  // namespace rarl

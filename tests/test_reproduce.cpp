// `rarl reproduce` on a small budget: the report folder holds every file its page links to,
// and its tables agree with one another.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include <nlohmann/json.hpp>

#include "report/reproduce.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

TEST(Reproduce, TheReportHoldsEveryFileItLinksTo) {
  ReproduceOptions o;
  o.seeds = 2;
  o.episodes = 3;
  o.config.num_games = 8;
  o.config.rollout_steps = 32;
  o.config.total_steps = 8 * 32 * 2;
  o.out = fs::path(::testing::TempDir()) / ("rarl_report_" + std::to_string(getpid()));
  fs::remove_all(o.out);
  const fs::path index = reproduce(testing::workcell(), o);
  ASSERT_TRUE(fs::exists(index));
  std::ifstream in(index);
  const std::string html((std::istreambuf_iterator<char>(in)), {});
  const std::regex link(R"re((?:src|href)="([^"]+)")re");
  int links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator(); ++it) {
    ++links;
    EXPECT_TRUE(fs::exists(o.out / (*it)[1].str())) << (*it)[1].str();
  }
  EXPECT_GE(links, 10);  // figures per seed, frames, the GIF, the tables
  for (const char* f : {"results.md", "results.json", "episode.gif", "grid.svg", "figure3-seed2.svg"})
    EXPECT_TRUE(fs::exists(o.out / f)) << f;
  std::ifstream js(o.out / "results.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["rows"].size(), 2u * 2 * 5);  // seeds x robots x human models
  EXPECT_EQ(j["seeds"], 2);
  std::ifstream md(o.out / "results.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4 + 2 + 20);  // title, finding, header, rows
}

}  // namespace
}  // namespace rarl

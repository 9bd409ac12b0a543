// `rarl reproduce` on a small budget: the report folder holds every file its page links to,
// and its tables agree with one another.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include <nlohmann/json.hpp>

#include "assembly_tasks.hpp"
#include "core/run_folder.hpp"
#include "core/train_config.hpp"
#include "kinds/assembly/assembly_study.hpp"
#include "kinds/grid/grid_reproduction.hpp"
#include "temp_folder.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

// The links (src, href) of a report page; each must name a file next to it.
int count_existing_links(const fs::path& index) {
  std::ifstream in(index);
  const std::string html((std::istreambuf_iterator<char>(in)), {});
  const std::regex link(R"re((?:src|href)="([^"]+)")re");
  int links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator(); ++it) {
    ++links;
    EXPECT_TRUE(fs::exists(index.parent_path() / (*it)[1].str())) << (*it)[1].str();
  }
  return links;
}

TEST(Reproduce, TheReportHoldsEveryFileItLinksTo) {
  ReproduceOptions o;
  o.seeds = 2;
  o.episodes = 3;
  o.config.num_games = 8;
  o.config.rollout_steps = 32;
  o.config.total_steps = 8 * 32 * 2;
  o.out = testing::temp_root() / "rarl_report";
  fs::remove_all(o.out);
  const fs::path index = reproduce_paper(testing::file_of(testing::workcell()), o);
  ASSERT_TRUE(fs::exists(index));
  EXPECT_GE(count_existing_links(index), 10);  // figures per seed, frames, the GIF, the tables
  for (const char* f : {"results.md", "results.json", "episode.gif", "grid.svg", "figure3-seed2.svg", "figure3-late-seed2.svg"})
    EXPECT_TRUE(fs::exists(o.out / f)) << f;
  std::ifstream js(o.out / "results.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["rows"].size(), 2u * 2 * 7);  // seeds x robots x human models
  EXPECT_EQ(j["seeds"], 2);
  std::ifstream md(o.out / "results.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4 + 2 + 28);  // title, finding, header, rows
}

// The assembly study on a small budget: every file its page links to is there, and its JSON
// has a row per product, recipe and seed, each certified.
TEST(Reproduce, TheAssemblyStudyReportHoldsEveryFileItLinksTo) {
  AssemblyStudyOptions o;
  o.seeds = 2;
  o.config.num_games = 8;
  o.config.rollout_steps = 32;
  o.config.total_steps = 8 * 32 * 4;
  o.config.oracle_every = 2;
  o.generalist_products = "ops=3..5,order-strength=0.3,count=3";
  o.out = testing::temp_root() / "rarl_study";
  fs::remove_all(o.out);
  StudyProduct gearbox;
  gearbox.task = testing::assembly_from(testing::kGearboxAssembly);
  gearbox.name = "gearbox";
  gearbox.origin = "test";
  const std::vector<StudyProduct> products = {gearbox, generated_product(6, 1)};
  const fs::path index = study_assemblies(products, o);
  EXPECT_GE(count_existing_links(index), 1 + 2 * 2 * 2);  // the gap plot; per product and recipe a curve and a Gantt chart at least
  std::ifstream js(o.out / "results.json");
  const auto j = nlohmann::json::parse(js);
  ASSERT_EQ(j["products"].size(), 2u);
  for (const auto& p : j["products"]) {
    EXPECT_EQ(p["runs"].size(), 3u * 2) << p["name"];  // recipes x seeds
    int generalists = 0;
    for (const auto& r : p["runs"]) generalists += r["recipe"] == "generalist" && r["run"].get<std::string>().find("generalist-seed") != std::string::npos;
    EXPECT_EQ(generalists, 2) << "one generalist per seed, the same run for every product";
    EXPECT_TRUE(p["robust"]["value"].is_number()) << p["name"];
    for (const auto& r : p["runs"]) {
      EXPECT_TRUE(r["learned"]["nominal"].is_number() || r["learned"]["nominal_cut_off_at"].is_number());
      EXPECT_TRUE(r["learned"]["worst_exact"].get<bool>());
      // No robot beats the robust optimum.
      if (r["learned"]["worst"].is_number()) {
        EXPECT_GE(r["learned"]["worst"], p["robust"]["value"]);
      }
    }
  }
  EXPECT_FALSE(j["finding"].get<std::string>().empty());
  for (const char* f : {"gap.png", "gap.svg", "gearbox-rarl-curve.png", "gearbox-oracle-cooperative.svg", "gen6-generalist-cooperative.png",
                        "runs/generalist-seed2/policy.ckpt", "results.md"})
    EXPECT_TRUE(fs::exists(o.out / f)) << f;
  // The generalist learns from the rule until half its run (the recipe that measured best).
  const TrainConfig generalist = load_train_config((o.out / "runs/generalist-seed1" / run_files::kConfig).string(), {});
  EXPECT_EQ(generalist.teacher, "critical-path");
  EXPECT_EQ(generalist.teach, 1);
  EXPECT_EQ(generalist.teach_until, 0.5);
}

}  // namespace
}  // namespace rarl

// The assembly commands as a user runs them: task validate and show, rollout with tokens and
// its refusals, import of each quirk, generate, solve (text, JSON, plans, bounds), and the
// pictures.
#include <gtest/gtest.h>

#include <cairo.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include "cli_runner.hpp"
#include "temp_folder.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::run_rarl;

const std::string kSource = RARL_SOURCE_DIR;
const std::string kGearbox = kSource + "/tasks/gearbox_assembly.yaml";

fs::path scratch(const std::string& name) {
  const fs::path dir = testing::temp_root() / "rarl_assembly_cli";
  fs::create_directories(dir);
  return dir / name;
}

TEST(AssemblyCli, ValidateAndShow) {
  const auto v = run_rarl({"task", "validate", kGearbox, kSource + "/tasks/pump.yaml"});
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("gearbox-assembly: assembly of 5 operations (1 robot-only, 1 human-only), 5 precedence arcs, order strength 0.90, "
                       "human budget K=1 D=3"),
            std::string::npos)
      << v.out;
  const auto s = run_rarl({"task", "show", kGearbox, "--set", "human.mistakes=2"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(s.out.find("gear       bearing, shaft      -      5     own"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("critical path: housing -> shaft -> gear -> cover (4 + 5 + 5 + 2 = 16 at the faster agent)"), std::string::npos);
  EXPECT_NE(s.out.find("human budget: 2 mistakes (K), 3 delay units (D)"), std::string::npos);
  EXPECT_NE(s.out.find("only the robot: shaft; only the human: gear"), std::string::npos);
}

std::vector<json> lines_of(const testing::CliResult& r) { return r.json_lines(); }

TEST(AssemblyCli, RolloutPrintsEveryActionAndEndingThenASummary) {
  const auto r = run_rarl({"rollout", "--task", kGearbox, "--human", "start:housing, wait", "--robot", "wait,wait,wait,wait,wait,wait"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string first = r.out.substr(0, r.out.find('\n'));
  EXPECT_EQ(first, R"({"t":0,"agent":"human","action":"start:housing","op":"housing","event":"start","mistakes_left":1,"delay_left":3,"reward":0.0})");
  const auto lines = lines_of(r);
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(lines[1]["agent"], "robot");
  EXPECT_EQ(lines[1]["event"], "wait");
  EXPECT_EQ(lines[1]["reward"], -1.0);  // its wait ends at t = 1
  // The human's housing ends at t = 6: a finish line, then its next decision.
  bool finished = false;
  for (const auto& l : lines)
    if (l.value("event", "") == "finish" && l["op"] == "housing") finished = l["t"] == 6;
  EXPECT_TRUE(finished) << r.out;
  const json summary = lines.back();
  EXPECT_TRUE(summary["summary"]);
  EXPECT_EQ(summary["makespan"], nullptr);
  EXPECT_EQ(summary["terminated"], false);
  EXPECT_EQ(summary["truncated"], false);
  EXPECT_EQ(summary["mistakes_used"], 0);
  for (const char* key : {"steps", "t", "delay_used", "returns"}) EXPECT_TRUE(summary.contains(key)) << key;
}

TEST(AssemblyCli, RolloutOfAWholeEpisode) {
  // The nominal plan by hand: robot housing, shaft, cover; human bearing, gear. The human's
  // waits at t = 0 and 14 have work open to it (housing, cover) and use its delay budget.
  const std::string human = "wait,wait,wait,wait,start:bearing,wait,wait,wait,start:gear,wait,wait";
  const std::string robot = "start:housing,start:shaft,wait,wait,wait,wait,wait,start:cover";
  const auto r = run_rarl({"rollout", "--task", kGearbox, "--human", human, "--robot", robot});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = lines_of(r).back();
  EXPECT_EQ(summary["terminated"], true);
  EXPECT_EQ(summary["makespan"], 16);
  EXPECT_EQ(summary["delay_used"], 2);
  EXPECT_EQ(summary["returns"]["robot"], -16.0);
  EXPECT_EQ(summary["returns"]["human"], 16.0);
  const auto text = run_rarl({"rollout", "--task", kGearbox, "--format", "text", "--human", human, "--robot", robot});
  EXPECT_NE(text.out.find("episode: "), std::string::npos);
  EXPECT_NE(text.out.find("complete (makespan 16)"), std::string::npos) << text.out;
}

TEST(AssemblyCli, RefusedActionsAreLocatedAndNothingOfThemIsPrinted) {
  struct Case {
    std::vector<std::string> args;
    std::string located, fragment;
    size_t lines_before;
  };
  const Case cases[] = {
      // The robot starts gear before its predecessors (and the robot cannot do gear at all).
      {{"--human", "start:housing", "--robot", "start:bearing"}, "--robot:1:1", "predecessors are done (housing not done)", 1},
      {{"--human", "hold:cover"}, "--human:1:1", "only the robot may hold a part", 0},
      {{"--human", "start:gear", "--robot", "wait", "--set", "human.mistakes=0"}, "--human:1:1", "no mistakes are left", 0},
      // The second mistake, at t = 5 when the first ends: 1 + 5 waits + the defective gear printed first.
      {{"--human", "start:gear,start:cover", "--robot", "wait,wait,wait,wait,wait"}, "--human:1:12", "no mistakes are left", 7},
      {{"--human", "start:housng"}, "--human:1:1", "did you mean 'housing'?", 0},
      {{"--human", "stat:housing"}, "--human:1:1", "did you mean 'start'?", 0},
      {{"--human", "wait", "--set", "human.delay=0"}, "--human:1:1", "the human may not wait", 0},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"rollout", "--task", kGearbox};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = run_rarl(args);
    EXPECT_EQ(r.exit_code, 2) << c.located;
    EXPECT_EQ(r.err.rfind("error: " + c.located + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), static_cast<long>(c.lines_before)) << c.located << "\n" << r.out;
    EXPECT_EQ(r.out.find("summary"), std::string::npos);
  }
  const auto mode = run_rarl({"rollout", "--task", kGearbox, "--mode", "single", "--robot", "wait"});
  EXPECT_EQ(mode.exit_code, 2);
}

TEST(AssemblyCli, ImportWritesATaskAndSaysWhatItSkipped) {
  const auto r = run_rarl({"assembly", "import", kSource + "/tests/products/arcs_after_end.IN2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: "), std::string::npos);
  EXPECT_NE(r.err.find("2 arc lines after the end mark -1,-1 (line 6) ignored"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.rfind("kind: assembly\n", 0), 0u) << r.out;
  const fs::path out = scratch("jackson.yaml");
  const auto w = run_rarl({"assembly", "import", kSource + "/tests/products/JACKSON.IN2", "--out", out.string(), "--robot-factor", "2",
                           "--human-only", "0.2", "--robot-only", "0.1", "--seed", "4", "--mistakes", "0", "--delay", "1"});
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_NE(w.err.find("11 operations, 13 arcs, order strength 0.582"), std::string::npos) << w.err;
  const auto v = run_rarl({"task", "validate", out.string()});
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("assembly of 11 operations (1 robot-only, 2 human-only)"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("human budget K=0 D=1"), std::string::npos) << v.out;
  const auto alb = run_rarl({"assembly", "import", kSource + "/tests/products/small.alb"});
  EXPECT_EQ(alb.exit_code, 0) << alb.err;
  const auto bad = run_rarl({"assembly", "import", kSource + "/tests/products/cycle.IN2"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("cycle.IN2:5:1: the precedence graph has a cycle"), std::string::npos) << bad.err;
  const auto shares = run_rarl({"assembly", "import", kSource + "/tests/products/small.alb", "--human-only", "0.7", "--robot-only", "0.5"});
  EXPECT_EQ(shares.exit_code, 2);
  EXPECT_NE(shares.err.find("add up to 1.2"), std::string::npos) << shares.err;
}

TEST(AssemblyCli, GenerateReportsTheOrderStrengthItReached) {
  const fs::path out = scratch("gen.yaml");
  const auto r = run_rarl({"assembly", "generate", "--ops", "30", "--order-strength", "0.6", "--seed", "2", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("generated 30 operations"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(target 0.6)"), std::string::npos) << r.err;
  EXPECT_EQ(run_rarl({"task", "validate", out.string()}).exit_code, 0);
  EXPECT_EQ(run_rarl({"assembly", "generate", "--ops", "0", "--order-strength", "0.5"}).exit_code, 2);
  EXPECT_EQ(run_rarl({"assembly", "generate", "--ops", "5", "--order-strength", "1.5"}).exit_code, 2);
}

TEST(AssemblyCli, SolvePrintsTheValuesAndJson) {
  const auto text = run_rarl({"assembly", "solve", kGearbox});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("T_nom        = 16"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("T_rob(1, 3)  = 30"), std::string::npos) << text.out;
  const auto r = run_rarl({"assembly", "solve", kGearbox, "--json", "--mistakes", "0", "--delay", "0", "--plan"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"nominal", "robust", "exact", "states", "seconds", "baselines"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["nominal"], 16);
  EXPECT_EQ(j["robust"], 18);  // the human must take housing at t = 0 (6 units, not the robot's 4)
  EXPECT_EQ(j["exact"], true);
  EXPECT_EQ(j["budget"]["mistakes"], 0);
  for (const char* name : {"critical-path", "nominal-plan"}) {
    ASSERT_TRUE(j["baselines"].contains(name));
    EXPECT_GE(j["baselines"][name]["nominal"].get<int>(), 16);
    EXPECT_GE(j["baselines"][name]["worst"].get<int>(), 18);
  }
  ASSERT_TRUE(j["plan"]["nominal"].is_array());
  auto end_of = [](const json& plan) {
    int end = 0;
    for (const auto& w : plan) end = std::max(end, w["end"].get<int>());
    return end;
  };
  EXPECT_EQ(end_of(j["plan"]["nominal"]), 16);
  EXPECT_EQ(end_of(j["plan"]["robust"]), 18);  // played with the budgets asked for, not the file's
  for (const auto& w : j["plan"]["robust"]) EXPECT_NE(w["work"], "mistake");
}

TEST(AssemblyCli, PastTheStateLimitItPrintsBoundsAndSaysSo) {
  const auto r = run_rarl({"assembly", "solve", kSource + "/tasks/pump.yaml", "--json", "--max-states", "50"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["exact"], false);
  EXPECT_EQ(j["robust"], nullptr);
  const json& b = j["bounds"]["robust"];
  EXPECT_FALSE(b["exact"].get<bool>());
  EXPECT_NE(b["method"].get<std::string>().find("bounds"), std::string::npos);
  // The interval holds T_rob, which the default limit computes exactly.
  const auto whole = run_rarl({"assembly", "solve", kSource + "/tasks/pump.yaml", "--json"});
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const int t_rob = json::parse(whole.out)["robust"].get<int>();
  EXPECT_GE(b["lower"].get<int>(), j["bounds"]["nominal"]["lower"].get<int>());
  EXPECT_LE(b["lower"].get<int>(), t_rob);
  EXPECT_GE(b["upper"].get<int>(), t_rob);
  const auto text = run_rarl({"assembly", "solve", kSource + "/tasks/pump.yaml", "--max-states", "50"});
  EXPECT_NE(text.out.find("BOUNDS"), std::string::npos) << text.out;
}

// Each question the threshold search tells on stderr is answered truly: "yes" at a budget of
// at least T_rob, "no" below it (the pump: T_rob(1, 2) = 32, searched with too few states for
// the programme, so that some questions are answered and some stop).
TEST(AssemblyCli, WithProgressItTellsEachQuestionAndItsAnswerOnStderr) {
  const auto whole = run_rarl({"assembly", "solve", kSource + "/tasks/pump.yaml", "--json"});
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_EQ(whole.err, "");  // quick: nothing on stderr without --progress
  const int t_rob = json::parse(whole.out)["robust"].get<int>();
  const std::regex question(R"(T_rob\(1, 2\) <= (\d+)\? (yes|no|stopped))");
  std::map<std::string, int> answers;
  for (const char* limit : {"300", "500"}) {
    const auto r = run_rarl({"assembly", "solve", kSource + "/tasks/pump.yaml", "--json", "--max-states", limit, "--progress"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(json::accept(r.out));  // stdout is still the JSON alone
    EXPECT_NE(r.err.find("T_nom: 23"), std::string::npos) << r.err;
    for (std::sregex_iterator m(r.err.begin(), r.err.end(), question), end; m != end; ++m) {
      const int budget = std::stoi((*m)[1]);
      const std::string answer = (*m)[2];
      ++answers[answer];
      if (answer == "yes") {
        EXPECT_GE(budget, t_rob) << r.err;
      } else if (answer == "no") {
        EXPECT_LT(budget, t_rob) << r.err;
      }
    }
  }
  EXPECT_GE(answers["yes"], 1);
  EXPECT_GE(answers["no"], 1);
  EXPECT_GE(answers["stopped"], 1);
}

// A picture's pixels, read back with cairo.
struct Png {
  int width = 0, height = 0;
  std::vector<uint32_t> pixels;
  bool has(unsigned char r, unsigned char g, unsigned char b) const {
    for (uint32_t p : pixels)
      if (((p >> 16) & 255) == r && ((p >> 8) & 255) == g && (p & 255) == b) return true;
    return false;
  }
};

Png read_png(const fs::path& path) {
  Png png;
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    png.width = cairo_image_surface_get_width(s);
    png.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < png.height; ++y)
      for (int x = 0; x < png.width; ++x) png.pixels.push_back(reinterpret_cast<const uint32_t*>(data + y * stride)[x]);
  }
  cairo_surface_destroy(s);
  return png;
}

TEST(AssemblyCli, GanttChartsAndThePrecedenceGraph) {
  const fs::path base = scratch("gantt");
  const auto r = run_rarl({"assembly", "gantt", kGearbox, "--out", base.string() + ".png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, base.string() + ".png\n" + base.string() + ".svg\n");
  const Png png = read_png(base.string() + ".png");
  ASSERT_GT(png.width, 600);
  // The robust line (T_rob) is drawn in its blue, the mistake in its purple, rework in orange.
  EXPECT_TRUE(png.has(30, 80, 200));
  EXPECT_TRUE(png.has(240, 160, 40));
  std::ifstream svg(base.string() + ".svg");
  const std::string svg_text((std::istreambuf_iterator<char>(svg)), {});
  EXPECT_NE(svg_text.find("<svg"), std::string::npos);

  const fs::path rollout = scratch("rollout");
  const auto rr = run_rarl({"assembly", "gantt", kGearbox, "--out", rollout.string(), "--human", "start:housing", "--robot", "wait"});
  ASSERT_EQ(rr.exit_code, 0) << rr.err;
  EXPECT_TRUE(fs::exists(rollout.string() + ".png"));
  const auto bad = run_rarl({"assembly", "gantt", kGearbox, "--out", rollout.string(), "--human", "hold:cover"});
  EXPECT_EQ(bad.exit_code, 2);

  const fs::path graph = scratch("graph");
  const auto g = run_rarl({"assembly", "graph", kSource + "/tasks/pump.yaml", "--out", graph.string()});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const Png gp = read_png(graph.string() + ".png");
  EXPECT_GT(gp.height, 200);
  EXPECT_TRUE(gp.has(0xf7, 0xc9, 0xc9));  // a robot-only operation's fill
  EXPECT_TRUE(gp.has(0xc9, 0xec, 0xce));  // a human-only operation's fill
  std::ifstream gs(graph.string() + ".svg");
  const std::string gs_text((std::istreambuf_iterator<char>(gs)), {});
  EXPECT_NE(gs_text.find("leak&#45;test"), std::string::npos);  // every operation is in the drawing
  EXPECT_EQ(run_rarl({"assembly", "graph"}).exit_code, 2);
  EXPECT_EQ(run_rarl({"assembly", "graph", kSource + "/tasks/workcell.yaml"}).exit_code, 2);
}

}  // namespace
}  // namespace rarl

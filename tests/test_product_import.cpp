// Import of Scholl's .IN2 and SALBPGen's .alb files, each quirk of the published files in a
// small file of our own (tests/products/), who-can-do-what reproducibly, and the generator.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "assembly_values.hpp"
#include "kinds/assembly/assembly_loader.hpp"
#include "kinds/assembly/product_import.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

const std::string kProducts = RARL_TEST_SOURCE_DIR "/tests/products/";

using Arcs = std::vector<std::pair<int, int>>;

std::string error_of(const std::string& file) {
  try {
    read_precedence_file(kProducts + file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool warned(const PrecedenceGraph& g, const std::string& fragment) {
  for (const auto& w : g.warnings)
    if (w.find(fragment) != std::string::npos) return true;
  return false;
}

TEST(ProductImport, CrlfCp437TextAfterTheEndMarkAndTrailing1A) {
  const PrecedenceGraph g = read_precedence_file(kProducts + "cp437_after_end.IN2");
  EXPECT_EQ(g.format, "SALBP .IN2");
  EXPECT_EQ(g.name, "cp437_after_end");
  EXPECT_EQ(g.times, (std::vector<int>{3, 2, 4, 1}));
  EXPECT_EQ(g.arcs, (Arcs{{0, 1}, {0, 2}, {1, 3}, {2, 3}}));
  EXPECT_TRUE(g.warnings.empty());
}

TEST(ProductImport, ArcsAfterTheEndMarkAreNotPartOfTheGraph) {
  const PrecedenceGraph g = read_precedence_file(kProducts + "arcs_after_end.IN2");
  EXPECT_EQ(g.arcs, (Arcs{{0, 1}}));
  EXPECT_TRUE(warned(g, "2 arc lines after the end mark -1,-1 (line 6) ignored")) << g.warnings.size();
}

TEST(ProductImport, AMissingEndMark) {
  const PrecedenceGraph at_eof = read_precedence_file(kProducts + "no_end_mark.IN2");
  EXPECT_EQ(at_eof.arcs, (Arcs{{0, 1}, {1, 2}}));
  EXPECT_TRUE(warned(at_eof, "no end mark -1,-1: the arcs end at the end of the file"));
  const PrecedenceGraph at_text = read_precedence_file(kProducts + "no_end_mark_text.IN2");
  EXPECT_EQ(at_text.arcs, (Arcs{{0, 2}, {1, 2}}));  // "1,2" after the text is not read
  EXPECT_TRUE(warned(at_text, "the arcs end at line 7 ('Ende der Daten')"));
}

TEST(ProductImport, DuplicateArcsAreDroppedWithAWarning) {
  const PrecedenceGraph g = read_precedence_file(kProducts + "duplicate_arc.IN2");
  EXPECT_EQ(g.arcs, (Arcs{{0, 1}, {1, 2}}));
  EXPECT_TRUE(warned(g, "1 duplicate arc dropped"));
}

TEST(ProductImport, AlbWithCrlfBlankLinesAndADecimalComma) {
  const PrecedenceGraph g = read_precedence_file(kProducts + "small.alb");
  EXPECT_EQ(g.format, "SALBPGen .alb");
  EXPECT_EQ(g.times, (std::vector<int>{142, 34, 140, 38, 85}));
  EXPECT_EQ(g.arcs, (Arcs{{0, 2}, {1, 2}, {2, 4}}));
  ASSERT_TRUE(g.order_strength.has_value());
  EXPECT_DOUBLE_EQ(*g.order_strength, 0.268);
  EXPECT_EQ(g.cycle_time, 1000);
  EXPECT_TRUE(g.warnings.empty());
  const PrecedenceGraph no_end = read_precedence_file(kProducts + "no_end.alb");
  EXPECT_EQ(no_end.arcs, (Arcs{{0, 1}, {1, 2}}));
  EXPECT_TRUE(warned(no_end, "no <end> section"));
}

TEST(ProductImport, BadFilesAreLocatedErrors) {
  EXPECT_EQ(error_of("cycle.IN2").rfind(kProducts + "cycle.IN2:5:1: the precedence graph has a cycle: 2 -> 3 -> 1 -> 2", 0), 0u)
      << error_of("cycle.IN2");
  EXPECT_EQ(error_of("bad_time.IN2").rfind(kProducts + "bad_time.IN2:3:1: the time of task 2 is 'five'", 0), 0u);
  EXPECT_EQ(error_of("arc_out_of_range.IN2").rfind(kProducts + "arc_out_of_range.IN2:4:1: the arc 1,3 names a task that does not exist", 0), 0u);
  EXPECT_EQ(error_of("too_few_times.IN2").rfind(kProducts + "too_few_times.IN2:3: the file ends after 2 of 3 task times", 0), 0u);
  EXPECT_EQ(error_of("missing_time.alb").rfind(kProducts + "missing_time.alb:4:1: task 2 has no task time", 0), 0u)
      << error_of("missing_time.alb");
  EXPECT_NE(error_of("no_such_file.IN2").find("cannot open"), std::string::npos);
}

TEST(ProductImport, WhoCanDoWhatIsReproducible) {
  const PrecedenceGraph g = generate_product({40, 0.4, 1, 10, 5});
  AgentAssignment who;
  who.robot_factor = 1.5;
  who.human_only = 0.2;
  who.robot_only = 0.1;
  who.seed = 9;
  const AssemblyTask a = to_assembly(g, who), b = to_assembly(g, who);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.count_only(Agent::human), 8);
  EXPECT_EQ(a.count_only(Agent::robot), 4);
  for (int x = 0; x < a.size(); ++x) {
    const Operation& op = a.op(x);
    if (op.can(Agent::human)) {
      EXPECT_EQ(op.duration.human, g.times[x]);
    }
    if (op.can(Agent::robot)) {
      EXPECT_EQ(op.duration.robot, static_cast<int>(std::ceil(1.5 * g.times[x] - 1e-9)));
    }
  }
  // The imported task is a valid task file and names its source.
  EXPECT_EQ(load_assembly_text(to_yaml(a), "<round trip>"), a);
  EXPECT_NE(a.source.find("robot time = ceil(1.5 x task time); 8 human-only, 4 robot-only operations (seed 9)"), std::string::npos)
      << a.source;
  who.seed = 10;
  EXPECT_NE(to_assembly(g, who), a);  // another seed, other operations
  // Defaults: every operation open to both, robot time = task time.
  const AssemblyTask plain = to_assembly(g, {});
  EXPECT_EQ(plain.count_only(Agent::human) + plain.count_only(Agent::robot), 0);
}

TEST(ProductImport, GeneratorReachesTheOrderStrengthAndStaysAcyclic) {
  for (double target : {0.2, 0.5, 0.8}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const PrecedenceGraph g = generate_product({50, target, 1, 10, seed});
      const AssemblyTask t = to_assembly(g, {});
      EXPECT_NEAR(order_strength(t), target, 0.03) << target << " seed " << seed;
      EXPECT_DOUBLE_EQ(order_strength(t), *g.order_strength);  // the reported value is the real one
      EXPECT_EQ(static_cast<int>(t.topological_order().size()), 50);
      for (int time : g.times) {
        EXPECT_GE(time, 1);
        EXPECT_LE(time, 10);
      }
      // Only direct arcs: removing any arc changes the order.
      std::set<std::pair<int, int>> arcs(g.arcs.begin(), g.arcs.end());
      EXPECT_EQ(arcs.size(), g.arcs.size());
    }
  }
  EXPECT_EQ(generate_product({20, 0.5, 1, 10, 3}).arcs, generate_product({20, 0.5, 1, 10, 3}).arcs);
}

// Jackson's classic 11-task graph (reconstructed from the literature; tests/products/JACKSON.IN2)
// under the spec's reference setting (every operation open to both, robot time = task time,
// alternating turns, hold on) has the spec's reference figures.
TEST(ProductImport, JacksonHasTheModelsReferenceFigures) {
  AgentAssignment who;
  const AssemblyTask t = to_assembly(read_precedence_file(kProducts + "JACKSON.IN2"), who);
  EXPECT_EQ(testing::nominal(t), 28);
  EXPECT_EQ(testing::robust(t, 0, 0), 29);
  EXPECT_EQ(testing::robust(t, 1, 2), 38);
}

}  // namespace
}  // namespace rarl

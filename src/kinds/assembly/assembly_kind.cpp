#include "kinds/assembly/assembly_kind.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <cmath>

#include "core/kind_registry.hpp"
#include "kinds/assembly/assembly_environment.hpp"
#include "kinds/assembly/assembly_eval_text.hpp"
#include "kinds/assembly/assembly_graph_input.hpp"
#include "kinds/assembly/assembly_humans.hpp"
#include "kinds/assembly/assembly_loader.hpp"
#include "kinds/assembly/assembly_rollout.hpp"
#include "kinds/assembly/assembly_service.hpp"
#include "kinds/assembly/assembly_study.hpp"
#include "kinds/assembly/assembly_text.hpp"
#include "kinds/assembly/assembly_vec_game.hpp"
#include "kinds/assembly/assembly_teacher.hpp"
#include "kinds/assembly/oracle_human.hpp"
#include "kinds/assembly/training_products.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

const AssemblyTask& assembly(const TaskFile& t) { return t.as<AssemblyTask>(); }

class AssemblyKind final : public Kind {
 public:
  std::string_view name() const override { return "assembly"; }

  TaskFile load(std::string_view text, const std::string& source, std::span<const Override> overrides,
                const YAML::Node* document) const override {
    return assembly_task_file(load_assembly_text(text, source, overrides, document));
  }
  std::string to_yaml(const TaskFile& t) const override { return rarl::to_yaml(assembly(t)); }
  std::string summary(const TaskFile& t) const override { return assembly_summary(assembly(t)); }
  std::string draw(const TaskFile& t, bool) const override { return draw_assembly(assembly(t)); }
  Json facts(const TaskFile& t) const override {
    Json ids = Json::array();
    for (const Operation& op : assembly(t).operations) ids.push_back(op.id);
    return {{"operations", ids}};
  }

  ObservationSpec observation_spec(const TaskFile& t) const override { return assembly_observation_spec(assembly(t)); }
  int num_actions(const TaskFile& t) const override { return num_assembly_actions(assembly(t).size()); }

  // settings.human: a scripted human plays inside the batch, which then shows the robot alone.
  std::unique_ptr<BatchedGame> make_batch(const TaskFile& t, int num_games, uint64_t seed, const PlaySettings& s) const override {
    if (s.exploring_starts > 0)
      throw InputError({"exploring_starts", 0, 0}, "an assembly starts from its empty product",
                       "exploring_starts: 0 (exploring starts are the grid's)");
    std::shared_ptr<const ScriptedHuman> human;
    if (!s.human.empty()) human = make_scripted_human(s.human, assembly(t));
    return std::make_unique<AssemblyVecGame>(std::make_shared<const AssemblyLayout>(assembly(t)), num_games, human, seed);
  }
  std::unique_ptr<Environment> make_environment(const TaskFile& t, const PlaySettings& s) const override {
    return make_assembly_environment(assembly(t), s);
  }

  TrainingGames training_games(const TaskFile& t, const TrainConfig& run, const PolicyFactory& copies,
                               const RankShare& share) const override {
    const AssemblyTask& task = assembly(t);
    TrainConfig c = run;  // this rank's seed; the products are the run's, drawn from its own
    c.seed = share.seed(run.seed);
    if (c.network == "cnn")
      throw InputError({"train.network", 0, 0}, "a cnn needs a grid; an assembly's observation is a vector",
                       "train.network: mlp for assembly tasks");
    std::vector<AssemblyTask> products = training_products(task, run);
    const std::vector<std::string> humans = c.mode == "single" ? training_humans(c) : std::vector<std::string>{};
    // Across products each rank plays every ranks-th of them (rank 0 the task itself), so that
    // N ranks share the products' oracles and teachers; fewer products than ranks: all of them.
    std::vector<int> numbers(products.size());
    std::iota(numbers.begin(), numbers.end(), 0);
    if (share.ranks > 1 && products.size() >= static_cast<size_t>(share.ranks)) {
      std::vector<AssemblyTask> mine;
      std::vector<int> kept;
      for (size_t i = static_cast<size_t>(share.rank); i < products.size(); i += static_cast<size_t>(share.ranks))
        mine.push_back(std::move(products[i])), kept.push_back(static_cast<int>(i));
      products = std::move(mine), numbers = std::move(kept);
    }
    if (products.size() > 1 || humans.size() > 1 || numbers[0] != 0)  // (a rank's one product need not be the task)
      return training_across(t, products, numbers, humans, c, copies);
    auto layout = std::make_shared<const AssemblyLayout>(task);
    TrainingGames g;
    g.shape = network_input(t, c);
    std::shared_ptr<const ScriptedHuman> human;
    if (c.mode == "single" && c.human == "worst-case") {
      auto oracle = std::make_shared<OracleHuman>(task, c, copies(g.shape, layout->num_actions));
      g.opponent = oracle;
      human = oracle;
    } else if (c.mode == "single") {
      try {
        human = make_scripted_human(c.human, task);
      } catch (const std::invalid_argument& e) {
        throw InputError({"train.human", 0, 0}, e.what(), std::string("one of worst-case, ") + kScriptedHumanNames);
      }
    }
    auto games = std::make_unique<AssemblyVecGame>(layout, c.num_games, std::move(human), c.seed ^ 0x5eedull);
    g.describe = [p = games.get()](int game, int, Json& j) {
      if (p->terminated()[game]) j["makespan"] = p->episode_times()[game];
    };
    add_teacher(g, *games, products, c);
    g.batch = std::move(games);
    return g;
  }
  // Several products in one batch (train.products, train.generate), several humans mixed per
  // game (train.human: a list), or both: one entry per product and human, each episode drawing
  // its own. Several products need the graph network, which reads a product of any size; the
  // humans are scripted, or an exact oracle per product.
  // `numbers`: each product's number in the run's list (the metrics say which).
  TrainingGames training_across(const TaskFile& t, const std::vector<AssemblyTask>& products, const std::vector<int>& numbers,
                                const std::vector<std::string>& humans, const TrainConfig& c, const PolicyFactory& copies) const {
    const bool across = products.size() > 1 || numbers[0] != 0;
    const std::string where = !across ? "train.human" : c.generate.empty() ? "train.products" : "train.generate";
    if (across && c.network != "graph")
      throw InputError({where, 0, 0}, "training across products needs a network that reads any size",
                       "train.network: graph");
    if (c.mode != "single")
      throw InputError({where, 0, 0}, "across products the robot trains with a human it does not learn from",
                       std::string("train.mode: single and train.human: one of worst-case, ") + kScriptedHumanNames);
    std::vector<AssemblyProduct> mix;
    std::vector<const AssemblyTask*> graphs;
    std::vector<std::shared_ptr<OracleHuman>> oracles;
    // train.oracle_states is shared among the products' oracles, so that memory stays bounded.
    TrainConfig each = c;
    each.oracle_states = std::max<int64_t>(1, c.oracle_states / static_cast<int64_t>(products.size()));
    for (const AssemblyTask& p : products) {
      auto layout = std::make_shared<const AssemblyLayout>(p);
      for (const std::string& spec : humans) {
        std::shared_ptr<const ScriptedHuman> human;
        if (spec == "worst-case") {
          // Each product's oracle reads the robot through that product's own observation.
          const TaskFile own = assembly_task_file(p);
          oracles.push_back(std::make_shared<OracleHuman>(p, each, copies(network_input(own, c), num_actions(own))));
          human = oracles.back();
        } else {
          try {
            human = make_scripted_human(spec, p);
          } catch (const std::invalid_argument& e) {
            throw InputError({"train.human", 0, 0}, e.what(), std::string("one of worst-case, ") + kScriptedHumanNames);
          }
        }
        mix.push_back({layout, std::move(human)});
      }
      graphs.push_back(&p);
    }
    auto games = std::make_unique<AssemblyVecGame>(std::move(mix), c.num_games, c.seed ^ 0x5eedull);
    TrainingGames g;
    if (across) {
      g.shape = {games->observation_size(), 1, 1};
      g.shape.graph = std::make_shared<const GraphInput>(assembly_graph_input(graphs));
    } else {
      g.shape = network_input(t, c);
    }
    g.describe = [p = games.get(), across, mixed = humans.size() > 1, humans, numbers](int game, int, Json& j) {
      if (p->terminated()[game]) j["makespan"] = p->episode_times()[game];
      const int entry = p->episode_entries()[game];
      if (across) j["product"] = numbers[static_cast<size_t>(p->product_of_entry(entry))];
      if (mixed) j["human"] = humans[static_cast<size_t>(entry) % humans.size()];
    };
    if (!oracles.empty()) g.opponent = std::make_shared<OracleHumans>(std::move(oracles));
    if (across && c.curriculum > 0) {
      // From the smallest quarter of the products to all of them over train.curriculum of the run.
      g.curriculum = [p = games.get(), count = static_cast<double>(products.size()), share = c.curriculum](double progress) {
        p->draw_among_smallest(static_cast<int>(std::ceil(count * std::min(1.0, 0.25 + 0.75 * progress / share))));
      };
      g.curriculum(0.0);
      games->reset();  // the first episodes too
    }
    add_teacher(g, *games, products, c);
    g.batch = std::move(games);
    return g;
  }

  // train.teach: the exact programme or the critical-path rule labels the robot's decisions
  // (assembly_teacher.hpp).
  static void add_teacher(TrainingGames& g, const AssemblyVecGame& batch, const std::vector<AssemblyTask>& products,
                          const TrainConfig& c) {
    if (c.teach <= 0) return;
    auto teacher = std::make_shared<AssemblyTeacher>(products, c.teacher, c.teach_states);
    if (teacher->products_taught() == 0)
      throw InputError({"train.teach", 0, 0},
                       fmt::format("no product of the run is within {} states of the exact programme", c.teach_states),
                       "smaller products, or a larger train.teach_states");
    g.teacher = [teacher, &batch](std::span<int32_t> expert) { teacher->label(batch, expert); };
  }

  // The graph network reads the observation beside the task's graph, so one network runs on
  // products of any size; the MLP reads the observation alone.
  ObservationShape network_input(const TaskFile& t, const TrainConfig& c) const override {
    ObservationShape s{assembly_observation_size(assembly(t).size()), 1, 1};
    if (c.network == "graph") s.graph = std::make_shared<const GraphInput>(assembly_graph_input(assembly(t)));
    return s;
  }
  std::string partner(const TrainConfig& c) const override {
    return c.human.find(',') == std::string::npos ? "with the " + c.human + " human" : "with the humans " + c.human;
  }

  void rollout(const TaskFile& t, const RolloutRequest& r, std::ostream& out) const override { assembly_rollout(assembly(t), r, out); }
  void evaluate(std::span<TrainedRun> runs, const EvalRequest& r, std::ostream& out) const override {
    evaluate_assembly_runs(runs, r, out);
  }
  std::vector<fs::path> render(TrainedRun&, const RenderRequest&) const override {
    throw InputError({"render", 0, 0}, "draws the episodes of grid runs",
                     "expected a grid run; for an assembly run, rarl eval RUN --gantt FILE draws an episode");
  }

  std::string_view suite() const override { return "assembly"; }
  fs::path reproduce(const ReproduceRequest& r) const override {
    if (!r.task_file.empty())
      throw InputError({"--task", 0, 0}, "the assembly suite takes its products from --products and --sizes",
                       "expected --products FILE... (assembly task files)");
    AssemblyStudyOptions o;
    o.seeds = r.seeds;
    o.workers = r.workers;
    o.out = r.out.empty() ? "reports/assembly" : r.out;
    // The suite's defaults: the same budget for every product, and the worst-case human
    // refreshed every 5 iterations, set so the whole study of 3 seeds fits in 15 minutes on two
    // cores (README, "The assembly study"); --set train.KEY=VALUE overrides them.
    std::vector<Override> overrides = {{"train.total_steps", "200000"}, {"train.oracle_every", "5"}};
    overrides.insert(overrides.end(), r.train_overrides.begin(), r.train_overrides.end());
    o.config = load_train_config(r.config_file, overrides);
    o.values.max_states = r.max_states;
    o.progress = r.progress;
    o.ranks = r.ranks;
    std::vector<StudyProduct> list;
    for (const auto& f : r.products) {
      StudyProduct p;
      p.task = expect_kind(load_task_file(f), name(), f).as<AssemblyTask>();
      p.name = p.task.name;
      p.origin = "example " + f;
      list.push_back(std::move(p));
    }
    for (int n : r.sizes) {
      if (n < 1 || n > kMaxOperations)
        throw InputError({"--sizes", 0, 0}, fmt::format("a product of {} operations", n), fmt::format("expected 1 to {}", kMaxOperations));
      list.push_back(generated_product(n, 1));
    }
    if (o.progress)
      o.progress(fmt::format("assembly study: {} products x {} seeds, adversarial training, {} steps per run", list.size(),
                             r.seeds, o.config.total_steps));
    return study_assemblies(list, o);
  }

  std::unique_ptr<ServedRun> serve(TrainedRun& run, const ServeOptions& options) const override {
    return serve_assembly(run, options);
  }
};

}  // namespace

const Kind& assembly_kind() {
  static const AssemblyKind kind;
  return kind;
}

namespace {
const KindRegisterer registered(assembly_kind());
}  // namespace

}  // namespace rarl

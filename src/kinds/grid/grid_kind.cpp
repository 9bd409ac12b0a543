#include "kinds/grid/grid_kind.hpp"

#include <fmt/format.h>

#include "core/kind_registry.hpp"
#include "util/input_error.hpp"
#include "kinds/grid/grid_environment.hpp"
#include "kinds/grid/grid_eval.hpp"
#include "kinds/grid/grid_eval_text.hpp"
#include "kinds/grid/grid_frames.hpp"
#include "kinds/grid/grid_loader.hpp"
#include "kinds/grid/grid_pictures.hpp"
#include "kinds/grid/grid_reproduction.hpp"
#include "kinds/grid/grid_rollout.hpp"
#include "kinds/grid/grid_service.hpp"
#include "kinds/grid/grid_text.hpp"
#include "kinds/grid/grid_vec_game.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

const GridTask& grid(const TaskFile& t) { return t.as<GridTask>(); }

// Who is on the grid in training: the robot alone, or both agents learning.
GridMode training_mode(const TrainConfig& c) { return c.mode == "adversarial" ? GridMode::multi : GridMode::single; }

class GridKind final : public Kind {
 public:
  std::string_view name() const override { return "grid"; }

  TaskFile load(std::string_view text, const std::string& source, std::span<const Override> overrides,
                const YAML::Node* document) const override {
    return grid_task_file(load_grid_text(text, source, overrides, document));
  }
  std::string to_yaml(const TaskFile& t) const override { return rarl::to_yaml(grid(t)); }

  std::string summary(const TaskFile& task) const override {
    const GridTask& t = grid(task);
    std::string designated;
    for (StateId s : t.designated) designated += (designated.empty() ? "" : ", ") + std::to_string(s);
    return fmt::format("{}: {} x {} grid, {} states, {} terminals, designated {}", t.name, t.rows, t.cols, t.num_states(),
                       t.terminals.size(), designated);
  }
  std::string draw(const TaskFile& t, bool colour) const override { return draw_task(grid(t), colour); }
  Json facts(const TaskFile& t) const override { return {{"rows", grid(t).rows}, {"cols", grid(t).cols}}; }

  ObservationSpec observation_spec(const TaskFile& t) const override { return grid_observation_spec(grid(t)); }
  int num_actions(const TaskFile&) const override { return kGridActions; }

  std::unique_ptr<BatchedGame> make_batch(const TaskFile& t, int num_games, uint64_t seed, const PlaySettings& s) const override {
    auto batch = std::make_unique<GridVecGame>(grid(t), grid_mode_of(s.mode), num_games);
    if (s.exploring_starts > 0) {
      batch->set_exploring_starts(s.exploring_starts, seed);
      batch->reset();
    }
    return batch;
  }
  std::unique_ptr<Environment> make_environment(const TaskFile& t, const PlaySettings& s) const override {
    return make_grid_environment(grid(t), s);
  }

  TrainingGames training_games(const TaskFile& t, const TrainConfig& c, const PolicyFactory&,
                               const RankShare& share) const override {
    if (c.network == "graph")
      throw InputError({"train.network", 0, 0}, "a graph network reads an assembly's precedence graph; a grid has none",
                       "train.network: mlp or cnn for grid tasks");
    auto batch = std::make_unique<GridVecGame>(grid(t), training_mode(c), c.num_games);
    batch->set_exploring_starts(c.exploring_starts, share.seed(c.seed));
    batch->reset();
    TrainingGames g;
    g.describe = [p = batch.get()](int game, int slot, Json& j) {
      j["terminal"] = p->episode_terminals()[static_cast<size_t>(game) * p->num_agents() + slot];
    };
    g.shape = network_input(t, c);
    g.batch = std::move(batch);
    return g;
  }
  ObservationShape network_input(const TaskFile& t, const TrainConfig& c) const override {
    // The network reads the entries that vary in the run's own game.
    return {kNumChannels, grid(t).rows, grid(t).cols, GridLayout(grid(t), training_mode(c)).varying_inputs()};
  }
  std::string partner(const TrainConfig&) const override { return "alone"; }

  void rollout(const TaskFile& t, const RolloutRequest& r, std::ostream& out) const override { grid_rollout(grid(t), r, out); }
  void evaluate(std::span<TrainedRun> runs, const EvalRequest& r, std::ostream& out) const override {
    evaluate_grid_runs(runs, r, out);
  }
  std::vector<fs::path> render(TrainedRun& run, const RenderRequest& r) const override {
    const GridTask& task = grid(run.task());
    const GridEvaluation ev = evaluate_run(run, r.human, 1, true, r.seed);
    const std::vector<GridFrame> frames = episode_frames(task, ev.moves, !ev.human_model.empty());
    fs::create_directories(r.out);
    const std::vector<fs::path> files = {r.out / "start.png", r.out / "grid.png", r.out / "grid.svg", r.out / "episode.gif"};
    render_frame(task, frames.front(), files[0]);
    render_frame(task, frames.back(), files[1]);
    render_frame(task, frames.back(), files[2]);
    write_gif(task, frames, files[3]);
    return files;
  }

  std::string_view suite() const override { return "paper"; }
  fs::path reproduce(const ReproduceRequest& r) const override {
    const std::string source = r.task_file.empty() ? std::string(kBuiltinSource) : r.task_file;
    const TaskFile task = expect_kind(r.task_file.empty() ? builtin_task(r.task_overrides) : load_task_file(r.task_file, r.task_overrides),
                                      name(), source);
    ReproduceOptions o;
    o.seeds = r.seeds;
    o.episodes = r.episodes;
    o.workers = r.workers;
    o.out = r.out.empty() ? "reports/reproduction" : r.out;
    o.config = load_train_config(r.config_file, r.train_overrides);
    o.progress = r.progress;
    o.ranks = r.ranks;
    if (o.progress)
      o.progress(fmt::format("reproducing on '{}': {} seeds x (robot alone, robot with a learning human)", task.name(), r.seeds));
    return reproduce_paper(task, o);
  }

  std::unique_ptr<ServedRun> serve(TrainedRun& run, const ServeOptions&) const override { return serve_grid(run); }
};

}  // namespace

const Kind& grid_kind() {
  static const GridKind kind;
  return kind;
}

namespace {
const KindRegisterer registered(grid_kind());
}  // namespace

}  // namespace rarl

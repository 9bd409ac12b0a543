#pragma once
// A kind of task: the grid of the paper, the shared-state assembly, whatever comes next.
// Everything that differs between kinds is asked of its Kind, so the learner, the evaluation
// commands, the service and the Python module hold a `const Kind&` (a TaskFile's, a run's) and
// never ask which kind it is. Each kind lives in its own folder (src/kinds/KIND/) and registers
// itself (kind_registry.hpp); README, "Layout", says how to add one.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/batched_game.hpp"
#include "core/collective.hpp"
#include "core/environment.hpp"
#include "core/observation_shape.hpp"
#include "core/policy.hpp"
#include "core/run_folder.hpp"
#include "core/served_run.hpp"
#include "core/task_file.hpp"
#include "core/train_config.hpp"
#include "core/training_games.hpp"
#include "util/override.hpp"

namespace YAML {
class Node;
}

namespace rarl {

// `rarl rollout`: scripted actions played through one game, a JSON line (or a table row) each.
struct RolloutRequest {
  std::string mode;                         // empty: the kind's default
  std::optional<std::string> robot, human;  // each agent's actions, in the kind's notation
  bool text = false;                        // a table instead of JSON Lines
};

// `rarl eval RUN...`: a trained robot against human models.
struct EvalRequest {
  std::string human;  // the human model; empty: the kind's default for the run
  std::string gantt;  // draw the first episode here
  int episodes = 100;
  uint64_t seed = 1;
  bool greedy = false, json = false;
  bool matrix = false;   // every human model against each run's robot
  bool certify = false;  // the exact values beside the robot's
  int64_t max_states = 4'000'000;
  double milp_seconds = 10;
  int threads = 1;       // the exact worst case's network questions spread over these
  std::function<void(const std::string&)> progress;  // a line about files written, and such
};

// `rarl render RUN`: pictures of one greedy episode, into the folder `out` (made if need be).
struct RenderRequest {
  std::string human;
  uint64_t seed = 1;
  std::filesystem::path out;
};

// `rarl reproduce --suite NAME`: a kind's study, trained and evaluated end to end.
struct ReproduceRequest {
  std::string task_file;                  // --task; empty when not given
  std::vector<Override> task_overrides;   // --set on task keys
  std::string config_file;                // --config
  std::vector<Override> train_overrides;  // --set train.KEY=VALUE
  int seeds = 3, episodes = 100, workers = 2;
  std::filesystem::path out;              // empty: the suite's own default
  std::vector<std::string> products;      // assembly task files
  std::vector<int> sizes;                 // generated products of these many operations
  int64_t max_states = 4'000'000;
  std::function<void(const std::string&)> progress;  // one line per finished step
  // A data-parallel run's ranks (rarl reproduce --nproc, or torchrun's variables): each trains
  // its share of the runs into the one folder; rank 0 then evaluates and reports. Null: alone.
  Collective* ranks = nullptr;
};

class Kind {
 public:
  virtual ~Kind() = default;

  // The name task files give in `kind:`.
  virtual std::string_view name() const = 0;

  // ---- task files
  // Every problem is an InputError at its line and column; a task that comes back is valid.
  // `document`: the text's YAML document, already loaded (null when the text is not YAML).
  virtual TaskFile load(std::string_view text, const std::string& source, std::span<const Override> overrides,
                        const YAML::Node* document) const = 0;
  virtual std::string to_yaml(const TaskFile& task) const = 0;
  virtual std::string summary(const TaskFile& task) const = 0;        // one line: rarl task validate
  virtual std::string draw(const TaskFile& task, bool colour) const = 0;  // for a terminal: rarl task show
  // What the task tells of itself beyond its name, for programs (the Python Task's attributes):
  // {"rows", "cols"} of a grid, {"operations"} of an assembly.
  virtual Json facts(const TaskFile& task) const = 0;

  // ---- games
  virtual ObservationSpec observation_spec(const TaskFile& task) const = 0;
  virtual int num_actions(const TaskFile& task) const = 0;
  // A plain batch of `num_games` games (no training aids); `seed` feeds what plays by chance.
  virtual std::unique_ptr<BatchedGame> make_batch(const TaskFile& task, int num_games, uint64_t seed,
                                                  const PlaySettings& settings) const = 0;
  virtual std::unique_ptr<Environment> make_environment(const TaskFile& task, const PlaySettings& settings) const = 0;

  // ---- learning
  // The games a run trains on (InputError for settings the kind does not take); `copies` makes
  // frozen copies of the robot for an opponent that answers it; `share`: this rank's, of a
  // data-parallel run (its seed: share.seed(config.seed)).
  virtual TrainingGames training_games(const TaskFile& task, const TrainConfig& config, const PolicyFactory& copies,
                                       const RankShare& share) const = 0;
  // What the run's network reads: as training_games' shape.
  virtual ObservationShape network_input(const TaskFile& task, const TrainConfig& config) const = 0;
  // Whom the robot trains with when it is not against a learning human (train --mode single),
  // as the start of `rarl train` says it: "alone", "with the cooperative human".
  virtual std::string partner(const TrainConfig& config) const = 0;

  // ---- the command line's work of this kind; text goes to `out`
  virtual void rollout(const TaskFile& task, const RolloutRequest& request, std::ostream& out) const = 0;
  // `runs` are of this kind; more than one only with request.matrix.
  virtual void evaluate(std::span<TrainedRun> runs, const EvalRequest& request, std::ostream& out) const = 0;
  // The files written.
  virtual std::vector<std::filesystem::path> render(TrainedRun& run, const RenderRequest& request) const = 0;
  // The name of the kind's study for `rarl reproduce --suite`; reproduce returns its index.html.
  virtual std::string_view suite() const = 0;
  virtual std::filesystem::path reproduce(const ReproduceRequest& request) const = 0;

  // ---- the service
  virtual std::unique_ptr<ServedRun> serve(TrainedRun& run, const ServeOptions& options) const = 0;
};

}  // namespace rarl

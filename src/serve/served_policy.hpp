#pragma once
// One trained run as the service serves it: its description, the robot's decisions for a batch
// of states (POST /v1/decide, one forward pass for the whole batch), and, for assemblies, the
// bound the exact solver certifies for this robot from any state of a live game.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "eval/assembly_eval.hpp"
#include "eval/evaluate.hpp"
#include "serve/service_json.hpp"
#include "solve/exact_solver.hpp"
#include "task/task_file.hpp"

namespace rarl {

class ServedPolicy {
 public:
  // Loads the run in `dir` (InputError when it is not a finished run). For an assembly, the
  // robot's worst case is searched once here, within `max_states` (0: no bounds).
  ServedPolicy(const std::filesystem::path& dir, int64_t max_states);
  ~ServedPolicy();

  const std::string& name() const { return name_; }
  TaskKind kind() const { return kind_; }
  TrainedRun& grid() { return *grid_; }
  AssemblyRun& assembly() { return *assembly_; }

  // An action index as the API names it: a grid letter, or an assembly token ("start:housing").
  std::string action_name(int32_t action) const;

  // {"name", "kind", "task", "agents"} and, for assemblies, the certified worst makespan.
  Json describe() const;

  // The robot's greedy action for every state (state_json.hpp's format), decided as one batch:
  // [{"action", "value"}] or {"action": null, "why"} where the robot does not decide.
  // Refused (400) naming the first state that is not one.
  Json decide(const Json& states);

  // The makespan still guaranteed for this robot from the live game's state against every human
  // within the budgets left: {"time_to_go", "finish_by"}, or {"time_to_go": null, "why"}.
  Json bound(const AssemblyGame& game);

 private:
  std::string name_;
  TaskKind kind_ = TaskKind::grid;
  std::unique_ptr<TrainedRun> grid_;
  std::unique_ptr<AssemblyRun> assembly_;

  // Scratch for decide(), kept so a batch allocates nothing once the buffers have grown.
  std::unique_ptr<Game> replay_;
  std::shared_ptr<const AssemblyLayout> layout_;
  std::vector<uint8_t> status_;
  std::vector<int16_t> missing_;
  std::vector<float> observations_;
  std::vector<uint8_t> masks_;
  std::vector<int32_t> actions_;
  std::vector<float> values_;
  std::vector<const char*> why_;  // [state]: why the robot does not decide there; null where it does

  // The worst-case solver of the assembly robot (asks the network once per robot state).
  ObservedPolicy policy_;
  std::unique_ptr<ExactSolver> worst_;
  SolveResult from_start_;
  std::string no_bound_;  // why there is no bound (empty when there is)
};

}  // namespace rarl

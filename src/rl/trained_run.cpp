#include "rl/trained_run.hpp"

#include "core/kind.hpp"
#include "rl/checkpoint.hpp"
#include "rl/learner.hpp"
#include "util/input_error.hpp"

namespace rarl {

namespace fs = std::filesystem;

TrainedRun load_trained_run(const fs::path& dir, const TaskFile* on) { return load_trained_run(open_run_folder(dir), on); }

TrainedRun load_trained_run(RunFolder folder, const TaskFile* on) {
  const fs::path policy = folder.dir / run_files::kPolicy;
  if (!fs::exists(policy))
    throw InputError({folder.dir.string(), 0, 0}, "has no final policy yet (training did not finish)",
                     "expected policy.ckpt; `rarl train --resume " + folder.dir.string() + "` finishes the run");
  const Kind& kind = folder.kind();
  if (on) {
    if (&on->kind() != &kind)
      throw InputError({"--task", 0, 0}, "'" + on->name() + "' is a task of kind " + std::string(on->kind().name()),
                       "expected a task of the run's kind, " + std::string(kind.name()));
    folder.task = *on;
  }
  // The network reads what it read in training (of the task it now plays).
  const ObservationShape shape = kind.network_input(folder.task, folder.config);
  const int actions = kind.num_actions(folder.task);
  const Sections sections = read_checkpoint(policy);
  TrainedRun run{std::move(folder), nullptr, nullptr};
  run.robot = make_learner(run.config(), shape, actions);
  if (run.config().mode == "adversarial") run.human = make_learner(run.config(), shape, actions);
  try {
    run.robot->load_policy(section(sections, run_files::policy_section(Agent::robot), policy));
    if (run.human) run.human->load_policy(section(sections, run_files::policy_section(Agent::human), policy));
  } catch (const std::runtime_error& e) {
    if (on)
      throw InputError({policy.string(), 0, 0}, e.what(),
                       "a run plays another product only with train.network: graph (its weights do not depend on the size)");
    throw InputError({policy.string(), 0, 0}, e.what(), "expected the policy of the run's own network");
  }
  return run;
}

}  // namespace rarl

#pragma once
// Evaluation and certification of robots trained on assembly tasks: the learned robot against
// each human model (scripted, the trained adversary, and the exact worst case), and side by
// side with the exact values and the conventional baselines.
//   human models: cooperative, random, sloppy[:P], slow[:P] (assembly_humans.hpp),
//                 trained (the run's adversary), worst-case (the exact best response to the
//                 robot's greedy policy, by dynamic programming)
#include <memory>
#include <optional>
#include <string>

#include "core/run_folder.hpp"
#include "kinds/assembly/learned_robot.hpp"
#include "kinds/assembly/solve/plan.hpp"
#include "kinds/assembly/solve/values.hpp"

namespace rarl {

// The run's task, of this kind.
inline const AssemblyTask& assembly_task(const TrainedRun& run) { return run.task().as<AssemblyTask>(); }

// A learner deciding in a live game: the most probable legal action when greedy, else sampled.
Chooser learned_chooser(Policy& learner, Agent agent, bool greedy);

// T_worst of the run's greedy robot: the exact best response of a human within `budget`.
// Empty past the solver's state limit (`why_not` says why).
struct WorstCase {
  std::optional<int> value;  // empty past the state limit, or when unbounded
  bool unbounded = false;    // a human within the budgets keeps the robot from ever finishing
  // Past the state limit: a makespan the shielded robot is proven never to exceed (the work
  // left bounds the states not searched; see work_bound in the solver)
  std::optional<int> at_most;
  int64_t states = 0;
  double seconds = 0;
  std::string why_not;
  PlayedEpisode episode;  // the robot against its worst human, when exact
};
// `threads`: the network asked on that many (learned_policies_as_played).
WorstCase learned_worst_case(TrainedRun& run, const HumanBudget& budget, int64_t max_states, int threads = 1);

struct AssemblyEvaluation {
  std::string human;
  int episodes = 0;
  int completed = 0;  // episodes that ended with the product assembled (not cut off by max_time)
  double mean_makespan = 0;  // over completed episodes
  int best = 0, worst = 0;   // over completed episodes
  double mean_mistakes = 0, mean_delay = 0;  // budget the human used, per episode
  PlayedEpisode first;       // the first episode, for pictures and the move list
  std::optional<WorstCase> worst_case;  // --human worst-case: the exact value
};

// The run's robot against a human model (above); `spec` empty: the trained adversary of an
// adversarial run, else cooperative. Bad specs are InputErrors naming `source`.
AssemblyEvaluation evaluate_assembly(TrainedRun& run, const std::string& spec, int episodes, bool greedy, uint64_t seed,
                                     int64_t max_states, const std::string& source, int threads = 1);

// Everything the certification table shows: the exact values and baselines of the task, and
// the learned robot (greedy) with the cooperative human and against its worst-case human.
struct Certificate {
  AssemblyValues values;
  int learned_nominal = 0;       // makespan with the cooperative human
  bool learned_nominal_complete = true;
  WorstCase learned_worst;
  // Past the solver: the largest makespan the scripted humans and the trained adversary
  // reached against the robot, a lower bound on its T_worst (none when one of them cut it off).
  std::optional<int> learned_worst_found;
  std::string learned_worst_found_by;
  std::optional<int> learned_cut_off_at;  // one of them kept it from finishing by max_time
  std::string learned_cut_off_by;
};

// The learned robot's worst case in a few words: "57", "unbounded", or past the exact
// programme what is known of it: ">= 150 (sloppy), <= 612 (bound)", "did not finish (...)".
std::string learned_worst_text(const Certificate& c);
Certificate certify(TrainedRun& run, const ValueOptions& options);
// The same with the task's values already computed (a study certifies several seeds at once).
Certificate certify(TrainedRun& run, const AssemblyValues& values, const ValueOptions& options);

// A scripted human (assembly_humans.hpp) as a chooser, drawing from its own
// generator seeded with `seed`. Throws InputError naming `source` on a bad spec.
Chooser scripted_chooser(const std::string& spec, const AssemblyTask& task, uint64_t seed, const std::string& source);

// The largest makespan `humans` reach against `robot` in completed episodes: a lower bound on
// the robot's T_worst, for tasks past the exact programme. A deterministic human (a greedy
// learner) needs one episode; a random one several.
struct NamedChooser {
  std::string name;
  Chooser choose;
  int episodes = 1;
};
struct WorstFound {
  std::optional<int> value;  // of the episodes that finished
  std::string by;            // the human that reached it
  // An episode that reached the task's max_time unfinished: the robot did not finish against
  // that human, which no "at least" figure may hide.
  std::optional<int> cut_off_at;
  std::string cut_off_by;
};
WorstFound worst_found(const AssemblyTask& task, const Chooser& robot, const std::vector<NamedChooser>& humans);

}  // namespace rarl

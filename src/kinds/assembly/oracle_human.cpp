#include "kinds/assembly/oracle_human.hpp"

#include <stdexcept>

#include "kinds/assembly/learned_robot.hpp"

namespace rarl {

OracleHuman::OracleHuman(const AssemblyTask& task, const TrainConfig& config, std::unique_ptr<Policy> robot_copy)
    : ScriptedHuman("worst-case"),
      task_(task),
      max_states_(config.oracle_states),
      robot_(std::move(robot_copy)),
      fallback_(make_scripted_human("cooperative", task)),
      random_(make_scripted_human("random", task)),
      noise_(config.oracle_noise) {
  policy_ = learned_policy(*robot_);
  policies_ = learned_policies(*robot_);
}

OracleHuman::~OracleHuman() = default;

void OracleHuman::refresh(std::string_view robot_policy) {
  policy_bytes_ = std::string(robot_policy);
  robot_->load_policy(robot_policy);
  SolveRequest r;
  r.objective = Objective::worst_case;
  r.budget = task_.human;
  r.policy = &policy_;
  r.policies = &policies_;
  r.max_states = max_states_;
  solver_ = std::make_unique<ExactSolver>(task_, r);
  stopped_ = false;
}

AssemblyAction OracleHuman::act(const AssemblyDecision& d, SplitMix64& rng) const {
  // Now and then any legal action, so that the robot also meets the states off the worst line.
  if (noise_ > 0 && rng.unit() < noise_) return random_->act(d, rng);
  if (solver_ && !stopped_) {
    try {
      return solver_->best_human(d.ep, d.view, d.robot_now);
    } catch (const std::runtime_error&) {
      stopped_ = true;  // past the state limit: the programme answers nothing more
    }
  }
  return fallback_->act(d, rng);
}

}  // namespace rarl

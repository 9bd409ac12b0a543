#pragma once
// The worst-case human as a training opponent (train.human: worst-case): the exact best
// response, by the solver's dynamic programme, to a frozen copy of the robot's greedy policy.
// The trainer refreshes the copy every train.oracle_every iterations, so the robot keeps
// meeting the human that hurts its latest self most. Past train.oracle_states the programme
// stops and the human falls back to the cooperative one until the next refresh. With
// train.oracle_noise > 0 it takes a uniformly random legal action with that probability.
#include <memory>

#include "core/policy.hpp"
#include "core/train_config.hpp"
#include "core/training_games.hpp"
#include "kinds/assembly/assembly_humans.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"

namespace rarl {

class OracleHuman final : public ScriptedHuman, public TrainingOpponent {
 public:
  // `robot_copy`: a policy of the robot's network, whose parameters each refresh replaces.
  OracleHuman(const AssemblyTask& task, const TrainConfig& config, std::unique_ptr<Policy> robot_copy);
  ~OracleHuman() override;

  AssemblyAction act(const AssemblyDecision& d, SplitMix64& rng) const override;

  // Takes the robot's policy (Policy::save_policy bytes) as the one to answer, and forgets
  // the answers to the previous one.
  void refresh(std::string_view robot_policy) override;
  const std::string& policy() const override { return policy_bytes_; }
  bool stopped() const override { return stopped_; }

 private:
  AssemblyTask task_;
  int64_t max_states_;
  std::unique_ptr<Policy> robot_;  // the frozen copy
  ObservedPolicy policy_;
  ObservedPolicies policies_;  // the same, batched: the programme gathers the states it will ask
  std::unique_ptr<ExactSolver> solver_;
  std::unique_ptr<ScriptedHuman> fallback_, random_;
  double noise_;
  std::string policy_bytes_;
  mutable bool stopped_ = false;
};

// Across products: one oracle per product, refreshed together (each answers the same robot
// policy, read through its own product's observation).
class OracleHumans final : public TrainingOpponent {
 public:
  explicit OracleHumans(std::vector<std::shared_ptr<OracleHuman>> oracles) : oracles_(std::move(oracles)) {}
  void refresh(std::string_view robot_policy) override {
    for (auto& o : oracles_) o->refresh(robot_policy);
  }
  const std::string& policy() const override { return oracles_.front()->policy(); }
  bool stopped() const override {  // one of them fell back on the cooperative human
    for (const auto& o : oracles_)
      if (o->stopped()) return true;
    return false;
  }

 private:
  std::vector<std::shared_ptr<OracleHuman>> oracles_;
};

}  // namespace rarl
